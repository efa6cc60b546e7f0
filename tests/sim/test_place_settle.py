"""The place's contact rule: the support's push against the motion, on a settled tare.

user10's edge_params task (a 0.2 kg brick gripped at 20 N, lifted by a transport at 2 m/s and
10 m/s^2, then a place at the catalogue's 0.03 m/s and 4 N) reported "support felt" with the
brick in the air: on panda after 0 mm (brick at z 0.232: it rocked between the jaws, +-3.7 N
across them, the tared norm 8.4 N at once), on uji after 74 mm (z 0.169: the tare caught the
stop's transient and the reading relaxed 4 N along the motion within 1 s)."""

from __future__ import annotations

from itertools import pairwise
from typing import Any

import numpy as np
import pytest
from support import compile_data
from test_place import PARAMS, StubRobot

from mpc.lower.embodiment import list_embodiments, require
from mpc.lower.params import ft_limits
from mpc.sim.execution.controllers.base import Context, Status
from mpc.sim.execution.controllers.place import SETTLE_MAX, Place
from mpc.sim.execution.runner import run

DT = 1.0 / 240.0


class TaringRobot(StubRobot):
    """A stub whose wrist reading is a function of time, tared like the real sensor's."""

    def __init__(self, force: Any) -> None:
        super().__init__()
        self.force = force          # time -> the untared wrench (tool axes)
        self.now = 0.0
        self.bias = np.zeros(6)

    def tare(self) -> None:
        self.bias = self.force(self.now)

    def wrist_wrench(self) -> np.ndarray:
        return self.force(self.now) - self.bias


def descend(force: Any, support_at: float = 0.2) -> tuple[Status, str, float, list[float]]:
    """Run the place from z 0.3 (tool down) onto a support at `support_at` (15 N against the
    motion there, on top of `force(t)`); the status, the last note, the tool's z at the end and
    the commanded speeds along the motion."""
    def reading(t: float) -> np.ndarray:
        w = np.asarray(force(t), dtype=float)
        if robot.p[2] <= support_at:
            w = w + np.array([0.0, 0.0, -15.0, 0.0, 0.0, 0.0])   # tool -z: world up
        return w

    robot = TaringRobot(reading)
    ctx = Context(robot=robot)  # type: ignore[arg-type]
    controller = Place(dict(PARAMS))
    status, speeds = Status.RUNNING, []
    while status is Status.RUNNING and ctx.time < 5.0:
        robot.now = ctx.time
        status = controller.tick(ctx)
        speeds.append(-float(robot.v[2]))
        robot.p = robot.p + robot.v * DT
        ctx.time += DT
    return status, ctx.log[-1] if ctx.log else "", float(robot.p[2]), speeds


def test_a_still_start_descends_from_the_first_tick() -> None:
    """A reading that does not move costs nothing: the ramp starts at the first tick (0, then
    velocity x dt / 0.2 s) and never pauses, as it did before the settle check."""
    status, note, z, speeds = descend(lambda t: np.zeros(6))
    assert status is Status.SUCCESS and "support felt" in note
    assert speeds[0] == 0.0
    assert speeds[1] == pytest.approx(PARAMS["velocity"] * DT / 0.2)
    assert all(s > 0 for s in speeds[1:-1])
    assert z == pytest.approx(0.2, abs=0.002)


def test_a_force_across_the_motion_is_no_support() -> None:
    """The Panda's brick rocking across the jaws: +-8 N along the tool's y, never settling."""
    status, note, z, _ = descend(lambda t: np.array([0.0, 8.0 * np.sin(2 * np.pi * 2 * t),
                                                     0.0, 0.0, 0.0, 0.0]))
    assert status is Status.SUCCESS and "support felt" in note
    assert z == pytest.approx(0.2, abs=0.002)   # at the support, not at the start (0.3)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_transient_at_the_start_is_tared_once_settled(sign: float) -> None:
    """uji's wrist after a 10 m/s^2 stop: the reading relaxes by 6 N (time constant 0.1 s)
    along the motion's axis, either way. The place holds still until it settles, tares, then
    descends to the support."""
    status, note, z, speeds = descend(
        lambda t: np.array([0.0, 0.0, sign * 6.0 * (1 - np.exp(-t / 0.1)), 0, 0, 0]))
    assert status is Status.SUCCESS and "support felt" in note
    assert z == pytest.approx(0.2, abs=0.002)
    # it may start down in the first 1/30 s (the settle check's window), then holds until the
    # reading moves under 0.1 N in 1/30 s: 6 N / 0.1 s e^(-t / 0.1 s) x 1/30 s, t > 0.3 s
    held = [k for k, s in enumerate(speeds[:-1]) if s == 0.0]
    assert 0.3 < (held[-1] + 1) * DT < SETTLE_MAX


