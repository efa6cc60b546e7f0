# a re-sealed melfa bundle that names the target uji (its trace would say uji)
mpc run sem_target.bundle.json
