mpc run good.bundle.json --scene scene_syntax.yaml
