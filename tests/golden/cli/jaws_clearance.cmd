# open jaws beside walls: a roll turned to clear one (MPC506), and a slot no roll clears (MPC505)
mpc compile jaws_clearance.yaml --target panda -o out.json
