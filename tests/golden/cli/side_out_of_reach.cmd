# an object whose approach pose the arm cannot reach: a warning, the bundle is still written
mpc compile side_out_of_reach.yaml --target melfa -o out.json
