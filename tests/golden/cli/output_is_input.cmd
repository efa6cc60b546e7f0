mpc compile task.xml -t melfa -o task.xml
