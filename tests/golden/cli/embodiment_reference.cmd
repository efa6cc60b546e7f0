mpc explain --target bad_reference.yaml --format json
