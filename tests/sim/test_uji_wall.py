"""A box grasped from above beside a wall on uji (tests/sim/tasks/push_then_grasp.yaml, variants).

With the box against a wall (or 1 cm from it) the cylindrical preshape meets the wall at every
roll: F3 opposes F1 and F2 across the closing axis, and F1's and F2's knuckles sit 5 cm apart
across it, so a smaller pregrasp_size does not help (9.0 mm into the wall at every size
0.055-0.188 m). The preshape move before the grasp now takes the two-finger pinch with F1 and F2
along the wall (jaws._clearing, the uji hook's `clearing_shapes`), and the grasp after it the
pinch. Before: 0 of the 8 side x gap runs below met the goal (tilted 19-24 deg, or closed on
nothing); the hand clear of the wall (>= 2 cm) keeps the cylindrical grasp (MPC506).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from support import compile_data, tilt_deg

from mpc.lower.embodiment import list_embodiments
from mpc.sim.execution.runner import run

BOX = 0.05  # m: the box's edge
HIGH = 0.2  # m: the tool above the box before the preshape move, and the lift's target


# the ways a move names where it goes (`beside_wall`'s `over` and `preshape`): a path (its
# last waypoint with or without an orientation), the object alone (the robot's stand-off), the
# object and a distance (m)
FORMS = {"path": {}, "oriented": {}, "object": {"object": "box"},
         "distance": {"object": "box", "distance": 0.01},
         "far": {"object": "box", "distance": 0.15}}


def beside_wall(side: str, gap: float, xy: tuple[float, float] = (0.2, 0.6), *,
                over: str = "path", preshape: str = "path") -> dict[str, Any]:
    """A 5 cm box at `xy` with a 2 x 30 x 4 cm wall on `side` (+x, -x, +y, -y) `gap` m from it:
    over it open, the preshape move down to it, the grasp, the lift (push_then_grasp's states
    after the push); `over` and `preshape` say how those two moves name where they go (FORMS:
    tasks/pick_and_place.xml's is `object` with a `distance`)."""
    x, y = xy
    d = BOX / 2 + gap + 0.01
    dx, dy = {"+x": (d, 0.0), "-x": (-d, 0.0), "+y": (0.0, d), "-y": (0.0, -d)}[side]
    wall = [0.02, 0.3, 0.04] if side in ("+x", "-x") else [0.3, 0.02, 0.04]
    return {"statemachine": {
        "name": "box_beside_wall",
        "environment": {
            "surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0},
            "objects": [{"name": "box", "shape": "box", "size": [BOX] * 3, "mass": 0.1,
                         "position": [x, y, BOX / 2], "approach": [0, 0, -1]}],
            "obstacles": [{"name": "wall", "shape": "box", "size": wall,
                           "position": [round(x + dx, 4), round(y + dy, 4), 0.02]}]},
        "states": [
            {"name": "over_box", "type": "move", "movement": "free", "hand_shape": "open",
             **_goal(over, [x, y, HIGH])},
            {"name": "preshape", "type": "move", "movement": "guarded",
             "hand_shape": "cylindrical_preshape", "velocity": 0.1,
             **_goal(preshape, [x, y, BOX / 2])},
            {"name": "grasp", "type": "grasp", "hand_shape": "cylindrical", "object": "box"},
            {"name": "lift", "type": "transport", "movement": "guarded", "velocity": 0.15,
             "path": [{"position": [x, y, HIGH]}]},
            {"name": "success_end", "type": "success"},
            {"name": "fail_end", "type": "failure"}],
        "transitions": [
            {"origin": "over_box", "destination": "preshape", "events": ["success"]},
            {"origin": "over_box", "destination": "fail_end", "events": [{"timeout": {"duration": 20}}]},
            {"origin": "preshape", "destination": "grasp", "events": ["success"]},
            {"origin": "preshape", "destination": "fail_end", "events": [{"timeout": {"duration": 20}}]},
            {"origin": "grasp", "destination": "lift", "events": ["success", "grasp_stable"]},
            {"origin": "grasp", "destination": "fail_end", "events": ["grasp_lost"]},
            {"origin": "grasp", "destination": "fail_end", "events": [{"timeout": {"duration": 20}}]},
            {"origin": "lift", "destination": "success_end",
             "events": ["success", "grasp_stable"]},
            {"origin": "lift", "destination": "fail_end", "events": ["grasp_lost"]},
            {"origin": "lift", "destination": "fail_end", "events": [{"timeout": {"duration": 20}}]}]}}


def _goal(form: str, position: list[float]) -> dict[str, Any]:
    if form in ("path", "oriented"):   # "oriented": the tool down, the default roll
        turn = {"orientation": [180, 0, 0]} if form == "oriented" else {}
        return {"path": [{"position": position, **turn}]}
    return dict(FORMS[form])


def shapes(bundle: dict[str, Any]) -> tuple[str, str]:
    by_name = {s["name"]: s["params"] for s in bundle["fsm"]["states"]}
    return by_name["preshape"]["hand_shape"], by_name["grasp"]["hand_shape"]


@pytest.mark.parametrize("side", ["+x", "-x", "+y", "-y"])
@pytest.mark.parametrize("gap", [0.0, 0.01])
def test_a_grasp_against_a_wall_takes_the_pinch_in_its_preshape_move(side: str,
                                                                     gap: float) -> None:
    """No roll of the cylindrical preshape clears the wall: the preshape move and the grasp
    both take the two-finger pinch (MPC504 on each, saying why), and nothing warns MPC505."""
    bundle, diags = compile_data(beside_wall(side, gap), "uji", "wall.yaml")
    codes = [d.code.code for d in diags]
    assert shapes(bundle) == ("two_finger_pinch_preshape", "two_finger_pinch"), codes
    assert "MPC505" not in codes
    notes = [d.message for d in diags if d.code.code == "MPC504"]
    assert len(notes) == 2 and all("at every roll" in m and "clears it by" in m for m in notes)


@pytest.mark.parametrize("side", ["+x", "-x", "+y", "-y"])
@pytest.mark.parametrize("gap", [0.0, 0.01])
@pytest.mark.parametrize("preshape", ["object", "distance"])
def test_a_preshape_move_to_the_object_takes_the_pinch_too(side: str, gap: float,
                                                           preshape: str) -> None:
    """The preshape move in the form users write (`object: box`, with or without a distance;
    the approach before it `object: box, distance: 0.15`, as tasks/pick_and_place.xml): the
    move and the grasp take the pinch as with a path (before: MPC505 and the cylindrical
    grasp, whose run pressed the box's top), at the same roll, and the move stops at its
    stand-off above the box."""
    task = beside_wall(side, gap, over="far", preshape=preshape)
    bundle, diags = compile_data(task, "uji", "wall.yaml")
    codes = [d.code.code for d in diags]
    assert shapes(bundle) == ("two_finger_pinch_preshape", "two_finger_pinch"), codes
    assert "MPC505" not in codes
    assert len([c for c in codes if c == "MPC504"]) == 2
    by_name = {s["name"]: s["params"] for s in bundle["fsm"]["states"]}
    path, _ = compile_data(beside_wall(side, gap), "uji", "wall.yaml")
    pinch = {s["name"]: s["params"] for s in path["fsm"]["states"]}["preshape"]["waypoints"][-1]
    end = by_name["preshape"]["waypoints"][-1]
    assert end["orientation"] == pinch["orientation"]
    assert BOX / 2 < end["position"][2] < HIGH


@pytest.mark.parametrize("target", list_embodiments())
def test_an_approach_stopping_short_of_the_wall_is_checked_where_it_stops(target: str) -> None:
    """MPC505 on a move with a `distance` and no grasp after it is about the pose it ends at:
    15 cm above the box the open hand is far over the 4 cm wall, on every robot (before: "at
    (0.2, 0.6, 0.025)", the box's centre, on uji); beside a wall 30 cm high it still meets it, and the
    warning says where: 15 cm above the box's centre."""
    _, diags = compile_data(beside_wall("+x", 0.0, over="far"), target, "wall.yaml")
    assert not [d for d in diags if d.code.code == "MPC505" and "'over_box'" in d.message]
    if target != "uji":
        return
    task = beside_wall("+x", 0.0, over="far")   # a wall 30 cm high: over it at 15 cm too
    task["statemachine"]["environment"]["obstacles"][0].update(
        {"size": [0.02, 0.3, 0.3], "position": [0.235, 0.6, 0.15]})
    _, diags = compile_data(task, "uji", "wall.yaml")
    warned = [d.message for d in diags if d.code.code == "MPC505" and "'over_box'" in d.message]
    assert len(warned) == 1 and "open in 'open' at (0.2, 0.6, 0.175)" in warned[0], warned


@pytest.mark.parametrize(("side", "pinch"), [("+x", True), ("-x", True), ("+y", False)])
def test_a_preshape_waypoint_with_an_orientation_keeps_its_roll(side: str, pinch: bool) -> None:
    """The preshape move's waypoint given the tool-down orientation (F1 and F2 side by side
    along task y): the roll is the user's, and the pinch is taken where at that roll it clears
    the wall (a wall at +-x, along y) and not where it does not (+y: the grasp warns MPC505)."""
    bundle, diags = compile_data(beside_wall(side, 0.0, preshape="oriented"), "uji", "wall.yaml")
    codes = [d.code.code for d in diags]
    by_name = {s["name"]: s["params"] for s in bundle["fsm"]["states"]}
    assert by_name["preshape"]["waypoints"][-1]["orientation"] == [1.0, 0.0, 0.0, 0.0]
    if pinch:
        assert shapes(bundle) == ("two_finger_pinch_preshape", "two_finger_pinch"), codes
        assert "MPC505" not in codes
        assert any("at the waypoint's orientation" in d.message for d in diags
                   if d.code.code == "MPC504")
    else:
        assert shapes(bundle) == ("cylindrical_preshape", "cylindrical")
        assert "MPC505" in codes


@pytest.mark.parametrize("side", ["+x", "+y"])
def test_a_grasp_clear_of_the_wall_keeps_its_shape(side: str) -> None:
    """3 cm from the wall a roll of the cylindrical preshape clears it: kept (turned, MPC506)."""
    bundle, diags = compile_data(beside_wall(side, 0.03), "uji", "wall.yaml")
    assert shapes(bundle) == ("cylindrical_preshape", "cylindrical")
    assert not any(d.code.code in ("MPC504", "MPC505") for d in diags)


def test_mpc505s_hint_offers_a_smaller_pregrasp_only_where_it_clears() -> None:
    """A box 1 cm inside a four-sided slot: on uji no roll and no narrower opening clears (the
    hint says so and that the pinch cannot either, it meets the slot's other sides); on the
    Panda 5 cm inside one, the jaws narrowed clear it: the hint offers a smaller pregrasp_size."""
    def slot(gap: float) -> dict[str, Any]:
        task = beside_wall("+x", gap)
        env = task["statemachine"]["environment"]
        d = BOX / 2 + gap + 0.01
        env["obstacles"] = [
            {"name": n, "shape": "box", "size": s, "position": [0.2 + dx, 0.6 + dy, 0.02]}
            for n, s, dx, dy in (("n", [0.2, 0.02, 0.04], 0, d), ("s", [0.2, 0.02, 0.04], 0, -d),
                                 ("e", [0.02, 0.2, 0.04], d, 0), ("w", [0.02, 0.2, 0.04], -d, 0))]
        return task

    _, diags = compile_data(slot(0.01), "uji", "slot.yaml")
    hints = [d.hint for d in diags if d.code.code == "MPC505"]
    assert hints and all("a smaller pregrasp_size does not clear" in h for h in hints)
    _, diags = compile_data(slot(0.05), "panda", "slot.yaml")
    hints = [d.hint for d in diags if d.code.code == "MPC505"]
    assert hints and all("a smaller pregrasp_size (a narrower opening clears" in h for h in hints)


@pytest.mark.slow
@pytest.mark.parametrize(("side", "gap", "form"), [("-x", 0.0, "path"), ("+y", 0.01, "path"),
                                                   ("+x", 0.0, "object")])
def test_the_pinch_beside_the_wall_lifts_the_box(side: str, gap: float, form: str) -> None:
    """Seed 0: lifted >= 10 cm, tilted < 15 deg, the wall not moved (measured: 19.6 cm, 0.4-0.8
    deg; before, -x closed on nothing and +y 1 cm failed likewise). `object`: the approach
    `object: box, distance: 0.15` and the preshape move `object: box` (before uji12: 'grasp
    not stable', the pads pressing the box's top)."""
    task = beside_wall(side, gap) if form == "path" else beside_wall(
        side, gap, over="far", preshape=form)
    bundle, _ = compile_data(task, "uji", "wall.yaml")
    trace = run(bundle, seed=0, max_time=40.0)
    assert trace["outcome"] == "success", trace["reason"]
    box, wall = trace["objects"]["box"], trace["obstacles"]["wall"]
    assert box["final"]["position"][2] - box["initial"]["position"][2] >= 0.10
    assert tilt_deg(box["final"]["orientation"]) < 15
    moved = np.subtract(wall["final"]["position"], wall["initial"]["position"])
    assert np.linalg.norm(moved) <= 0.005
