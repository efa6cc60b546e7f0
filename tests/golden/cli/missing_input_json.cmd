# a missing --trace and a directory as the task, with --format json: both MPC007, nothing drawn
mpc render . --trace missing.json -o out.svg --format json
