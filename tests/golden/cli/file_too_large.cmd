# a 64 MiB first line: refused, and the echoed line cut around the caret
big huge.xml 67108865
mpc validate huge.xml
