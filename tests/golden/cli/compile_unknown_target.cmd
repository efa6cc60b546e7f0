mpc compile task.xml --target robbie -o out.json
