"""The ASM front end: the canonical model and its XML and YAML readers."""

from mpc.asm.model import Asm, Environment, EnvObject, Event, State, Transition, Waypoint
from mpc.asm.read import load, read_bytes

__all__ = [
    "Asm",
    "EnvObject",
    "Environment",
    "Event",
    "State",
    "Transition",
    "Waypoint",
    "load",
    "read_bytes",
]
