# a task file that does not exist: MPC007 with its path, an error in the input (exit 1), not usage
mpc validate missing.xml task.xml
