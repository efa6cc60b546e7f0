"""Simulation stage: detectors, the embodiment-specific conditions behind the abstract events.

A bundle's transition lists, per abstract event, the detectors the factory chose (DESIGN.md,
"Detector implementations") and how they combine (`all` / `any`, each optionally negated). The
runner builds them afresh on every state entry and evaluates every one of them on each
evaluation tick (no short-circuit, so debounce timers see every sample). Detectors read sensors
only (pads, joint encoders, wrist F/T, the clock, the controller's status), never ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from mpc.asm import vocabulary
from mpc.sim.execution.controllers.base import Status

if TYPE_CHECKING:
    from mpc.sim.robot.robot import Robot

# Abstract events that exclude each other (the vocabulary): forcing one makes its partners not hold.
EXCLUDES = vocabulary.EXCLUDES


@dataclass
class Probe:
    """What detectors see on an evaluation tick: the robot's sensors, the clock, the status."""

    robot: Robot
    time: float = 0.0
    entered: float = 0.0  # when the current state was entered
    status: Status = Status.RUNNING  # the current state's controller

    @property
    def in_state(self) -> float:
        """Seconds since the current state was entered."""
        return self.time - self.entered


class Detector:
    """One condition; `start` resets it on state entry, `holds` samples it."""

    name = "detector"

    def __init__(self, params: Mapping[str, Any], robot: Robot) -> None:
        self.params = dict(params)
        self.robot = robot
        self.detail = ""

    def start(self, probe: Probe) -> None:
        """Reset internal state (debounce timers) when the state is entered."""

    def holds(self, probe: Probe) -> bool:
        """Whether the condition holds now."""
        raise NotImplementedError


class Debounced(Detector):
    """A raw condition that must hold continuously for `debounce` seconds."""

    def start(self, probe: Probe) -> None:
        self.since: float | None = None
        self._debounce = float(self.params.get("debounce", 0.0)) - 1e-9

    def raw(self, probe: Probe) -> bool:
        raise NotImplementedError

    def holds(self, probe: Probe) -> bool:
        if not self.raw(probe):
            self.since = None
            return False
        if self.since is None:
            self.since = probe.time
        return probe.time - self.since >= self._debounce


class ControllerDone(Detector):
    """`success`: the state's controller returned SUCCESS."""

    name = "controller_done"

    def holds(self, probe: Probe) -> bool:
        return probe.status is Status.SUCCESS


class ControllerFailed(Detector):
    """`failure` (an extension beyond Table 2): the state's controller returned FAILURE."""

    name = "controller_failed"

    def holds(self, probe: Probe) -> bool:
        return probe.status is Status.FAILURE


class Timer(Detector):
    """`timeout`: time in state >= `duration`."""

    name = "timer"

    def holds(self, probe: Probe) -> bool:
        return probe.in_state >= float(self.params["duration"]) - 1e-9


class _Pads(Debounced):
    """Shared by the tactile detectors: the forces of the pads named in `pads`, compared with
    the parameter `level_key` (N; `level_default` where the bundle gives none)."""

    level_key, level_default = "min_force", 0.5

    def __init__(self, params: Mapping[str, Any], robot: Robot) -> None:
        super().__init__(params, robot)
        tactile = robot.tactile
        if tactile is None:
            raise ValueError(f"{robot.name} has no tactile pads for the {self.name} detector")
        names = list(params.get("pads") or tactile.names)
        unknown = [n for n in names if n not in tactile.names]
        if unknown:
            raise ValueError(f"{self.name}: {robot.name} has no tactile pad {unknown[0]!r} "
                             f"(pads: {', '.join(tactile.names)})")
        self.index = [tactile.names.index(n) for n in names]
        self.min_pads = int(params.get("min_pads", len(names)))
        self.level = float(params.get(self.level_key, self.level_default))  # N

    def pads_at(self, level: float) -> int:
        """How many of the watched pads feel at least `level` N."""
        forces = self.robot.tactile.force_list()  # 2-3 pads: plain floats are faster
        return sum(forces[i] >= level for i in self.index)


