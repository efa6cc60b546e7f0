"""Simulation stage: the two-jaw parallel gripper (Melfa's PG-70, the Panda's gripper)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from mpc.sim.robot.hands.base import Hand
from mpc.sim.robot.interface import RobotModel
from mpc.sim.world.world import pb


class ParallelHand(Hand):
    """A two-jaw parallel gripper: joint q = jaw opening per side, q grows as the jaws open.

    Both jaws are coupled by a JOINT_GEAR constraint between the two finger links (the PG-70's
    single drive, the Panda's mimic joint): a constraint inside the hand, never to an object.
    """

    kind = "parallel"

    def __init__(self, robot: RobotModel, description: Mapping[str, Any]) -> None:
        super().__init__(robot, description)
        if len(self.joints) != 2:
            raise ValueError("a parallel hand has exactly two finger joints")
        self.squeeze_force = 0.0
        self._close_speed = 0.0
        self._couple()
        pad_friction = description.get("pad_friction")
        if pad_friction is not None:
            for link in self.pad_links:
                if link is not None:
                    self.client.changeDynamics(self.body, link,
                                               lateralFriction=float(pad_friction))
        if "open" in self.shapes:
            for j, q in zip(self.joints, self.shapes["open"], strict=True):
                self.client.resetJointState(self.body, int(j), float(q))
            robot.invalidate()
            self.command_shape("open")

    def _couple(self) -> None:
        a, b = (int(j) for j in self.joints)
        cid = self.client.createConstraint(
            self.body, a, self.body, b, jointType=pb.JOINT_GEAR, jointAxis=[1, 0, 0],
            parentFramePosition=[0, 0, 0], childFramePosition=[0, 0, 0])
        self.client.changeConstraint(cid, gearRatio=-1, erp=0.1,
                                     maxForce=float(self.description.get("coupling_force", 50)))

    def close(self, speed: float, max_force: float, stop_force: float | None = None,
              shape: str | None = None) -> None:
        """Close both jaws at `speed` (m/s); once blocked each pushes with `max_force` (N).

        The coupled jaws stop at contact by themselves (velocity control saturating at the
        force), so `stop_force` only sets the level `finger_contacts()` reports by default;
        every grasp shape of a parallel gripper closes the jaws (`shape` is only checked)."""
        if shape is not None:
            self.resolve_shape(shape)
        if stop_force is not None:
            self.stop_force = float(stop_force)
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
