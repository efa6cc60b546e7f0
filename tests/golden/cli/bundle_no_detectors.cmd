# a re-sealed bundle with an event nothing detects
mpc run sem_no_detectors.bundle.json
