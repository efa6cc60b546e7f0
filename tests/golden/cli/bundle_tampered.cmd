mpc run tampered.bundle.json
