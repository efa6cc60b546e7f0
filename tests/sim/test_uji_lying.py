"""A cylinder lying on its side on uji (tests/sim/tasks/lying_cylinder.yaml and variants).

F3 against F1 and F2 rolled it: the cylindrical close lifted the 2.5 cm x 10 cm can 18.5 cm but
turned 116 deg about its own axis (F3 pushing twice a finger's force, the pads' normals tilted
by the curved side), the three-finger pinch 30 deg. The uji hook now grasps a lying cylinder
that fits the two-finger pinch's preshape with it: F1 against F2 with equal forces, on the
can's flat end faces at the roll the factory chooses (mpc/lower/hooks/uji.py `_pinched_lying`).
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from support import compile_asm, compile_data

from mpc.asm.read import read_bytes
from mpc.lower.embodiment import description
from mpc.lower.hooks.uji import PINCH_OPENING
from mpc.sim.execution.runner import run
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World

TASK = Path(__file__).parent / "tasks" / "lying_cylinder.yaml"


def lying(radius: float, length: float, orientation: list[float],
          xy: tuple[float, float] = (0.2, 0.6)) -> dict[str, Any]:
    """lying_cylinder.yaml with another can: radius, length, orientation (deg), where."""
    task = copy.deepcopy(yaml.safe_load(TASK.read_text()))
    [obj] = task["statemachine"]["environment"]["objects"]
    obj.update(size=[radius, length], orientation=orientation,
               position=[xy[0], xy[1], radius if abs(orientation[0]) + abs(orientation[1])
                         else length / 2])
    lift = next(s for s in task["statemachine"]["states"] if s["name"] == "lift")
    lift["path"] = [{"position": [xy[0], xy[1], 0.17]}]
    return task


def grasp_params(bundle: dict[str, Any]) -> dict[str, Any]:
    return next(s["params"] for s in bundle["fsm"]["states"] if s["name"] == "grasp")


def angle_deg(q0: list[float], q1: list[float]) -> float:
    dot = abs(float(np.dot(q0, q1)))
    return float(np.degrees(2.0 * np.arccos(min(dot, 1.0))))


def test_the_pinch_preshape_opening_is_the_models() -> None:
    """PINCH_OPENING (0.237 m) is F1's pad face to F2's in the two-finger pinch's preshape,
    measured on the loaded model (Hand.pad_opening follows the spread's opposition)."""
    world = World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0]}, "objects": []},
                  seed=0)
    robot = Robot(world, description("uji"))
    robot.reset(robot.home)
    robot.hand.command_shape("two_finger_pinch_preshape")
    for _ in range(480):
        world.step()
    assert robot.hand.pad_opening() == pytest.approx(PINCH_OPENING, abs=2e-3)
    world.close()


def test_a_lying_cylinder_that_fits_takes_the_two_finger_pinch() -> None:
    """The lying 10 cm can (axis along y or x) lowers to the two-finger pinch with its own
    preshape opening and a note (MPC504); the same can upright keeps the cylindrical close; a
    lying one longer than the pinch's opening less a finger a side (0.197 m) takes the pinch
    across its axis (test_a_long_lying_cylinder_is_pinched_across_its_axis)."""
    for orientation in ([90, 0, 0], [0, 90, 0], [90, 0, 45]):
        bundle, diags = compile_data(lying(0.025, 0.10, orientation), "uji", "lying.yaml")
        params = grasp_params(bundle)
        assert params["hand_shape"] == "two_finger_pinch", orientation
        assert params["pregrasp_size"] is None
        assert any(d.code.code == "MPC504" and "'grasp'" in d.message for d in diags)
    bundle, _ = compile_data(lying(0.025, 0.10, [0, 0, 0]), "uji", "upright.yaml")
    assert grasp_params(bundle)["hand_shape"] == "cylindrical"


def closing_directions(bundle: dict[str, Any]) -> dict[str, np.ndarray]:
    """Per state with a waypoint orientation, the task-frame directions of tool x (F3
    against F1 and F2) and tool y (the two-finger pinch's F1 against F2) at its last one."""
    out = {}
    for s in bundle["fsm"]["states"]:
        orn = ((s["params"] or {}).get("waypoints") or [{}])[-1].get("orientation")
        if orn is not None:
            x, y, z, w = orn
            out[s["name"]] = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y + z * w)],
                                       [2 * (x * y - z * w), 1 - 2 * (x * x + z * z)]])
    return out


@pytest.mark.parametrize(("length", "orientation", "axis"), [
    (0.20, [90, 0, 0], (0.0, 1.0)), (0.25, [0, 90, 0], (1.0, 0.0)),
    (0.30, [90, 0, 45], (-0.7071, 0.7071))])
