# an arm of 15 cm: it reaches no point of the task region with the tool pointing down
mpc embodiment init tiny_arm.urdf --name tiny -o tiny.yaml
