# a re-sealed bundle whose model is /etc/passwd
mpc run model_outside.bundle.json
