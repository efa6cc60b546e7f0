# MPC706: an object of a grasp campaign's set that no trial can grasp, refused before any trial
mpc experiment grasp --objects objects_ungraspable.yaml --trials 1 --sweep-trials 0 --backend inline --out camp
