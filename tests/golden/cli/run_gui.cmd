# --gui with no display
unset DISPLAY
unset WAYLAND_DISPLAY
mpc run good.bundle.json --gui
