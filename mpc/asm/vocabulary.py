"""The paper's vocabulary (Tables 1 and 2): primitives, terminal types, events, hand shapes."""

from __future__ import annotations

PRIMITIVES = ("move", "transport", "place", "push", "grasp", "release", "slide")
TERMINALS = ("success", "failure")
STATE_TYPES = PRIMITIVES + TERMINALS
ARM_MOTIONS = ("move", "transport", "place", "push", "slide")
EVENTS = ("success", "grasp_stable", "grasp_lost", "timeout", "hardware_failure")
MOVEMENTS = ("free", "guarded", "constrained")
HAND_SHAPES = (
    "open",
    "closed",
    "pinch_grasp_preshape",
    "pinch_grasp",
    "parallel_preshape",
    "parallel",
    "cylindrical_preshape",
    "cylindrical",
    "spherical_preshape",
    "spherical",
    "hook",
)
# Pairs of events that can never hold at the same time (used by the overlap check):
# a grasp is stable or lost; a timeout fires only while the primitive has not succeeded;
# a primitive that failed in hardware does not succeed.
EXCLUSIVE = frozenset(
    {
        frozenset({"grasp_stable", "grasp_lost"}),
        frozenset({"success", "timeout"}),
        frozenset({"success", "hardware_failure"}),
    }
)
# Events that lead away from a state when things go wrong (MPC501).
FAILURE_EXITS = ("timeout", "hardware_failure")


def exclusive(a: set[str] | frozenset[str], b: set[str] | frozenset[str]) -> bool:
    """True when the conjunctions `a` and `b` can never hold together."""
    both = set(a) | set(b)
    return any(pair <= both for pair in EXCLUSIVE)
