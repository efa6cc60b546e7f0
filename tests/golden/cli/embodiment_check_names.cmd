# names the model lacks (a joint, a pad link), a movable F/T joint, home past a joint limit
mpc embodiment check names.yaml
