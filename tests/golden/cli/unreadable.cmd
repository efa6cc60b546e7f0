# a file that opens but cannot be read
mpc validate /proc/self/mem
