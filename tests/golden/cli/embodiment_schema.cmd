mpc explain --target bad_schema.yaml
