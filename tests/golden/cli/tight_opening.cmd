# an object that fits between the open jaws with less clearance a side than the move's
# position tolerance: a warning, the bundle is still written
mpc compile tight_opening.yaml --target panda -o out.json
