mpc run v2.bundle.json
