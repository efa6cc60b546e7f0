mpc run good.bundle.json --seed -1 --format json
