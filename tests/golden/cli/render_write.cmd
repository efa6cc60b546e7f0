mpc render task.xml -o nodir/out.dot
