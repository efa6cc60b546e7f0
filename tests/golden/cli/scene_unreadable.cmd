mpc run good.bundle.json --scene /proc/self/mem
