# a re-sealed bundle with a transition that would fire at once
mpc run sem_no_events.bundle.json
