# a re-sealed bundle whose transition leads to a missing state
mpc run sem_unknown_state.bundle.json
