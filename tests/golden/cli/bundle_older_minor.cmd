# a bundle an older mpc compiled (format 1.0: without the controller parameters 1.1 added)
mpc run v1_0.bundle.json
