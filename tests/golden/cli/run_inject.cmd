mpc run good.bundle.json --inject grasp_lost@lift_objct
