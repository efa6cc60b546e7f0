mpc compile task.xml -t melfa -o out_grasp --format json
