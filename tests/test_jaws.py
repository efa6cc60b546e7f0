"""The open hand's roll about the approach axis near known obstacles (mpc.lower.jaws): on every
robot, with a wall on any side of the grasped object and a top or side approach, the compiled
approach pose either keeps the open hand clear of the wall or says why it cannot (MPC505)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from support import approach_and_grasp

from mpc.asm import read_bytes
from mpc.lower import compile_asm, jaws, list_embodiments, reach
from mpc.lower.embodiment import require
from mpc.sim.robot.kinematics import quat_to_matrix

SIDES = {"+x": (1.0, 0.0), "-x": (-1.0, 0.0), "+y": (0.0, 1.0), "-y": (0.0, -1.0)}
# from above: a 5 cm cube; from the side: a 3 cm radius, 15 cm bottle (tests/sim/test_side_grasp.py)
OBJECTS = {
    "top": ("{name: it, shape: box, size: [0.05, 0.05, 0.05], mass: 0.1, "
            "position: [0.1, 0.6, 0.025], approach: [0, 0, -1]}", 0.025, (0.1, 0.6)),
    "side": ("{name: it, shape: cylinder, size: [0.03, 0.15], mass: 0.15, "
             "position: [0.0, 0.6, 0.075], approach: [0, 1, 0]}", 0.03, (0.0, 0.6)),
}
GAP = 0.01  # m between the object's face and the wall: less than a jaw's width


def task(approach: str, side: str) -> str:
    obj, half, (x, y) = OBJECTS[approach]
    nx, ny = SIDES[side]
    d = half + GAP + 0.01  # the wall's centre: 2 cm thick, 20 cm long, 6 cm high
    size = [0.02, 0.2, 0.06] if nx else [0.2, 0.02, 0.06]
    return f"""statemachine:
  name: beside_a_wall
  environment:
    surface: {{position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}}
    objects: [{obj}]
    obstacles:
      - {{name: wall, shape: box, size: {size}, position: [{x + nx * d}, {y + ny * d}, 0.03]}}
{approach_and_grasp("it", distance=0.1)}"""


def compiled(text: str, target: str) -> tuple[dict[str, Any], set[str], Any]:
    asm, diags = read_bytes(text.encode(), "beside_a_wall.yaml")
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, target)
    assert bundle is not None, diags
    return bundle, {d.code.code for d in diags}, asm


@pytest.mark.parametrize("target", list_embodiments())
@pytest.mark.parametrize("approach", list(OBJECTS))
@pytest.mark.parametrize("side", list(SIDES))
def test_the_open_hand_clears_a_wall_or_the_compiler_says_so(target: str, approach: str,
                                                             side: str) -> None:
    bundle, codes, asm = compiled(task(approach, side), target)
    if "MPC503" in codes:
        pytest.skip(f"{target} cannot reach the approach (MPC503)")
    state = next(s for s in bundle["fsm"]["states"] if s["name"] == "approach")
    quat = state["params"]["waypoints"][-1]["orientation"]
    emb = require(target)
    obj = asm.environment.objects[0]
    bodies = jaws.solids(asm.environment, "it", surface=approach == "side")
    points = jaws._points(reach.hand_boxes(emb, "open"), 0.0)
    gap, _ = jaws.clearance(points, obj.position, quat, [b for b in bodies if b.name == "wall"])
    assert "MPC505" in codes or gap >= jaws.TOUCH, (gap, codes)
    hand = emb.data["hand"]
    if approach == "top" and hand["kind"] == "parallel" and "MPC505" not in codes:
        # a parallel gripper closes along the wall, never towards it
        closing = quat_to_matrix(quat) @ np.asarray(hand["closing_axis"], float)
        assert abs(float(closing[:2] @ np.array(SIDES[side]))) < 0.1, (closing, side)


def test_a_roll_turned_for_clearance_is_a_note_and_the_default_roll_is_kept_otherwise() -> None:
    target = next(n for n in list_embodiments() if require(n).data["hand"]["kind"] == "parallel")
    axis = np.asarray(require(target).data["hand"]["closing_axis"], float)
    turned = set()
    for side in SIDES:
        bundle, codes, _ = compiled(task("top", side), target)
        quat = bundle["fsm"]["states"][0]["params"]["waypoints"][-1]["orientation"]
        turned.add(("MPC506" in codes, tuple(np.round(np.abs(quat_to_matrix(quat) @ axis), 3))))
    # two walls lie across the default closing direction (the hand turns, with a note), two
    # along it (the default roll kept, silently): two outcomes, each with its own closing axis
    assert len(turned) == 2 and {t[0] for t in turned} == {True, False}, turned


def test_no_roll_clears_a_slot_narrower_than_the_open_hand() -> None:
    text = task("top", "+y").replace(
        "obstacles:\n", "obstacles:\n      - {name: wall2, shape: box, size: [0.2, 0.02, 0.06], "
        "position: [0.1, 0.555, 0.03]}\n      - {name: wall3, shape: box, size: [0.02, 0.2, 0.06], "
        "position: [0.145, 0.6, 0.03]}\n      - {name: wall4, shape: box, size: [0.02, 0.2, 0.06], "
        "position: [0.055, 0.6, 0.03]}\n")
    for target in list_embodiments():
        if require(target).data["hand"]["kind"] == "parallel":
            _, codes, _ = compiled(text, target)
            assert "MPC505" in codes, (target, codes)


AGAINST_THE_WALL = """statemachine:
  name: against_the_wall
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects: [{name: box, shape: box, size: [0.05, 0.05, 0.05], mass: 0.1,
               position: [0.295, 0.6, 0.025], approach: [0, 0, -1]}]
    obstacles: [{name: wall, shape: box, size: [0.02, 0.3, 0.04], position: [0.33, 0.6, 0.02]}]
  states:
    - {name: approach, type: move, movement: free, hand_shape: cylindrical_preshape, object: box,
       distance: 0.1}
    - {name: grasp_it, type: grasp, object: box, hand_shape: cylindrical}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: grasp_it, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: grasp_it, destination: success_end, events: [success, grasp_stable]}
    - {origin: grasp_it, destination: fail_end, events: [{timeout: {duration: 20}}]}
