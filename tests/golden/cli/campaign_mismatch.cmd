# OUT holds a campaign of another seed
mpc experiment grasp --out out_grasp --seed 1 --trials 1 --backend inline
