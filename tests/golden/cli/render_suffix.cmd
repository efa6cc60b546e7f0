mpc render task.xml -o out.txt
