# the bundle pins its model by sha256, and the file differs
mpc run model_sha.bundle.json
