# arm.home has 2 values for 6 joints
mpc compile task.xml --target emb_length.yaml -o out.json
