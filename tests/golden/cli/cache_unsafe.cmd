# the private model cache is not a directory (panda's URDF is rewritten into it)
env XDG_CACHE_HOME=cache_file
mpc run panda.bundle.json --max-time 0.1
