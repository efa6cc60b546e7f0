mpc run no_model.bundle.json