class TactileContact(_Pads):
    """`grasp_stable`: at least `min_pads` pads feel `min_force` for `debounce` s."""

    name = "tactile_contact"
    level_key, level_default = "min_force", 0.5

    def raw(self, probe: Probe) -> bool:
        return self.pads_at(self.level) >= self.min_pads


class TactileRelease(_Pads):
    """`grasp_lost`: the hand is closed on something and fewer than `min_pads` pads feel
    `max_force`, for `debounce` s.

    "Closed on something" means that, since the state was entered, the hand was closed while
    at least `min_pads` pads felt `max_force`: a hand still closing towards the object has lost
    nothing (an empty close is finger_closure's to detect)."""

    name = "tactile_release"
    level_key, level_default = "max_force", 0.3

    def start(self, probe: Probe) -> None:
        super().start(probe)
        self.held = False

    def raw(self, probe: Probe) -> bool:
        if not self.robot.hand.closed:
            self.held = False
            return False
        touching = self.pads_at(self.level) >= self.min_pads
        if touching:
            self.held = True
            return False
        return self.held


class FingerClosure(Detector):
    """`grasp_lost` (negated: `grasp_stable`): the fingers closed past the fraction `closed`
    of the way from the hand's `open` shape to its `closed` one (mean over the joints that move
    between the two), i.e. nothing is between them. Holds only while the hand is closed."""

    name = "finger_closure"

    def __init__(self, params: Mapping[str, Any], robot: Robot) -> None:
        super().__init__(params, robot)
        hand = robot.hand
        names = list(params.get("joints") or hand.names)
        unknown = [n for n in names if n not in hand.names]
        if unknown:
            raise ValueError(f"finger_closure: {robot.name}'s hand has no joint {unknown[0]!r}")
        cols = np.array([hand.names.index(n) for n in names], dtype=int)
        q_open, q_closed = hand.shape_targets("open")[cols], hand.shape_targets("closed")[cols]
        span = q_closed - q_open
        moving = np.abs(span) > 1e-6
        self.cols, self.q_open, self.span = cols[moving], q_open[moving], span[moving]
        self.closed = float(params.get("closed", 0.95))

    def fraction(self) -> float:
        """Mean closure of the watched joints: 0 at `open`, 1 at `closed`."""
        if not len(self.cols):
            return 0.0
        q = self.robot.hand.finger_positions()[self.cols]
        # np.mean's own arithmetic (add.reduce, then / count) without its Python wrapper
        return float(np.add.reduce((q - self.q_open) / self.span, axis=None)) / len(self.cols)

    def holds(self, probe: Probe) -> bool:
        return bool(self.robot.hand.closed) and self.fraction() >= self.closed


class WristLoad(Debounced):
    """`grasp_stable` / `grasp_lost` on a wrist F/T: the untared external force on the hand
    pulls down (task -z) with at least `min_weight` N (a held object's weight)."""

    name = "wrist_load"

    def __init__(self, params: Mapping[str, Any], robot: Robot) -> None:
        super().__init__(params, robot)
        if robot.wrist_ft is None:
            raise ValueError(f"{robot.name} has no wrist force-torque sensor for wrist_load")

    def raw(self, probe: Probe) -> bool:
        from mpc.sim.robot.robot import quat_to_matrix

        ft = self.robot.wrist_ft
        force_tool = (ft.wrench() + ft.bias)[:3]
        down = -float((quat_to_matrix(self.robot.tool_pose()[1]) @ force_tool)[2])
        return down >= float(self.params.get("min_weight", 0.5))


class PhysicsFault(Detector):
    """`hardware_failure`: a joint reading is not finite or faster than `max_velocity` rad/s
    (m/s for prismatic joints): the physics blew up."""

    name = "physics_fault"

    def holds(self, probe: Probe) -> bool:
        fastest = float(np.abs(self.robot.qd_all).max(initial=0.0))
        position = float(self.robot.q_all.sum())  # NaN and inf propagate into the sum
        limit = float(self.params.get("max_velocity", 20.0))
        if fastest <= limit and math.isfinite(position):  # False for NaN too
            return False
        self.detail = ("joint state is not finite" if not (math.isfinite(fastest)
                                                          and math.isfinite(position))
                       else f"joint velocity {fastest:.1f} exceeds {limit:g}")
        return True


