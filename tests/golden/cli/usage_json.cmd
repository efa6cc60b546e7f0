# a usage error (an unknown option), with --format json: the usage error as JSON on stdout
mpc validate task.xml --no-such-option --format json
