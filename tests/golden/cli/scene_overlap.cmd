mpc run good.bundle.json --scene scene_overlap.yaml
