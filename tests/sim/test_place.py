"""The place controller (Eq. 4) on a stub robot: a support felt while the grip is gone is no
place. The iiwa dropped a mug as its place began; the wrist then read the jaws meeting the
shelf 19 cm lower as the support, and the release that followed "succeeded" with the mug on
the table, tilted 64 degrees (tests/sim/tasks/shelf_mug.yaml)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from mpc.sim.execution.controllers.base import Context, Status
from mpc.sim.execution.controllers.place import Place

DT = 1.0 / 240.0


class StubHand:
    """Two opposed pads whose readings the test sets."""

    def __init__(self) -> None:
        self.forces = np.array([10.0, 10.0])

    def pad_forces(self) -> np.ndarray:
        return self.forces

    def opposed(self, touching: list[bool]) -> bool:
        return all(touching)

    def hold(self) -> None:
        return None


class StubRobot:
    """A tool that moves with the commanded velocity; a wrist F/T whose reading the test sets."""

    has_wrist_ft = True
    wrist_ft = None   # the sensor's model (its noise): none, the reading is the test's
    tactile = None

    def __init__(self) -> None:
        self.hand = StubHand()
        self.p = np.array([0.0, 0.5, 0.3])
        self.q = np.array([1.0, 0.0, 0.0, 0.0])
        self.v = np.zeros(3)
        self.wrench = np.zeros(6)

    def tare(self) -> None:
        return None

    def tool_pose(self) -> tuple[np.ndarray, np.ndarray]:
        return self.p.copy(), self.q.copy()

    def tool_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        return self.v.copy(), np.zeros(3)

    def set_tool_velocity(self, v: Any, w: Any) -> None:
        self.v = np.asarray(v, float)

    def hold_position(self) -> None:
        self.v = np.zeros(3)

    def tool_rotation(self) -> np.ndarray:
        # the quaternion [1, 0, 0, 0] (x, y, z, w): a half turn about x, the tool's z down
        return np.diag([1.0, -1.0, -1.0])

    def wrist_wrench(self) -> np.ndarray:
        return self.wrench


PARAMS = {"direction": [0.0, 0.0, -1.0], "velocity": 0.05, "force_threshold": 4.0,
          "max_distance": 0.3, "stall_time": 0.25, "hold": True, "control_rate": 240}


def place(pads_off_at: float | None, force_at: float) -> tuple[Status, str]:
    """Run the place: the pads go quiet at `pads_off_at` s, the wrist reads 5 N from `force_at`."""
    robot = StubRobot()
    ctx = Context(robot=robot)  # type: ignore[arg-type]
    controller = Place(dict(PARAMS))
    status = Status.RUNNING
    while status is Status.RUNNING and ctx.time < 5.0:
        if pads_off_at is not None and ctx.time >= pads_off_at:
            robot.hand.forces = np.zeros(2)
        if ctx.time >= force_at:
            # the support pushes the object up: on the hand world +z, tool -z (the tool points down)
            robot.wrench = np.array([0.0, 0.0, -5.0, 0.0, 0.0, 0.0])
        status = controller.tick(ctx)
        robot.p = robot.p + robot.v * DT
        ctx.time += DT
    return status, ctx.log[-1] if ctx.log else ""


def test_place_with_the_grip_held_succeeds_at_the_support() -> None:
    status, _ = place(None, 1.0)
    assert status is Status.SUCCESS


def test_a_grip_lost_during_the_place_is_a_failure() -> None:
    # the pads go quiet at 0.2 s (the object dropped); the jaws meet something at 1 s
    status, note = place(0.2, 1.0)
    assert status is Status.FAILURE
    assert "grasp lost" in note


@pytest.mark.parametrize("when", [0.5 - 5 * DT, 0.5])
def test_a_support_felt_with_the_grip_gone_is_a_failure(when: float) -> None:
    # the pads go quiet as (or just before) the wrist reads the contact: sooner than LOST_TIME
    status, note = place(when, 0.5)
    assert status is Status.FAILURE
    assert "object was lost" in note


class StubTactile:
    def __init__(self) -> None:
        self.load = np.zeros(3)

    def load_change(self) -> np.ndarray:
        return self.load


class TactileRobot(StubRobot):
    """The Melfa's way: no wrist F/T, the pads' load change is the force."""

    has_wrist_ft = False

    def __init__(self) -> None:
        super().__init__()
        self.tactile = StubTactile()  # type: ignore[assignment]
        self.hand.work_point = lambda: np.zeros(3)  # type: ignore[attr-defined]

    def stop(self) -> None:
        self.v = np.zeros(3)


TRANSPORT = {"waypoints": [{"position": [0.0, 0.5, 0.0]}], "mode": "guarded", "fixed_axes": [],
             "force_threshold": 3.0, "hold": True, "hand_shape": None, "max_velocity": 0.05,
             "max_angular_velocity": 1.0, "max_acceleration": 0.5, "position_tolerance": 0.005,
             "orientation_tolerance": 0.05, "settle_timeout": 2.0, "joint_speed_scale": 0.5,
             "control_rate": 240}


@pytest.mark.parametrize("pads_quiet", [False, True])
def test_a_transport_force_stop_with_every_pad_quiet_is_a_failure(pads_quiet: bool) -> None:
    """The Melfa's place: the pads' load changes by 4 N at 0.5 s, as a support taking the
    object's weight would make it, or as the object leaving the pads does (they go quiet)."""
    from mpc.sim.execution.controllers.transport import Transport

    robot = TactileRobot()
    ctx = Context(robot=robot)  # type: ignore[arg-type]
    controller = Transport(dict(TRANSPORT))
    status = Status.RUNNING
    while status is Status.RUNNING and ctx.time < 5.0:
        if ctx.time >= 0.5:
            robot.tactile.load = np.array([0.0, 0.0, 4.0])
            if pads_quiet:
                robot.hand.forces = np.zeros(2)
        status = controller.tick(ctx)
        robot.p = robot.p + robot.v * DT
        ctx.time += DT
    assert status is (Status.FAILURE if pads_quiet else Status.SUCCESS), ctx.log
    if pads_quiet:
        assert "the object was lost" in ctx.log[-1]


@pytest.mark.parametrize("pads", [(3.0, 0.0), (0.0, 0.0)])
def test_a_guarded_motion_stopped_short_says_what_blocked_it(pads: tuple[float, float]) -> None:
    """A preshape descent whose open jaws land on the object (the tool cannot move on) ends
    "waypoint 0 not reached", and says which pads read the contact."""
    from mpc.sim.execution.controllers.transport import Transport

    robot = TactileRobot()
    robot.hand.finger_names = ["left", "right"]  # type: ignore[attr-defined]
    robot.hand.forces = np.array(pads)
    ctx = Context(robot=robot)  # type: ignore[arg-type]
    controller = Transport({**TRANSPORT, "force_threshold": None, "hold": False,
                            "waypoints": [{"position": [0.0, 0.5, 0.28]}]})
    status = Status.RUNNING
    while status is Status.RUNNING and ctx.time < 10.0:
        status = controller.tick(ctx)  # the tool stays where it is: blocked
        ctx.time += DT
    assert status is Status.FAILURE
    assert "waypoint 0 not reached (20.0 mm off" in ctx.log[-1]
    assert ("the pads of left read 3.0 N: blocked by contact" in ctx.log[-1]) == any(pads)
