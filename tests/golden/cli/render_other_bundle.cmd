# a trace of the melfa bundle drawn over the panda bundle
mpc render panda.bundle.json -o out.dot --trace melfa_trace.json
