"""The arm's joint motors realise their commands while the hand squeezes: a gear between two
actuated jaws (a loop inside the robot's own multibody) kept the solver from converging on the
wrist motors, and a lift that had to correct the tool sideways stalled 5 mm short. The hand
releases such gears while it squeezes (and keeps the object centred itself: the pick-and-place
of tests/sim/test_grasp_lift_arm.py puts the box down within 1 cm of where it was taken)."""

from __future__ import annotations

import numpy as np
import pytest

from mpc.lower.embodiment import description, list_embodiments
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World

GEARED = [n for n in list_embodiments() if description(n)["hand"]["kind"] == "parallel"]
COMMAND = 0.08  # rad/s on one wrist joint, the others held: the size of a settle's correction


def turn(robot: Robot, joint: int, ticks: int = 60) -> np.ndarray:
    """Command `joint` (arm index) at -COMMAND for `ticks`, the others at 0: the velocities reached."""
    qd = np.zeros(len(robot.arm))
    qd[joint] = -COMMAND
    for _ in range(ticks):
        robot.set_joint_velocities(qd)
        robot.world.step()
    return np.array([s[1] for s in robot.client.getJointStates(robot.id, robot.arm.tolist())])


def squeeze_on_nothing(robot: Robot) -> None:
    """Close the hand on nothing (the jaws meet and squeeze each other) for 0.5 s: every gear
    between squeezing joints is released."""
    robot.hand.close(0.05, 10.0)
    for _ in range(120):
        robot.world.step()
    gears = robot.hand.driven_gears
    assert gears
    assert all(robot.client.getConstraintInfo(g)[10] == 0.0 for g in gears)  # released


def the_wrist_follows_then_the_gears_engage(robot: Robot) -> None:
    """Each wrist joint reaches its command while the hand squeezes; opening the hand puts
    the gears in step again."""
    for joint in range(len(robot.arm) - 3, len(robot.arm)):  # the wrist
        qd = turn(robot, joint)
        assert qd[joint] == pytest.approx(-COMMAND, rel=0.1), (joint, qd)
    robot.hand.command_shape("open")
    assert all(robot.client.getConstraintInfo(g)[10] > 0.0 for g in robot.hand.driven_gears)


@pytest.mark.parametrize("target", GEARED)
def test_the_wrist_follows_its_command_while_the_jaws_squeeze(target: str) -> None:
    world = World({}, seed=0)
    try:
        robot = Robot(world, description(target))
        squeeze_on_nothing(robot)
        the_wrist_follows_then_the_gears_engage(robot)
    finally:
        world.close()


def one_motor(target: str) -> dict:
    """`target`'s description with only the first jaw's drive actuated: the second follows it
    through its gear (a declared coupling, the URDF's mimic, or the two-joint default)."""
    d = description(target)
    hand = dict(d["hand"])
    first = (hand.get("actuated") or hand["joints"])[0]
    hand["actuated"] = [first]
    return {**d, "hand": hand}


@pytest.mark.parametrize("target", GEARED)
def test_a_jaw_that_only_follows_through_a_gear_does_not_stall_the_wrist(target: str) -> None:
    """One motor driving both jaws (the second not in hand.actuated): the gear stayed engaged
    while squeezing and stalled the wrist as before. It is released too, the follower pushing
    its pad with the set force while it is, and both jaws close."""
    world = World({}, seed=0)
    try:
        robot = Robot(world, one_motor(target))
        hand = robot.hand
        assert len(hand.actuated_cols) == 1 and len(hand.squeeze_cols) == 2
        q0 = hand.finger_positions()[hand.squeeze_cols]
        squeeze_on_nothing(robot)
        moved = (hand.finger_positions()[hand.squeeze_cols] - q0) * hand.squeeze_direction
        assert np.all(moved > 0.3 * np.abs(q0 - hand.shape_targets("closed")[hand.squeeze_cols]))
        the_wrist_follows_then_the_gears_engage(robot)
    finally:
        world.close()
