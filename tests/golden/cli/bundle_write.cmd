mpc compile task.xml -t melfa -o nodir/out.json
