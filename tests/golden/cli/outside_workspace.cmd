mpc compile far.xml -t melfa -o out.json --format json
