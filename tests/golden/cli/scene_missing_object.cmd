# a --scene without the object the task grasps: refused before the run
mpc run pick.xml --target panda --scene scene_missing_object.yaml
