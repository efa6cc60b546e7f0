"""A hand shape set by reset (the openings table, the compiler's probe) is the shape the live
hand reaches: uji's spread turns F1 and F2 together (`spread: {mirror: finger2_spread_joint}`,
a joint outside `hand.joints`), and before `Hand.set_fingers` every reset left F2 at spread 0."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mpc.asm import load
from mpc.lower import compile_asm, reach
from mpc.lower.embodiment import description, require
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World

TABLE = {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0}
TASKS = Path(__file__).parent / "tasks"
SHAPES = ("two_finger_pinch_preshape", "spherical_preshape")   # spread 90 and 60 deg


def still(world: World, robot: Robot) -> None:
    """Step until the fingers and both spread joints stop (at most 4 s)."""
    hand, c = robot.hand, world.client
    spreads = [int(hand.joints[hand._spread_col]), hand.mirror_joint]
    for tick in range(960):
        world.step()
        if tick > 24 and hand.is_still() and all(
                abs(c.getJointState(robot.id, j)[1]) < 1e-3 for j in spreads):
            return
    raise AssertionError("the hand did not come to rest")


def live_pad_boxes(robot: Robot) -> dict[str, np.ndarray]:
    """F1's and F2's pads' bounding boxes (pybullet's AABBs, world) in the tool frame (low,
    high; m), live: at home the tool's axes are the world's up to signs (within 0.0014 rad:
    the boxes' corners move < 0.1 mm), so a world AABB maps to the tool-frame one."""
    hand, c = robot.hand, robot.client
    pos, rot = np.asarray(robot.tool_pose()[0]), robot.tool_rotation()
    out = {}
    for f, link in zip(hand.finger_names[:2], hand.pad_links[:2], strict=True):
        corners = np.array(c.getAABB(robot.id, int(link)))
        local = (corners - pos) @ rot
        out[f] = np.array([local.min(axis=0), local.max(axis=0)])
    return out


@pytest.mark.parametrize("shape", SHAPES)
def test_a_shape_set_by_reset_is_the_driven_one(shape: str) -> None:
    """With the hand reset to a shape whose spread is not 0, F2's spread joint (the mirror)
    equals F1's, and the opening by reset, the openings table's and the probe's F1 and F2 pad
    boxes are the live hand's after driving the shape (command it, step until still), to 1 mm
    (before: F2 at spread 0, the two-finger pinch's table 0.1717 m against 0.2376 m live)."""
    world = World({"surface": TABLE, "objects": []}, seed=0)
    robot = Robot(world, description("uji"))
    robot.reset(robot.home)
    hand, c = robot.hand, world.client
    spread = int(hand.joints[hand._spread_col])
    saved = hand.finger_state()
    hand.set_fingers(hand.shape_targets(shape))
    assert c.getJointState(robot.id, hand.mirror_joint)[0] == pytest.approx(
        c.getJointState(robot.id, spread)[0], abs=1e-9)
    by_reset = hand.pad_opening()
    hand.restore_fingers(saved)
    # the openings table (Hand._tabulate_openings) at the preshape (s = 1)
    s, widths = hand._openings[shape]
    table = float(np.interp(1.0, s, widths))
    # the compiler's probe (mpc/lower/reach.py): F1's and F2's pad boxes in the tool frame
    probe = reach.probe(require("uji"))
    assert probe is not None
    probed = probe.pad_boxes(shape)

    hand.command_shape(shape)
    still(world, robot)
    assert c.getJointState(robot.id, hand.mirror_joint)[0] == pytest.approx(
        c.getJointState(robot.id, spread)[0], abs=2e-3)
    live = hand.pad_opening()
    assert by_reset == pytest.approx(live, abs=1e-3)
    assert table == pytest.approx(live, abs=1e-3)
    for f, box in live_pad_boxes(robot).items():
        assert np.array(probed[f]) == pytest.approx(box, abs=1e-3), f
    world.close()


def test_the_lying_can_fits_the_two_finger_pinchs_opening() -> None:
    """The 5 cm lying can (tests/sim/tasks/lying_cylinder.yaml) compiles for uji without MPC507:
    the probe sees the pinch preshape's pads 0.2376 m apart less the pads' stretch, not F1
    against F2 left at spread 0 (before: "the pads open to 82.8 mm", 16.4 mm a side)."""
    asm, diags = load(TASKS / "lying_cylinder.yaml")
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, "uji")
    assert bundle is not None, diags
    assert "MPC507" not in [d.code.code for d in diags], diags
