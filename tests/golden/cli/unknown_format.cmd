mpc validate empty
