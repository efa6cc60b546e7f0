"""A parallel hand presses a fixed box with the force it is set to, not one set by its closing
speed: the Melfa's PG-70 levelled off at about 31 N under a 60 N grip (its velocity motor met
its target speed against the pads' soft contact at a force in proportion to the speed)."""

from __future__ import annotations

import numpy as np
import pytest

from mpc.lower.embodiment import controller_params, description
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World

AT = [0.2, 0.5, 0.3]


@pytest.mark.parametrize(("target", "grip"), [("melfa", 15.0), ("melfa", 60.0),
                                               ("melfa", 100.0), ("panda", 20.0)])
def test_the_pads_press_the_set_force_whatever_the_closing_speed(target: str, grip: float) -> None:
    world = World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0},
                   "objects": []}, seed=0)
    try:
        robot = Robot(world, description(target))
        robot.reset(robot.ik(AT, [1.0, 0.0, 0.0, 0.0]))
        robot.hold_position()
        world.add_body({"shape": "box", "size": [0.04, 0.04, 0.03], "position": AT}, static=True)
        hand = robot.hand
        speed = float(controller_params(target, "grasp")["close_velocity"])
        for close in (speed, 0.5 * speed):  # the force may not follow the speed
            hand.command_shape("open")
            for _ in range(int(1.0 / world.dt)):
                world.step()
            hand.close(close, grip)
            for _ in range(int(1.5 / world.dt)):
                world.step()
            forces = hand.pad_forces()
            assert forces == pytest.approx([grip, grip], rel=0.05), (close, forces)
            assert not hand.is_fully_closed()
        assert np.all(np.abs(hand.finger_positions() - 0.02) < 0.002)  # on the box's faces
    finally:
        world.close()
