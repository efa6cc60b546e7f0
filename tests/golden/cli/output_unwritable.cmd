# a campaign directory that cannot be created
mpc experiment grasp --out /proc/mpc-campaign --trials 1 --backend inline
