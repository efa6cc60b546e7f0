mpc render good.bundle.json -o out.dot --trace not_a_trace.json
