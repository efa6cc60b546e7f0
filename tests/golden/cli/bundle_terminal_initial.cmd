# a re-sealed bundle that starts in its success state
mpc run sem_terminal_initial.bundle.json
