# finger joints that turn about the fingers' own axes: they do not move the fingertips
mpc embodiment init still_fingers.urdf --name still -o still.yaml
