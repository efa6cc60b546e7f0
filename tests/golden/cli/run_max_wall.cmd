mpc run good.bundle.json --max-wall 0
