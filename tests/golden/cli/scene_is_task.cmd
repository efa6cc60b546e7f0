mpc run good.bundle.json --scene task.yaml
