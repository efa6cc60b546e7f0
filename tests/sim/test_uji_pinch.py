"""uji's two-finger pinch (a documented extension shape: README 'Hand shapes').

An object narrower than the gap between F1's and F2's pads side by side (spread 0) passes between
them while F3 pushes it: the 2 cm cube was pushed 1.7 cm and never held (tests/sim/tasks/
small_cube.yaml). The uji hook gives a `pinch_grasp` of such an object the BH8-282's two-finger
pinch instead: spread 90 deg, F1 against F2, F3 open (mpc/lower/hooks/uji.py).
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from support import compile_data

from mpc.lower.embodiment import description
from mpc.lower.hooks.uji import F1_F2_GAP
from mpc.sim.robot.robot import Robot, quat_to_matrix
from mpc.sim.world.world import World

TABLE = {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0}
TASKS = Path(__file__).parent / "tasks"


def small_cube(size: float) -> dict[str, Any]:
    task = copy.deepcopy(yaml.safe_load((TASKS / "small_cube.yaml").read_text()))
    [obj] = task["statemachine"]["environment"]["objects"]
    obj["size"] = [size, size, size]
    obj["position"][2] = size / 2
    return task


def states(bundle: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {s["name"]: s for s in bundle["fsm"]["states"]}


def test_the_gap_between_f1_and_f2_is_the_models() -> None:
    """F1_F2_GAP (0.028 m) is the distance between F1's and F2's pads across the hand at spread
    0, measured on the loaded model's collision boxes."""
    world = World({"surface": TABLE, "objects": []}, seed=0)
    robot = Robot(world, description("uji"))
    robot.reset(robot.home)
    hand = robot.hand
    y = quat_to_matrix(robot.tool_pose()[1])[:, 1]
    edges = []
    for link in hand.pad_links[:2]:
        centre, rot, size = hand._box(link)
        half = float(np.sum(np.abs(rot.T @ y) * size) / 2)   # the box's half extent along y
        edges.append((float(centre @ y) - half, float(centre @ y) + half))
    (_, hi1), (lo2, _) = sorted(edges)
    assert lo2 - hi1 == pytest.approx(F1_F2_GAP, abs=1e-3)
    world.close()


def test_a_cube_narrower_than_the_gap_takes_the_two_finger_pinch() -> None:
    """The 2 cm cube's pinch_grasp (and its preshape move) lower to the two-finger pinch, with
    a note (MPC504) and the preshape's own opening; a 4 cm cube keeps the three-finger pinch
    and the width + 2 x 2 cm opening; a two-finger robot is not affected."""
    bundle, diags = compile_data(small_cube(0.02), "uji", "small_cube.yaml")
    s = states(bundle)
    assert s["preshape"]["params"]["hand_shape"] == "two_finger_pinch_preshape"
    assert s["grasp"]["params"]["hand_shape"] == "two_finger_pinch"
    assert s["grasp"]["params"]["pregrasp_size"] is None
    assert [d.code.code for d in diags].count("MPC504") == 2
    bundle, diags = compile_data(small_cube(0.04), "uji", "small_cube.yaml")
    s = states(bundle)
    assert s["grasp"]["params"]["hand_shape"] == "pinch_grasp"
    assert s["grasp"]["params"]["pregrasp_size"] == pytest.approx(0.08)
    assert "MPC504" not in [d.code.code for d in diags]
    bundle, diags = compile_data(small_cube(0.02), "panda", "small_cube.yaml")
    assert "two_finger" not in str(states(bundle)["grasp"]["params"]["hand_shape"])


def test_the_two_finger_pinch_leaves_f3_open() -> None:
    """F3 is not part of the pinch: it keeps its open posture while F1 and F2 close (held at
    the shape torque; before, the close held it with the squeeze's torque and its own weight
    turned it 0.76 rad down onto the table)."""
    world = World({"surface": TABLE, "objects": []}, seed=0)
    robot = Robot(world, description("uji"))
    robot.reset(robot.home)
    hand = robot.hand
    hand.command_shape("two_finger_pinch_preshape")
    for _ in range(240):
        world.step()
    hand.close(0.8, 2.0, stop_force=1.0, shape="two_finger_pinch")
    for _ in range(720):
        world.step()
    q = hand.finger_positions()
    f1, f3 = hand.fingers[0], hand.fingers[2]
    assert hand.finger_modes()[2] == "shape"
    assert abs(float(q[f3.dof[0]])) < 0.02
    assert float(q[f1.dof[0]]) > 2.0      # F1 closed on nothing, towards 2.443
    assert hand.spread_angle() == pytest.approx(np.pi / 2, abs=0.02)
    world.close()
