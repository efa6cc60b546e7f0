mpc render good.bundle.json -o out.dot --trace teleport_trace.json
