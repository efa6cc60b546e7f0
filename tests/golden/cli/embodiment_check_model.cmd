# a workspace beyond the arm's reach, closed shapes that do not close, links without inertia
mpc embodiment check reach.yaml