def test_a_long_lying_cylinder_is_pinched_across_its_axis(length: float,
                                                          orientation: list[float],
                                                          axis: tuple[float, float]) -> None:
    """Too long for the pinch along its length (> 0.197 m), a lying can is grasped with the
    two-finger pinch across its axis: the grasp takes two_finger_pinch (its preshape's own
    opening), and the approach and preshape moves' roll puts tool y (F1 against F2) across the
    can's axis (`axis`, task frame xy), tool x along it (before: cylindrical, F3 against F1
    and F2 across the axis, which rolled a 2.5 x 20 cm can 79 deg)."""
    bundle, diags = compile_data(lying(0.025, length, orientation), "uji", "long.yaml")
    params = grasp_params(bundle)
    assert params["hand_shape"] == "two_finger_pinch"
    assert params["pregrasp_size"] is None
    assert any(d.code.code == "MPC504" and "'grasp'" in d.message for d in diags)
    turned = closing_directions(bundle)
    assert {"approach", "preshape"} <= set(turned)
    for name in ("approach", "preshape"):
        tool_x, tool_y = turned[name]
        assert abs(float(np.dot(tool_y, axis))) < 1e-3, (name, turned[name])
        assert abs(float(np.dot(tool_x, axis))) == pytest.approx(1.0, abs=1e-3)


def test_mpc350_on_a_long_lying_can_says_the_pinch_takes_it_without_the_hand_shape() -> None:
    """The can 28 cm long given `hand_shape: cylindrical` (and its preshape on the move before):
    too wide for the cylindrical preshape's 187.6 mm (MPC350), and the help says first that
    leaving the hand_shape out pinches it across its axis, which compiles (MPC504, no MPC350);
    a can the pinch does not take across (r 10 cm) keeps MPC350's own help."""
    def given(radius: float) -> dict[str, Any]:
        task = lying(radius, 0.28, [0, 90, 0])
        for state in task["statemachine"]["states"]:
            if state["name"] == "grasp":
                state["hand_shape"] = "cylindrical"
            elif state["name"] == "preshape":
                state["hand_shape"] = "cylindrical_preshape"
        return task

    def diagnostics(task: dict[str, Any]) -> list[Any]:
        asm, diags = read_bytes(yaml.safe_dump(task).encode(), "can.yaml")
        assert asm is not None, diags
        return compile_asm(asm, "uji")[1]

    diags = diagnostics(given(0.03))
    wide = [d for d in diags if d.code.code == "MPC350"]
    assert wide and wide[0].hint.startswith("leave out the state's hand_shape"), wide
    assert "two-finger pinch across its axis" in wide[0].hint and "60 mm" in wide[0].hint
    bundle, diags = compile_data(lying(0.03, 0.28, [0, 90, 0]), "uji", "can.yaml")
    assert grasp_params(bundle)["hand_shape"] == "two_finger_pinch"
    assert not [d for d in diags if d.code.code == "MPC350"]
    diags = diagnostics(given(0.1))
    assert [d for d in diags if d.code.code == "MPC350"]
    assert not any(d.hint.startswith("leave out") for d in diags
                   if d.code.code == "MPC350" and d.hint)


@pytest.mark.slow
@pytest.mark.parametrize(("radius", "length", "orientation"), [
    (0.025, 0.10, [0, 90, 0]),    # its axis along x: the cylindrical close rolled it 90 deg
    (0.025, 0.20, [90, 0, 0]),    # too long for the pinch along it: cylindrical rolled 79 deg
    (0.025, 0.30, [90, 0, 45]),   # 30 cm, yawed 45 deg: rolled 57.8 deg
    (0.035, 0.10, [90, 0, 30]),   # yawed 30 deg: rolled 27.5 deg
    (0.015, 0.12, [90, 0, 0]),    # thin: rolled 52.9 deg
])
def test_a_lying_cylinder_is_lifted_as_it_lay(radius: float, length: float,
                                              orientation: list[float]) -> None:
    """Lifted at least 10 cm and turned under 15 deg (seed 0); before, each was lifted but
    rolled in the hand (the angles above)."""
    bundle, _ = compile_data(lying(radius, length, orientation), "uji", "lying.yaml")
    trace = run(bundle, seed=0, max_time=60.0)
    assert trace["outcome"] == "success", trace["reason"]
    can = trace["objects"]["can"]
    rise = can["final"]["position"][2] - can["initial"]["position"][2]
    assert rise >= 0.10, can
    assert angle_deg(can["initial"]["orientation"], can["final"]["orientation"]) < 15.0, can
