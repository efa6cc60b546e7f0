"""The release on uji (Eq. 5): it lets go of an object wider than its estimate and of one wedged
between F1 and F2, as the BH8-282's motors open against nothing but the object."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from mpc.lower.embodiment import controller_params, description
from mpc.lower.params import PREGRASP_MARGIN
from mpc.sim.execution.controllers.base import Status
from mpc.sim.execution.controllers.release import FINGER_CLEARANCE
from mpc.sim.execution.sequence import idle, run_sequence
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World

TABLE = {"position": [0.2, 0.55], "size": [1.0, 0.9], "height": 0.0}
DOWN = [1.0, 0.0, 0.0, 0.0]          # tool z down, tool x (the closing axis) along task x
X, Y = 0.2, 0.55


def release(**overrides: Any) -> tuple[str, dict[str, Any]]:
    # the factory's clearance for the planner's 5 cm estimate, along the grasp's preshape
    params = {"clear_opening": 0.09, "clear_preshape": "pinch_grasp_preshape", **overrides}
    return "release", controller_params("uji", "release", params)


def move(z: float) -> tuple[str, dict[str, Any]]:
    return "transport", controller_params("uji", "transport", {
        "mode": "free", "hold": False, "max_velocity": 0.3,
        "waypoints": [{"position": [X, Y, z], "orientation": DOWN}]})


def hand_at(z: float, objects: list[dict[str, Any]] | None = None) -> tuple[World, Robot]:
    world = World({"surface": TABLE, "objects": objects or []}, seed=0)
    robot = Robot(world, description("uji"))
    log: list[str] = []
    assert run_sequence(world, robot, [move(z)], log, 10.0) == [Status.SUCCESS], log
    return world, robot


def test_the_clearance_is_the_pregrasp_margin() -> None:
    assert FINGER_CLEARANCE == PREGRASP_MARGIN


def test_lets_go_of_an_object_wider_than_its_estimate() -> None:
    """A 12 cm wide box held by the pads (the estimate said 5 cm): opening back to the
    estimate's 9 cm clearance would squeeze it; the pads open to 12 + 2 x 2 cm instead."""
    box = {"name": "wide", "shape": "box", "size": [0.12, 0.05, 0.06], "mass": 0.1,
           "position": [X, Y, 0.03], "orientation": [0, 0, 0]}
    world, robot = hand_at(0.20, [box])
    hand = robot.hand
    hand.command_preshape("pinch_grasp_preshape", opening=0.135)
    idle(world, 1.0)
    # the pads' centre at the box's mid-height: the tool that far above it
    pads = [robot.link_pose(link)[0][2] for link in hand.pad_links if link is not None]
    drop = robot.tool_pose()[0][2] - float(np.mean(pads))
    log: list[str] = []
    assert run_sequence(world, robot, [move(0.03 + drop)], log, 10.0) == [Status.SUCCESS], log
    hand.command_preshape("pinch_grasp_preshape", opening=0.11)   # press on its ends
    idle(world, 1.0)
    assert all(hand.finger_contacts()), hand.pad_forces()
    statuses = run_sequence(world, robot, [release()], log, 10.0)
    assert statuses == [Status.SUCCESS], log
    assert any("hand open to 1" in line for line in log), log    # 0.16 m, not 90 mm
    assert not any(hand.finger_contacts())
    world.close()


@pytest.mark.parametrize("jammed", ["spherical_preshape", None])
def test_an_object_wedged_between_f1_and_f2_is_let_go(jammed: str | None) -> None:
    """A 3.2 cm cube wedged in the 2.8 cm gap between F1 and F2 (side by side at spread 0)
    stays in the hand at the clearance and opened flat (without `jammed_shape`); the spread
    lets it go."""
    world, robot = hand_at(0.25)
    hand = robot.hand
    hand.command_preshape("pinch_grasp_preshape", opening=0.09)
    idle(world, 1.0)
    f1, f2 = (robot.link_pose(hand.pad_links[k])[0] for k in (0, 1))
    across = (f2 - f1) / np.linalg.norm(f2 - f1)
    yaw = float(np.degrees(np.arctan2(across[1], across[0])))
    cube = {"name": "cube", "shape": "box", "size": [0.032, 0.03, 0.03], "mass": 0.05,
            "position": ((f1 + f2) / 2).tolist(), "orientation": [0, 0, yaw]}
    world.objects["cube"] = world.add_body(cube)
    idle(world, 0.5)
    held = world.object_pose("cube")[0][2]
    assert held > 0.1, "the cube is wedged between the fingers"
    log: list[str] = []
    statuses = run_sequence(world, robot, [release(jammed_shape=jammed)], log, 10.0)
    idle(world, 1.0)
    assert statuses == [Status.SUCCESS], log
    if jammed is None:     # the hand opened flat still carries it between F1 and F2
        assert world.object_pose("cube")[0][2] > held
        assert any(hand.finger_contacts())
    else:
        assert any("opening to spherical_preshape" in line for line in log), log
        assert world.object_pose("cube")[0][2] < 0.03     # on the table
        assert not any(hand.finger_contacts())
    world.close()
