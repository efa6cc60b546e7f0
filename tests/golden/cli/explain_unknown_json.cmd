# no file position: file null in JSON, "mpc:" in text
mpc explain --target nope --format json
