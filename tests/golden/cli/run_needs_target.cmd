mpc run task.xml
