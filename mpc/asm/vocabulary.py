"""The vocabulary, defined once: primitives (Table 1) with their parameters, events (Table 2) and
which exclude each other, hand shapes and hand kinds, controller and detector implementations.

Everything else reads it from here: the checker, the translator and factory, the runner, the
renderer; the enumerations in schemas/*.json, schemas/asm.xsd and the parameter tables in
README.md and docs/DESIGN.md are generated from it (`python -m mpc.asm.generate --write`) and
tests/test_vocabulary.py holds the copies that cannot be generated to it. Import cost: the
standard library only (no pybullet, no numpy).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Primitive:
    """One primitive of Table 1 and the ASM parameters it takes (in schema order)."""

    name: str
    required: tuple[str, ...] = ()
    optional: tuple[str, ...] = ()
    arm_motion: bool = False  # moves the arm; a path's last waypoint is where the next state starts
    stand_off: bool = False  # without a path: a waypoint at the stand-off `distance` from its object
    carries: bool = False  # acts on a grasped object (MPC502; the factory's default object)

    @property
    def parameters(self) -> tuple[str, ...]:
        return self.required + self.optional


# The state parameters (schemas/asm.schema.json `$defs/parameters` gives each its form).
PARAMETERS = (
    "movement", "fixed_axes", "path", "distance", "hand_shape", "object", "velocity",
    "acceleration", "force_threshold", "force_range", "grip_force", "pregrasp_size",
)
_LIMITS = ("fixed_axes", "hand_shape", "object", "velocity", "acceleration", "force_threshold")

PRIMITIVE_SPECS = (
    Primitive("move", ("movement",), ("path", "distance", *_LIMITS), arm_motion=True, stand_off=True),
    Primitive("transport", ("movement", "path"), _LIMITS, arm_motion=True, stand_off=True,
              carries=True),
    Primitive("place", (), ("movement", "path", "fixed_axes", "hand_shape", "object", "velocity",
                            "force_threshold"), arm_motion=True, carries=True),
    Primitive("push", ("movement", "path"), _LIMITS, arm_motion=True, stand_off=True),
    Primitive("grasp", (), ("movement", "hand_shape", "object", "velocity", "grip_force",
                            "pregrasp_size")),
    Primitive("release", (), ("hand_shape", "distance", "velocity", "force_threshold"),
              carries=True),
    Primitive("slide", ("path",), ("movement", "fixed_axes", "hand_shape", "object", "velocity",
                                   "force_range"),
              arm_motion=True),
)
PRIMITIVE = {p.name: p for p in PRIMITIVE_SPECS}
PRIMITIVES = tuple(PRIMITIVE)
TERMINALS = ("success", "failure")
STATE_TYPES = PRIMITIVES + TERMINALS
ARM_MOTIONS = tuple(p.name for p in PRIMITIVE_SPECS if p.arm_motion)
CARRYING = tuple(p.name for p in PRIMITIVE_SPECS if p.carries)
MOVEMENTS = ("free", "guarded", "constrained")

# Table 2's events, then `failure`, an extension beyond the paper: the primitive ended without
# success (its controller returned FAILURE), so a task can branch on it without a timeout.
EVENTS = ("success", "grasp_stable", "grasp_lost", "timeout", "hardware_failure", "failure")
EVENT_PARAMETERS = {"timeout": ("duration",)}  # events that carry a value (the rest are empty)
# Pairs of events that can never hold at the same time (the overlap check, the runner's
# injections): a grasp is stable or lost; a timeout fires only while the primitive has not
# succeeded; a primitive that failed in hardware does not succeed; a primitive ends with success
# or failure, never both.
EXCLUSIVE = frozenset(
    {
        frozenset({"grasp_stable", "grasp_lost"}),
        frozenset({"success", "timeout"}),
        frozenset({"success", "hardware_failure"}),
        frozenset({"success", "failure"}),
    }
)
# event -> the events it excludes, sorted
EXCLUDES: dict[str, tuple[str, ...]] = {
    e: tuple(sorted(o for pair in EXCLUSIVE if e in pair for o in pair if o != e)) for e in EVENTS
}
# Events that lead away from a state when things go wrong (MPC501).
FAILURE_EXITS = ("timeout", "hardware_failure")
# When transitions of one state hold at once, the one whose events include the earliest of these
# fires (then file order): a hardware failure wins, then a primitive's failure, then the rest.
# The overlap check (MPC110) does not refuse two transitions of different priority.
PRIORITY = ("hardware_failure", "failure")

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
    "two_finger_pinch_preshape",
    "two_finger_pinch",
)
# Hand kinds (`hand.kind`; mpc/sim/robot/hands/) and the shapes a hand of that kind is assumed to
# have while its description lists no `hand.shapes`.
HAND_KINDS: dict[str, tuple[str, ...]] = {
    "parallel": ("open", "closed", "parallel_preshape", "parallel"),
    "three_finger": (
        "open", "closed", "cylindrical_preshape", "cylindrical", "spherical_preshape",
        "spherical", "hook", "pinch_grasp_preshape", "pinch_grasp",
    ),
}

# Controller implementations (mpc/sim/execution/controllers/NAME.py, one each; the factory's
# builder in mpc/lower/params.py) and detector implementations (mpc/sim/execution/detectors.py).
CONTROLLERS = ("transport", "place", "release", "grasp", "robust_grasp", "naive_grasp", "slide")
DETECTORS = (
    "controller_done", "controller_failed", "timer", "tactile_contact", "tactile_release",
    "finger_closure", "wrist_load", "physics_fault", "joint_limits",
)
# Capabilities a controller or detector `requires`: every embodiment has the base ones; the
# sensors are the keys of its `sensors` section.
BASE_CAPABILITIES = ("arm", "hand", "clock")
SENSORS = ("wrist_ft", "tactile", "joint_encoders")
CAPABILITIES = BASE_CAPABILITIES + SENSORS


def priority(events: set[str] | frozenset[str]) -> int:
    """The rank of a transition on `events` among those of its state that hold at once (lower
    fires first): the index of the first PRIORITY event it has, else len(PRIORITY)."""
    return next((k for k, e in enumerate(PRIORITY) if e in events), len(PRIORITY))


def exclusive(a: set[str] | frozenset[str], b: set[str] | frozenset[str]) -> bool:
    """True when the conjunctions `a` and `b` can never hold together."""
    both = set(a) | set(b)
    return any(pair <= both for pair in EXCLUSIVE)
