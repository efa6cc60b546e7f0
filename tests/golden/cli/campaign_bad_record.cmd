# a record filed under one condition but made for another is refused, never counted
mpc experiment grasp --out out_bad_record --trials 1 --backend inline
