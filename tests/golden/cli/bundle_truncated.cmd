mpc run truncated.bundle.json --format json
