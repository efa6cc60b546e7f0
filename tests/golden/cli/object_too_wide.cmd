# an object wider across the jaws than they open: an error at the object, with the other
# approaches across which it is narrower
mpc compile object_too_wide.yaml --target panda -o out.json
