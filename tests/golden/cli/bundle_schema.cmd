mpc run schema.bundle.json
