"""A tactile pad is its finger's rigid group: the link it is named by and every link fixed below
it (mpc/sim/robot/sensors.py `rigid_group`, `TactilePads`), or the links `sensors.tactile.links`
lists for it; the shipped robots' pad links have no fixed child, so their pads read as before."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pybullet_data
import pytest
from pybullet_utils.bullet_client import BulletClient

from mpc.lower import list_embodiments
from mpc.lower.embodiment import require
from mpc.resources import data_dir
from mpc.sim.robot.probe import Probe
from mpc.sim.robot.robot import resolve_urdf
from mpc.sim.robot.sensors import TactilePads, rigid_group
from mpc.sim.world.world import pb

PR2 = str(Path(pybullet_data.getDataPath()) / "pr2_gripper.urdf")


class _Clock:
    def __init__(self, client: Any) -> None:
        self.client, self.tick, self.dt = client, 0, 1.0 / 240.0

    def step(self) -> None:
        self.client.stepSimulation()
        self.tick += 1


class _Gripper:
    """pr2_gripper.urdf alone, its base fixed: what TactilePads asks of a robot."""

    def __init__(self) -> None:
        self.client = BulletClient(connection_mode=pb.DIRECT)
        self.id = self.client.loadURDF(PR2, useFixedBase=True)
        self.clock = _Clock(self.client)
        self.links = {self.client.getJointInfo(self.id, j)[12].decode(): j
                      for j in range(self.client.getNumJoints(self.id))}

    def link_index(self, name: str) -> int:
        return self.links[name]

    def contacts_by_link(self) -> dict[int, list[Any]]:
        out: dict[int, list[Any]] = {}
        for pt in self.client.getContactPoints(bodyA=self.id):
            out.setdefault(pt[3], []).append(pt)
        return out


def test_the_pr2_fingers_rigid_groups() -> None:
    g = _Gripper()
    try:
        idx = g.links
        assert rigid_group(g.client, g.id, idx["left_gripper"]) == [idx["left_gripper"], idx["left_tip"]]
        assert rigid_group(g.client, g.id, idx["right_gripper"]) == [idx["right_gripper"], idx["right_tip"]]
        assert rigid_group(g.client, g.id, idx["left_tip"]) == [idx["left_tip"]]
        # the base's children hang on revolute joints: not part of its group
        assert rigid_group(g.client, g.id, -1) == [-1]
    finally:
        g.client.disconnect()


def _pressed_tip(links: dict[str, list[str]] | None) -> dict[str, float]:
    """A 0.5 kg box resting on pr2_gripper's left tip (and nothing else); the pads' readings."""
    g = _Gripper()
    try:
        g.client.setGravity(0, 0, -9.81)
        for name in ("left_gripper", "right_gripper"):  # open (0.4 rad: tips 6 cm apart), held
            j = g.links[name]
            g.client.resetJointState(g.id, j, 0.4)
            g.client.setJointMotorControl2(g.id, j, pb.POSITION_CONTROL, 0.4, force=100.0)
        lo, hi = g.client.getAABB(g.id, g.links["left_tip"])
        half = 0.005
        shape = g.client.createCollisionShape(pb.GEOM_BOX, halfExtents=[half] * 3)
        centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), hi[2] + half]
        g.client.createMultiBody(0.5, shape, -1, centre)
        pads = TactilePads(g, ["left_gripper", "right_gripper"], np.random.default_rng(0),
                           links=links)
        for _ in range(120):
            g.clock.step()
        touched = {pt[3] for pt in g.client.getContactPoints(bodyA=g.id)}
        assert touched == {g.links["left_tip"]}  # the box lies on the tip only
        return pads.forces()
    finally:
        g.client.disconnect()


def test_a_pad_reads_the_tip_fixed_below_its_link() -> None:
    forces = _pressed_tip(None)
    assert forces["left_gripper"] == pytest.approx(0.5 * 9.81, rel=0.1)
    assert forces["right_gripper"] == 0.0
    # named explicitly, the pad reads only the links listed: the moving link alone feels nothing
    alone = _pressed_tip({"left_gripper": ["left_gripper"]})
    assert alone["left_gripper"] == 0.0


def test_no_shipped_pad_link_has_a_fixed_child() -> None:
    """What keeps the shipped robots' pad readings, fingertips and pad boxes as they were."""
    for name in list_embodiments():
        data = require(name).data
        urdf = resolve_urdf(str(data["model"]["urdf"]), Path(data_dir("embodiments")))
        with Probe(urdf) as probe:
            for pad in data["sensors"]["tactile"]["pads"]:
                assert probe.group(probe.links[pad]) == [probe.links[pad]], (name, pad)
