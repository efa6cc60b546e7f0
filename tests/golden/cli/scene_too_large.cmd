big big_scene.yaml 1048577
mpc run good.bundle.json --scene big_scene.yaml