"""


def test_the_roll_check_follows_the_closing_fingers() -> None:
    """A box touching a wall (tests/sim/tasks/push_then_grasp.yaml): the BH8-282 open across
    the wall clears it, but F3 opens beyond the wall and closes on its far face (the wall then
    held the box against F1 and F2 until the lift dragged it out); turned a quarter, F1 and F2
    touch the wall's top on the way down and every finger closes on the box."""
    asm, _ = read_bytes(AGAINST_THE_WALL.encode(), "against_the_wall.yaml")
    emb, obj = require("uji"), asm.environment.objects[0]
    bodies = jaws.solids(asm.environment, "box", surface=False)
    target = next(s for s in jaws.solids(asm.environment, None, False) if s.name == "box")
    default, quarter = jaws.rolls([1.0, 0.0, 0.0, 0.0], obj.approach, obj)[:2]
    shape = "cylindrical_preshape"
    open_points = jaws._points(reach.hand_boxes(emb, shape), 0.0)
    stages = jaws.moving_stages(reach.hand_boxes(emb, shape), [
        reach.hand_boxes(emb, shape, "cylindrical", k / 8) for k in range(1, 9)])
    at = obj.position
    assert jaws.clearance(open_points, at, default, bodies)[0] >= jaws.MARGIN  # open: clear
    assert jaws.closing_clearance(stages, at, default, bodies, target)[0] < 0  # F3 in the wall
    choice = jaws.choose(reach.hand_boxes(emb, shape), 0.0, at, [default, quarter], bodies,
                         closing=stages, target=target)
    assert choice is not None and choice.default_traps and not choice.traps
    assert choice.quat == list(quarter) and choice.changed
    # and since no roll clears, the move to the box before the grasp (`object: box, distance`)
    # and the grasp take the two-finger pinch, which does (before uji12: MPC505 on both, "it
    # takes the roll at which no finger closes on it"; the path form took the pinch already)
    bundle, diags = compile_asm(asm, "uji")
    codes = [d.code.code for d in diags]
    assert "MPC505" not in codes and codes.count("MPC504") == 2, codes
    assert [s["params"].get("hand_shape") for s in bundle["fsm"]["states"][:2]] == [
        "two_finger_pinch_preshape", "two_finger_pinch"]