def brick_task() -> dict[str, Any]:
    """user10's edge_params with the place at the catalogue's defaults (and time to get down)."""
    def state(name: str, kind: str, **params: Any) -> dict[str, Any]:
        return {"name": name, "type": kind, **params}

    states = [
        state("approach", "move", movement="free", hand_shape="open", object="brick",
              distance=0.3, velocity=2.0, acceleration=10.0),
        state("preshape", "move", movement="guarded", hand_shape="pinch_grasp_preshape",
              object="brick", velocity=0.1),
        state("grasp", "grasp", hand_shape="pinch_grasp", object="brick", grip_force=20.0,
              velocity=2.0),
        state("lift", "transport", movement="constrained", fixed_axes=["x", "y", "z"],
              path=[{"position": [0.2, 0.6, 0.25]}], velocity=2.0, acceleration=10.0),
        state("down", "place", object="brick"),
        state("success_end", "success"), state("fail_end", "failure")]
    names = ["approach", "preshape", "grasp", "lift", "down", "success_end"]
    transitions = []
    for origin, destination in pairwise(names):
        held = origin in ("grasp", "lift")
        transitions += [
            {"origin": origin, "destination": destination,
             "events": ["success", "grasp_stable"] if held else ["success"]},
            {"origin": origin, "destination": "fail_end",
             "events": [{"timeout": {"duration": 25}}]},
            {"origin": origin, "destination": "fail_end", "events": ["failure"]}]
    return {"statemachine": {
        "name": "edge_params",
        "environment": {
            "surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0},
            "objects": [{"name": "brick", "shape": "box", "size": [0.05, 0.05, 0.08],
                         "mass": 0.2, "position": [0.2, 0.6, 0.04], "approach": [0, 0, -1],
                         "friction": 5.0}]},
        "states": states, "transitions": transitions}}


def _with_wrist_ft() -> list[str]:
    return [name for name in list_embodiments() if ft_limits(require(name)) is not None]


@pytest.mark.slow
@pytest.mark.parametrize("robot", _with_wrist_ft())
def test_a_brick_lifted_fast_is_placed_on_the_table(robot: str) -> None:
    """Seed 0, every robot with a wrist F/T: the place ends with the brick on the table (its
    centre 4 cm up), not where the fast lift left it (before: panda z 0.232 after 0 mm, uji
    z 0.169 after 74 mm)."""
    bundle, _ = compile_data(brick_task(), robot, "edge_params.yaml")
    down = next(s for s in bundle["fsm"]["states"] if s["name"] == "down")
    assert down["implementation"] == "place"
    trace = run(bundle, seed=0, max_time=60.0)
    assert trace["outcome"] == "success", (trace["reason"], trace["visited"])
    brick = np.array(trace["objects"]["brick"]["final"]["position"])
    assert brick[2] < 0.04 + 0.01, brick


class PadLoad:
    """The Melfa's pads: their summed load change (world frame, the force on the pads)."""

    threshold = 0.05

    def __init__(self) -> None:
        self.load = np.zeros(3)

    def load_change(self) -> np.ndarray:
        return self.load


@pytest.mark.parametrize("shift", [0.0, 6.0])
def test_the_pads_feel_the_support_against_the_motion_only(shift: float) -> None:
    """Without a wrist F/T: the object shifting in the jaws (6 N across the motion, world x)
    is no support; the support taking the weight off the pads (4 N up) is."""
    robot = StubRobot()
    robot.has_wrist_ft = False   # type: ignore[misc]
    robot.tactile = PadLoad()    # type: ignore[assignment]
    ctx = Context(robot=robot)  # type: ignore[arg-type]
    controller = Place(dict(PARAMS))
    status = Status.RUNNING
    while status is Status.RUNNING and ctx.time < 5.0:
        if ctx.time > 0.5:
            robot.tactile.load = np.array([shift, 0.0, 0.0])
        if robot.p[2] <= 0.2:
            robot.tactile.load = np.array([shift, 0.0, 4.0])
        status = controller.tick(ctx)
        robot.p = robot.p + robot.v * DT
        ctx.time += DT
    assert status is Status.SUCCESS and "tactile load" in ctx.log[-1]
    assert robot.p[2] == pytest.approx(0.2, abs=0.002)
