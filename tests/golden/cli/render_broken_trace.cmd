mpc render good.bundle.json -o out.dot --trace broken_trace.json --format json
