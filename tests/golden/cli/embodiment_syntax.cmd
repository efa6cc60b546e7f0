mpc explain --target bad_syntax.yaml
