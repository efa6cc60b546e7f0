# targets --task prints the diagnostics of an invalid ASM
mpc targets --task invalid.xml
