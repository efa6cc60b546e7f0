# a missing file, with --format json: the usage error as JSON on stdout
mpc validate missing.xml --format json
