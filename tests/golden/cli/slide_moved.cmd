# MPC509: where a slide left the tile is ambiguous at the grasp
mpc compile slide_moved.yaml --target panda -o out.json
