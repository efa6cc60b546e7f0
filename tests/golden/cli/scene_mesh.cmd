mpc run good.bundle.json --scene scene_mesh.yaml
