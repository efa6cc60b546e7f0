# an invalid ASM: its diagnostics as JSON on stdout, exit 2
mpc run invalid.xml -t melfa --format json
