# no graphviz on the PATH
env PATH=
mpc render task.xml -o out.svg
