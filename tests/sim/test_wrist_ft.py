"""The wrist F/T reads the load on the hand, whatever holds the fingers (issue 12: the iiwa's
gear-coupled WSG-50 read a third of a drag along its closing axis through the joint reaction)."""

from __future__ import annotations

import numpy as np
import pytest
from support import Pusher

from mpc.lower import list_embodiments
from mpc.lower.embodiment import description
from mpc.sim.robot.robot import Robot, quat_to_matrix
from mpc.sim.world.world import World

# parallel grippers with a wrist F/T (the Panda's and the iiwa's fingers are both mirrored by a
# gear; uji's three-finger hand, held by motors only, keeps the joint reaction: test_bhand.py)
GRIPPERS = [n for n in list_embodiments() if description(n)["sensors"].get("wrist_ft")
            and description(n)["hand"]["kind"] == "parallel"]


@pytest.mark.parametrize("target", GRIPPERS)
def test_a_push_on_a_closed_fingertip_along_the_closing_axis(target: str) -> None:
    """5 N on a fingertip of the closed hand, pressed from outside along the closing axis (a
    slide's drag on its fingers goes this way): the tared F/T reads it within 0.5 N. Through
    the joint reaction the iiwa read 2.8 N of it (and 1.5 N along z), the Panda 0.1 N."""
    data = description(target)
    with World({"objects": []}, seed=0) as world:
        robot = Robot(world, data)
        robot.hold_position()
        robot.hand.command_shape("closed")
        for _ in range(240):
            world.step()
        robot.tare()
        tool, quat = robot.tool_pose()
        rot = quat_to_matrix(quat)
        axis = rot @ np.asarray(data["hand"]["closing_axis"], float)
        pad = robot.link_index(data["sensors"]["tactile"]["pads"][0])
        at = np.array(world.client.getLinkState(robot.id, pad)[0])
        inwards = -axis if float(axis @ (at - tool)) > 0 else axis
        Pusher(world, robot.id, pad, at, 5.0 * inwards, reach=0.08)
        for _ in range(240):
            world.step()
        assert robot.wrist_wrench()[:3] == pytest.approx(rot.T @ (5.0 * inwards), abs=0.5)
