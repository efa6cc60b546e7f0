# a re-sealed bundle with a timeout of -1 s into the success state
mpc run sem_timeout.bundle.json
