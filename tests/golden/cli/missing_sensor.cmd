# a description without tactile pads and without a grasp_lost detector
mpc compile task.xml --target weak.yaml -o out.json
