mpc targets --task invalid.xml --format sarif
