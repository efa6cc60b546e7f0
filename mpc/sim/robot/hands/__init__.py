"""Simulation stage: hands: the Hand interface, the parallel gripper, and `make_hand`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from mpc.sim.world.world import pb

if TYPE_CHECKING:
    from mpc.sim.robot.robot import Robot

OPEN_SHAPES = ("open",)


class Hand:
    """A hand's finger joints, its named shapes and the commands every controller may use."""

    kind = "hand"

    def __init__(self, robot: Robot, description: Mapping[str, Any]) -> None:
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
        self.closed = False
        self.shape: str | None = None
        points = description.get("work_points") or {}
        self.work_points = {k: np.asarray(v, float) for k, v in points.items()}

    def work_point(self) -> np.ndarray:
        """Where, in the tool frame, the hand in its current shape meets what it moves against.

        The tool point is the grasp centre; a shape may name another point (`hand.work_points`):
        a three-finger hand closed into a fist pushes with its curled fingers, well behind it."""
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
        """Finger joint targets of a shape."""
        return self.shapes[self.resolve_shape(name)]

    def command_shape(self, name: str, speed: float | None = None,
                      max_force: float | None = None) -> None:
        """Drive the fingers to a named shape (position control, speed- and force-limited)."""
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
        """Open the hand fully."""
        self.command_shape("open", speed)

    def close(self, speed: float, max_force: float) -> None:
        """Close on whatever is between the fingers, pushing with at most `max_force`."""
        raise NotImplementedError

    def set_force(self, max_force: float) -> None:
        """Change the squeezing force of an ongoing close()."""
        raise NotImplementedError

    def hold(self) -> None:
        """Keep squeezing (controllers with `hold` call it); by default the motors persist."""

    def finger_positions(self) -> np.ndarray:
        """Finger joint positions in description order."""
        return self.robot.q_all[self.dof]

    def finger_velocities(self) -> np.ndarray:
        """Finger joint velocities in description order."""
        return self.robot.qd_all[self.dof]

    def is_fully_closed(self, tolerance: float = 0.002) -> bool:
        """True when every finger reached the `closed` shape (nothing between them)."""
        closed = self.shape_targets("closed")
        return bool(np.all(np.abs(self.finger_positions() - closed) <= tolerance))

    def is_still(self, tolerance: float = 0.005) -> bool:
        """True when the fingers have (almost) stopped moving."""
        return bool(np.all(np.abs(self.finger_velocities()) <= tolerance))


class ParallelHand(Hand):
    """A two-jaw parallel gripper: joint q = jaw opening per side, q grows as the jaws open.

    Both jaws are coupled by a JOINT_GEAR constraint between the two finger links (the PG-70's
    single drive, the Panda's mimic joint): a constraint inside the hand, never to an object.
    """

    kind = "parallel"

    def __init__(self, robot: Robot, description: Mapping[str, Any]) -> None:
        super().__init__(robot, description)
        if len(self.joints) != 2:
            raise ValueError("a parallel hand has exactly two finger joints")
        self.squeeze_force = 0.0
        self._close_speed = 0.0
        self._couple()
        pad_friction = description.get("pad_friction")
        if pad_friction is not None:
            for link in self._pad_links():
                self.client.changeDynamics(self.body, link, lateralFriction=float(pad_friction))
        if "open" in self.shapes:
            for j, q in zip(self.joints, self.shapes["open"], strict=True):
                self.client.resetJointState(self.body, int(j), float(q))
            robot.invalidate()
            self.command_shape("open")

    def _pad_links(self) -> list[int]:
        tactile = (self.robot.description.get("sensors") or {}).get("tactile") or {}
        return [self.robot.link_index(n) for n in tactile.get("pads") or []]

    def _couple(self) -> None:
        a, b = (int(j) for j in self.joints)
        cid = self.client.createConstraint(
            self.body, a, self.body, b, jointType=pb.JOINT_GEAR, jointAxis=[1, 0, 0],
            parentFramePosition=[0, 0, 0], childFramePosition=[0, 0, 0])
        self.client.changeConstraint(cid, gearRatio=-1, erp=0.1,
                                     maxForce=float(self.description.get("coupling_force", 50)))
        self.coupling = cid

    def close(self, speed: float, max_force: float) -> None:
        """Close both jaws at `speed` (m/s); once blocked each pushes with `max_force` (N)."""
        self._close_speed = min(abs(speed), self.max_speed)
        self.set_force(max_force)
        self.closed = True
        self.shape = None

    def set_force(self, max_force: float) -> None:
        """Change the jaw force of an ongoing close (velocity control saturates at this force)."""
        self.squeeze_force = float(np.clip(max_force, 0.0, self.max_force))
        n = len(self.joints)
        self.client.setJointMotorControlArray(
            self.body, self.joints.tolist(), pb.VELOCITY_CONTROL,
            targetVelocities=[-self._close_speed] * n, forces=[self.squeeze_force] * n)

    def width(self) -> float:
        """Sum of both jaw openings (m)."""
        return float(np.sum(self.finger_positions()))


def make_hand(robot: Robot, description: Mapping[str, Any]) -> Hand:
    """The Hand for `hand.kind`: parallel or three_finger."""
    kind = description.get("kind", "parallel")
    if kind == "parallel":
        return ParallelHand(robot, description)
    if kind == "three_finger":
        from mpc.sim.robot.hands.three_finger import ThreeFingerHand

        return ThreeFingerHand(robot, description)
    raise ValueError(f"unknown hand kind {kind!r}")
