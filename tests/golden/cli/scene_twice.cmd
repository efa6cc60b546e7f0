mpc run good.bundle.json --scene scene_twice.yaml
