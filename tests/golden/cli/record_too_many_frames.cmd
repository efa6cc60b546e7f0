# 120 s at 60 fps: more frames than a recording may have
mpc run good.bundle.json --scene scene_fps60.yaml --record out.gif
