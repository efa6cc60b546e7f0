# a gripper on a fixed base: no arm chain before the hand
mpc embodiment init noarm.urdf --name noarm -o noarm.yaml
