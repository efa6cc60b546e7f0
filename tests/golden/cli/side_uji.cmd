# a grasp from the side on uji: the lowering hook chooses the naive grasp, and says so (a note)
mpc compile side_uji.yaml --target uji -o out.json
