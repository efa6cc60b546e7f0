mpc validate invalid.xml task.xml --format sarif
