# a place at 0.01 N (under the Panda's wrist F/T's 0.1 N) and a lift at 500 N (over its 100 N): MPC515 at each
mpc compile force_floor.yaml --target panda -o out.json
