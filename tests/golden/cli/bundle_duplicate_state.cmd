# a re-sealed bundle (integrity recomputed) with a state twice
mpc run sem_duplicate.bundle.json
