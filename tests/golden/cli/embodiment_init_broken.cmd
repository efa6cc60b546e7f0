# a URDF that pybullet cannot load: its own message (a missing mesh, a joint to a missing link)
mpc embodiment init broken.urdf --name broken -o broken.yaml
