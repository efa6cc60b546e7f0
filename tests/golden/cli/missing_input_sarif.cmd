# a missing embodiment description given as --target, in SARIF: MPC007 at the path
mpc compile task.xml --target robots/mine.yaml --format sarif
