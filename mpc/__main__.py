"""`python -m mpc`: the command line."""

from mpc.cli import entry

entry()