class JointLimits(Detector):
    """`hardware_failure`: a joint is more than `margin` (rad or m) past its URDF limit.

    Watches the arm's joints, or the joints named in `joints`; finger joints are left out by
    default: a squeezing finger's compliant contact pushes its distal joint a little past its
    stop, which is no hardware failure."""

    name = "joint_limits"

    def __init__(self, params: Mapping[str, Any], robot: Robot) -> None:
        super().__init__(params, robot)
        lo, hi = robot.lower, robot.upper
        names = params.get("joints")
        watched = (robot.dof([robot.joint_index(n) for n in names]) if names
                   else robot.dof(robot.arm.tolist()))
        limited = np.flatnonzero(hi > lo)  # pybullet reports free joints as lower > upper
        self.limited = np.intersect1d(limited, watched)
        margin = float(params.get("margin", 0.05))
        lo, hi = lo[self.limited] - margin, hi[self.limited] + margin
        self.mid, self.half = (lo + hi) / 2, (hi - lo) / 2

    def holds(self, probe: Probe) -> bool:
        off = np.abs(self.robot.q_all[self.limited] - self.mid) - self.half
        if not len(off) or float(off.max()) <= 0:
            return False
        k = int(self.limited[int(np.argmax(off))])
        name = next(n for n, j in self.robot.joints.items() if j == self.robot.movable[k])
        self.detail = (f"joint {name} at {self.robot.q_all[k]:.3f} is past its limits "
                       f"[{self.robot.lower[k]:.3f}, {self.robot.upper[k]:.3f}]")
        return True


DETECTORS: dict[str, Callable[[Mapping[str, Any], Robot], Detector]] = {
    cls.name: cls
    for cls in (ControllerDone, ControllerFailed, Timer, TactileContact, TactileRelease, FingerClosure,
                WristLoad, PhysicsFault, JointLimits)
}


def make_detector(implementation: str, params: Mapping[str, Any], robot: Robot) -> Detector:
    """A detector instance; KeyError for an unknown implementation, ValueError for bad params."""
    if implementation not in DETECTORS:
        raise KeyError(f"no detector implementation {implementation!r} "
                       f"(have {', '.join(sorted(DETECTORS))})")
    return DETECTORS[implementation](params, robot)


class Condition:
    """One abstract event of a transition: its detectors combined by `all` / `any`."""

    def __init__(self, event: str, combine: str, detectors: Sequence[tuple[Detector, bool]]):
        self.event = event
        self.combine = combine
        self.detectors = list(detectors)
        self.forced = False
        self.suppressed = False
        # holds only once the state's controller has ended (its detectors are still sampled,
        # so their debounce timers run): the runner sets it for grasp_lost in a grasp's state
        self.after_end = False
        self.last = False  # what holds() returned last (mpc.sim.execution.ending reads it)

    @classmethod
    def from_bundle(cls, data: Mapping[str, Any], robot: Robot) -> Condition:
        """The condition of a bundle's `transitions[].events[]` entry."""
        dets = [(make_detector(d["implementation"], d.get("params") or {}, robot),
                 bool(d.get("negate", False))) for d in data["detectors"]]
        return cls(str(data["event"]), str(data.get("combine", "all")), dets)

    def start(self, probe: Probe) -> None:
        self.forced = self.suppressed = False
        for det, _ in self.detectors:
            det.start(probe)

    def holds(self, probe: Probe) -> bool:
        """Sample every detector (no short-circuit) and combine; a forced event holds."""
        values = [det.holds(probe) != negate for det, negate in self.detectors]
        if self.forced:
            self.last = True
        elif self.suppressed or (self.after_end and probe.status is Status.RUNNING):
            self.last = False
        else:
            self.last = all(values) if self.combine == "all" else any(values)
        return self.last

    def why(self) -> str:
        """The detail of the first detector that explains the last result (for reasons)."""
        if self.forced:
            return "injected"
        return next((d.detail for d, _ in self.detectors if d.detail), "")
