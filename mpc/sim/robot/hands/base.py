"""Simulation stage: the Hand interface every hand implements, and what hands share."""

from __future__ import annotations

import abc
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mpc.sim.robot.interface import RobotModel
from mpc.sim.world.world import pb

OPEN_SHAPES = ("open",)


@dataclass(frozen=True)
class Opposition:
    """Fingers that oppose each other (`hand.opposition`): a grasp is opposed when a finger on
    every side touches, while the spread angle exceeds `min_spread` (rad) if one is given."""

    sides: tuple[tuple[str, ...], ...]
    min_spread: float | None = None

    @classmethod
    def from_data(cls, data: Mapping[str, Any]) -> Opposition:
        """From the description's `{sides: [[F3], [F1, F2]], min_spread: rad}`."""
        spread = data.get("min_spread")
        return cls(tuple(tuple(side) for side in data["sides"]),
                   None if spread is None else float(spread))

    def holds(self, touching: Mapping[str, bool], spread: float) -> bool:
        """Whether the touching fingers (finger name -> touching) oppose each other."""
        if self.min_spread is not None and not spread > self.min_spread:
            return False
        return all(any(touching.get(f, False) for f in side) for side in self.sides)


class Hand(abc.ABC):
    """A hand: finger joints, named shapes, fingers with tactile pads, and every command and
    reading a controller may use. Units: joint positions m (prismatic) or rad (revolute),
    speeds m/s or rad/s, forces N at the finger pads.

    Every name (joints, fingers, pads, links) comes from the embodiment's `hand` section:
    `joints` in shape order, `fingers: {NAME: {joints: [...], pad: LINK}}` in finger order,
    optional `spread: {joint: NAME}` and `opposition: [{sides: [[NAME...], ...]}]`.
    """

    kind = "hand"

    def __init__(self, robot: RobotModel, description: Mapping[str, Any]) -> None:
        self.robot = robot
        self.client = robot.client
        self.body = robot.id
        self.description = description
        self.names = list(description.get("joints") or [])
        self.joints = np.array([robot.joint_index(n) for n in self.names], dtype=int)
        self.dof = robot.dof(self.joints.tolist())
        shapes = description.get("shapes") or {}
        self.shapes = {k: np.asarray(v, float) for k, v in shapes.items()}
        self.fallbacks = dict(description.get("fallbacks") or {})
        efforts = robot.joint_efforts[self.dof] if len(self.dof) else np.zeros(0)
        self.max_force = float(description.get("max_force", efforts.min() if len(efforts) else 0))
        limits = robot.joint_velocity_limits[self.dof] if len(self.dof) else np.zeros(0)
        self.max_speed = float(description.get("max_speed", limits.min() if len(limits) else 1))
        self.stop_force = float(description.get("stop_force", 0.3))
        self.closed = False
        self.shape: str | None = None
        points = description.get("work_points") or {}
        self.work_points = {k: np.asarray(v, float) for k, v in points.items()}
        self._read_fingers(description)

    def _read_fingers(self, description: Mapping[str, Any]) -> None:
        fingers = description.get("fingers") or {}
        if not fingers:
            raise ValueError(f"{self.robot.name}: the hand description names no `fingers`")
        self.finger_names = list(fingers)
        self.finger_joints = {n: list(f.get("joints") or []) for n, f in fingers.items()}
        for name, joints in self.finger_joints.items():
            unknown = [j for j in joints if j not in self.names]
            if unknown:
                raise ValueError(f"finger {name}: joint {unknown[0]!r} is not in hand.joints")
        self.pad_names: list[str | None] = [f.get("pad") for f in fingers.values()]
        self.pad_links: list[int | None] = [
            None if p is None else self.robot.link_index(p) for p in self.pad_names]
        spread = (description.get("spread") or {}).get("joint")
        self._spread_col = None if spread is None else self.names.index(spread)
        self.opposition = [Opposition.from_data(o) for o in description.get("opposition") or []]
        unknown = {f for o in self.opposition for side in o.sides for f in side} - set(fingers)
        if unknown:
            raise ValueError(f"hand.opposition names no finger {sorted(unknown)[0]!r}")

    # -- shapes ----------------------------------------------------------------------------
    def work_point(self) -> np.ndarray:
        """Where, in the tool frame (m), the hand in its current shape meets what it moves
        against. The tool point is the grasp centre; a shape may name another point
        (`hand.work_points`): a three-finger fist pushes with its curled fingers, behind it."""
        return self.work_points.get(self.shape or "", np.zeros(3))

    def resolve_shape(self, name: str) -> str:
        """The concrete shape for `name`, following `hand.fallbacks` (KeyError if none)."""
        seen = set()
        while name not in self.shapes:
            if name in seen or name not in self.fallbacks:
                raise KeyError(f"hand has no shape {name!r} (have {sorted(self.shapes)})")
            seen.add(name)
            name = self.fallbacks[name]
        return name

    def shape_targets(self, name: str) -> np.ndarray:
        """Finger joint targets of a shape (m or rad, `joints` order)."""
        return self.shapes[self.resolve_shape(name)]

    def grasp_shapes(self, name: str) -> tuple[str, str]:
        """(preshape, grasp shape) for a name such as `cylindrical` or `pinch_grasp_preshape`;
        the preshape is `open` when the hand has none for that grasp."""
        grasp = self.resolve_shape(name.removesuffix("_preshape"))
        pre = f"{grasp}_preshape"
        known = pre in self.shapes or pre in self.fallbacks
        return (self.resolve_shape(pre) if known else "open"), grasp

    # -- commands --------------------------------------------------------------------------
    def command_shape(self, name: str, speed: float | None = None,
                      max_force: float | None = None) -> None:
        """Drive the fingers to a named shape: position control at `speed` (m/s or rad/s,
        default and cap `max_speed`) with at most `max_force` (N, default the hand's)."""
        target = self.shape_targets(name)
        speed = self.max_speed if speed is None else min(speed, self.max_speed)
        force = self.max_force if max_force is None else max_force
        for j, q in zip(self.joints, target, strict=True):
            self.client.setJointMotorControl2(
                self.body, int(j), pb.POSITION_CONTROL, targetPosition=float(q),
                force=force, maxVelocity=speed)
        self.shape = self.resolve_shape(name)
        self.closed = not (self.shape in OPEN_SHAPES or self.shape.endswith("_preshape"))

    def open(self, speed: float | None = None) -> None:
        """Open the hand fully (the `open` shape)."""
        self.command_shape("open", speed)

    @abc.abstractmethod
    def close(self, speed: float, max_force: float, stop_force: float | None = None,
              shape: str | None = None) -> None:
        """Close towards the grasp `shape` (default: the hand's current grasp) at `speed`
        (m/s or rad/s): each finger stops where its pad feels `stop_force` N (default the
        description's `stop_force`), then squeezes with at most `max_force` N."""

    @abc.abstractmethod
    def set_force(self, max_force: float) -> None:
        """Change the squeezing force (N per pad) of an ongoing close()."""

    def hold(self) -> None:
        """Keep squeezing (controllers with `hold` call it); by default the motors persist."""
        return None

    # -- readings --------------------------------------------------------------------------
    def finger_positions(self) -> np.ndarray:
        """Finger joint positions in `joints` order (m or rad)."""
        return self.robot.q_all[self.dof]

    def finger_velocities(self) -> np.ndarray:
        """Finger joint velocities in `joints` order (m/s or rad/s)."""
        return self.robot.qd_all[self.dof]

    def spread_angle(self) -> float:
        """The spread joint's angle (rad; 0 for a hand without `spread`)."""
        if self._spread_col is None:
            return 0.0
        return float(self.finger_positions()[self._spread_col])

    def pad_forces(self) -> np.ndarray:
        """Filtered normal force (N) on each finger's pad, in finger order (0 without a pad)."""
        forces = self.robot.pad_forces()
        return np.array([0.0 if p is None else forces.get(p, 0.0) for p in self.pad_names])

    def finger_contacts(self, level: float | None = None) -> list[bool]:
        """Per finger: does its pad feel at least `level` N (default `stop_force`)."""
        level = self.stop_force if level is None else level
        forces = self.pad_forces()
        return [p is not None and bool(f >= level)
                for p, f in zip(self.pad_names, forces, strict=True)]

    def opposed(self, touching: Sequence[bool]) -> bool:
        """Whether the touching fingers (per finger, in finger order) oppose each other, by
        the description's `opposition` groups."""
        by_name = dict(zip(self.finger_names, touching, strict=False))
        spread = self.spread_angle()
        return any(o.holds(by_name, spread) for o in self.opposition)

    def settled(self) -> bool:
        """True once the fingers stopped closing (by default: they stopped moving)."""
        return self.is_still()

    def is_fully_closed(self, tolerance: float = 0.002) -> bool:
        """True when every finger reached the `closed` shape (m or rad): nothing between them."""
        closed = self.shape_targets("closed")
        return bool(np.all(np.abs(self.finger_positions() - closed) <= tolerance))

    def is_still(self, tolerance: float = 0.005) -> bool:
        """True when the fingers have (almost) stopped moving (m/s or rad/s)."""
        return bool(np.all(np.abs(self.finger_velocities()) <= tolerance))
