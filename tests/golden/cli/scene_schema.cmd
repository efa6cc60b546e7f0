mpc run good.bundle.json --scene scene_schema.yaml --format json
