# a grasp point from which the pads would close beside the object: MPC351
mpc compile pads_miss.yaml --target panda -o out.json
