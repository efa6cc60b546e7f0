"""Arm controllers on melfa and panda: grasp, lift, hold by friction, place and release."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from mpc.lower import list_embodiments
from mpc.lower.embodiment import controller_params, description
from mpc.sim.execution.controllers.base import Status
from mpc.sim.execution.sequence import idle, run_sequence
from mpc.sim.robot.robot import Robot, quat_multiply
from mpc.sim.world.world import World

BOX = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.10], "mass": 0.15,
       "position": [0.2, 0.6, 0.05], "orientation": [0, 0, 0], "approach": [0, 0, -1]}
TABLE = {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0}
DOWN = [0.7071068, 0.7071068, 0.0, 0.0]  # tool z down, tool x along task +y
GRASP_Z = 0.07  # tool height: the palm clears the 10 cm box top, the fingertips the table
ARMS = [n for n in list_embodiments() if description(n)["hand"]["kind"] == "parallel"]


def approach_and_grasp() -> list[tuple[str, dict[str, Any]]]:
    est = {"position": BOX["position"], "orientation": [0, 0, 0, 1]}
    common = {"object": "box", "object_pose_estimate": est}
    x, y, _ = BOX["position"]
    return [
        ("transport", {**common, "mode": "free", "hand_shape": "open", "max_velocity": 0.3,
                       "hold": False,
                       "waypoints": [{"position": [x, y, 0.20], "orientation": DOWN}]}),
        ("transport", {**common, "mode": "guarded", "max_velocity": 0.1, "hold": False,
                       "waypoints": [{"position": [x, y, GRASP_Z], "orientation": None}]}),
        # the tool is at its grasp point already: no approach (approach_to is the factory's)
        ("grasp", {**common, "hand_shape": "parallel", "grip_force": 10.0, "approach_to": None}),
    ]


def lift() -> tuple[str, dict[str, Any]]:
    return ("transport", {"mode": "guarded", "hold": True, "max_velocity": 0.15,
                          "waypoints": [{"position": [0.2, 0.6, 0.25], "orientation": None}]})


def run(world: World, robot: Robot, steps: list[Any], log: list[str],
        max_time: float = 8.0) -> list[Status]:
    """Run (controller, overrides) steps: the robot's catalogue parameters, overridden."""
    concrete = [(ctl, controller_params(robot.name, ctl, params)) for ctl, params in steps]
    return run_sequence(world, robot, concrete, log, max_time)


def only_hand_constraints(world: World, robot: Robot) -> bool:
    """Every constraint in the world is inside the robot (the finger coupling)."""
    c = world.client
    infos = [c.getConstraintInfo(c.getConstraintUniqueId(i)) for i in range(c.getNumConstraints())]
    return all(info[0] == robot.id and info[2] == robot.id for info in infos)


@pytest.fixture(params=ARMS)
def rig(request: pytest.FixtureRequest) -> Any:
    world = World({"surface": TABLE, "objects": [BOX]}, seed=0)
    robot = Robot(world, description(request.param))
    yield world, robot
    world.close()


def test_grasp_lift_hold_place_release(rig: Any) -> None:
    world, robot = rig
    log: list[str] = []
    statuses = run(world, robot, [*approach_and_grasp(), lift()], log)
    assert statuses == [Status.SUCCESS] * 4, log
    z_lifted = world.object_pose("box")[0][2]
    assert z_lifted >= 0.05 + 0.10
    idle(world, 1.0)
    pos, orn = world.object_pose("box")
    assert pos[2] == pytest.approx(z_lifted, abs=0.005)  # held by friction for 1 s
    assert all(f > 5.0 for f in robot.pad_forces().values())
    assert only_hand_constraints(world, robot)

    release = {"open_time": 0.5,  # and the factory's clearance for a 5 cm box
               "clear_opening": 0.09, "clear_preshape": "parallel_preshape"}
    statuses = run(world, robot, [("place", {"force_threshold": 2.0, "velocity": 0.04}),
                                  ("release", release)], log)
    assert statuses == [Status.SUCCESS] * 2, log
    assert any("place: support felt" in line for line in log)
    idle(world, 0.3)
    pos, orn = world.object_pose("box")
    assert pos == pytest.approx([0.2, 0.6, 0.05], abs=0.01)
    assert abs(orn[3]) == pytest.approx(1.0, abs=1e-3)  # upright
    assert not robot.hand.closed
    assert robot.tool_pose()[0][2] > GRASP_Z + 0.04  # retreated


def test_grasp_without_object_fails_with_fingers_closed(rig: Any) -> None:
    world, robot = rig
    world.client.removeBody(world.objects.pop("box"))
    log: list[str] = []
    statuses = run(world, robot, approach_and_grasp(), log)
    assert statuses == [Status.SUCCESS, Status.SUCCESS, Status.FAILURE], log
    assert robot.hand.is_fully_closed()
    assert any("nothing grasped" in line for line in log)


def test_guarded_move_stops_on_force_threshold() -> None:
    world = World({"surface": TABLE}, seed=0)
    robot = Robot(world, description("panda"))
    log: list[str] = []
    down = ("transport", {"mode": "guarded", "max_velocity": 0.1, "force_threshold": 5.0,
                          "hold": False,
                          "waypoints": [{"position": [0.2, 0.5, -0.05], "orientation": None}]})
    assert run(world, robot, [down], log) == [Status.SUCCESS]  # a force stop is success
    assert "force" in log[-1] and "short of waypoint 0" in log[-1]
    assert robot.tool_pose()[0][2] > -0.01  # stopped at the table, not through it
    world.close()


def test_constrained_move_keeps_fixed_axes() -> None:
    world = World({"surface": TABLE}, seed=0)
    robot = Robot(world, description("melfa"))
    q0 = robot.tool_pose()[1].copy()
    turn = [0.0, 0.0, np.sin(0.25), np.cos(0.25)]  # 0.5 rad about task z
    target = np.array([0.25, 0.55, 0.25])
    move = ("transport", {"mode": "constrained", "fixed_axes": ["x", "y"], "max_velocity": 0.2,
                          "hold": False,
                          "waypoints": [{"position": target.tolist(),
                                         "orientation": _compose(turn, q0)}]})
    log: list[str] = []
    assert run(world, robot, [move], log) == [Status.SUCCESS], log
    pos, orn = robot.tool_pose()
    assert np.allclose(pos, target, atol=0.004)
    z_axis = np.asarray(world.client.getMatrixFromQuaternion(orn)).reshape(3, 3)[:, 2]
    assert z_axis == pytest.approx([0, 0, -1], abs=0.02)
    world.close()


def _compose(a: list[float], b: np.ndarray) -> list[float]:
    return quat_multiply(a, b).tolist()
