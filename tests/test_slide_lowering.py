"""The lowering of a slide's object: later states plan it where the slide leaves it (its target),
a slide that cannot start over its object, or that would tip it, is warned about."""

from __future__ import annotations

from typing import Any

from support import sliders

from mpc.asm.model import Asm, SpanTable
from mpc.lower import compile_asm, list_embodiments

TILE = {"name": "tile", "shape": "box", "size": [0.05, 0.05, 0.04], "mass": 0.1,
        "position": [0.1, 0.6, 0.02], "orientation": [0, 0, 0], "approach": [0, 0, -1]}
BOOK = {"name": "book", "shape": "box", "size": [0.08, 0.08, 0.03], "mass": 0.2,
        "position": [0.2, 0.6, 0.015], "orientation": [0, 0, 0], "approach": [0, 0, -1],
        "friction": 0.4}


def _asm(states: list[dict[str, Any]], transitions: list[tuple[str, str, str]],
         objects: list[dict[str, Any]]) -> Asm:
    states = [*states, {"name": "ok", "type": "success"}, {"name": "ko", "type": "failure"}]
    trs = [{"origin": a, "destination": b, "events": [{"type": e}]} for a, b, e in transitions]
    trs += [{"origin": s["name"], "destination": "ko",
             "events": [{"type": "timeout", "duration": 10.0}]}
            for s in states if s["type"] not in ("success", "failure")]
    return Asm.from_data({"name": "t", "initial": states[0]["name"], "states": states,
                          "transitions": trs,
                          "environment": {"surface": {"position": [0.2, 0.55],
                                                      "size": [1.0, 0.8], "height": 0.0},
                                          "objects": objects}}, SpanTable("t.yaml"))


SLIDERS = sliders()


def _params(bun: dict[str, Any], name: str) -> dict[str, Any]:
    return next(s for s in bun["fsm"]["states"] if s["name"] == name)["params"]


def _codes(diags: list[Any]) -> list[str]:
    return [d.code.code for d in diags]


ABOVE = {"name": "above", "type": "move", "movement": "free", "hand_shape": "hook",
         "object": "tile", "distance": 0.08}
SLIDE = {"name": "slide", "type": "slide", "object": "tile", "hand_shape": "hook",
         "path": [{"position": [0.25, 0.6, 0.02]}], "force_range": [3, 10]}
UP = {"name": "up", "type": "move", "movement": "guarded", "path": [{"position": [0.25, 0.6, 0.2]}]}
APPROACH = {"name": "approach", "type": "move", "movement": "free", "object": "tile",
            "distance": 0.1}
GRASP = {"name": "grasp", "type": "grasp", "object": "tile"}


def test_a_grasp_after_a_slide_aims_where_the_slide_left_the_object() -> None:
    """t03b_slide_then_grasp (user10, seed 0): the iiwa slid the tile to x = 0.239, then the
    grasp aimed at the ASM's (0.10, 0.6) and its jaws closed on nothing. The slide's target is
    where its object ends: later states that name it plan it there, at its own height; the
    slide itself still knows where it started, and a state naming no object is left alone."""
    asm = _asm([ABOVE, SLIDE, UP, APPROACH, GRASP],
               [("above", "slide", "success"), ("slide", "up", "success"),
                ("up", "approach", "success"), ("approach", "grasp", "success"),
                ("grasp", "ok", "success")], [TILE])
    for target in SLIDERS:
        bun, diags = compile_asm(asm, target)
        assert bun is not None, diags
        assert "MPC509" not in _codes(diags)
        assert _params(bun, "slide")["object_pose_estimate"]["position"] == [0.1, 0.6, 0.02]
        assert _params(bun, "up")["object_pose_estimate"]["position"] == [0.1, 0.6, 0.02]
        for name in ("approach", "grasp"):
            assert _params(bun, name)["object_pose_estimate"]["position"] == [0.25, 0.6, 0.02]
        assert _params(bun, "approach")["waypoints"][0]["position"][:2] == [0.25, 0.6]
        to = _params(bun, "grasp").get("approach_to")  # a robust grasp approaches from its entry
        assert to is None or to[:2] == [0.25, 0.6]


def test_two_slides_in_a_row_start_the_second_at_the_first_target() -> None:
    second = {**SLIDE, "name": "again", "path": [{"position": [0.25, 0.5, 0.02]}]}
    asm = _asm([ABOVE, SLIDE, second, APPROACH],
               [("above", "slide", "success"), ("slide", "again", "success"),
                ("again", "approach", "success"), ("approach", "ok", "success")], [TILE])
    bun, diags = compile_asm(asm, "panda")
    assert bun is not None, diags
    assert _params(bun, "again")["object_pose_estimate"]["position"] == [0.25, 0.6, 0.02]
    assert _params(bun, "approach")["object_pose_estimate"]["position"] == [0.25, 0.5, 0.02]


def test_a_state_reached_with_and_without_the_slide_is_ambiguous() -> None:
    """One way to the grasp passes the slide, the other (the first move's hardware_failure exit
    goes straight to it) does not: the grasp is planned where the ASM put the tile and MPC509
    warns, at the grasp; the approach, after the slide only, is planned at the target."""
    asm = _asm([ABOVE, SLIDE, APPROACH, GRASP],
               [("above", "slide", "success"), ("above", "grasp", "hardware_failure"),
                ("slide", "approach", "success"), ("approach", "grasp", "success"),
                ("grasp", "ok", "success")], [TILE])
    bun, diags = compile_asm(asm, "panda")
    assert bun is not None, diags
    warned = [d for d in diags if d.code.code == "MPC509"]
    assert len(warned) == 1 and "'grasp'" in warned[0].message and warned[0].hint
    assert _params(bun, "grasp")["object_pose_estimate"]["position"] == [0.1, 0.6, 0.02]
    assert _params(bun, "approach")["object_pose_estimate"]["position"] == [0.25, 0.6, 0.02]


def _validate(asm: Asm) -> list[Any]:
    from mpc.check import check_asm

    return check_asm(asm)


def test_a_slide_that_is_the_initial_state_is_warned_about() -> None:
    """user10's t03: the slide as the first state came down 25 cm from the home pose onto
    nothing ("nothing under the hand", 12.6 s): MPC510 says so at validate time."""
    asm = _asm([SLIDE, APPROACH], [("slide", "approach", "success"),
                                   ("approach", "ok", "success")], [TILE])
    warned = [d for d in _validate(asm) if d.code.code == "MPC510"]
    assert len(warned) == 1 and "initial state" in warned[0].message
    assert "move the hand over 'tile' first" in warned[0].hint


def test_a_slide_after_a_move_over_its_object_is_not_warned_about() -> None:
    asm = _asm([ABOVE, SLIDE], [("above", "slide", "success"), ("slide", "ok", "success")],
               [TILE])
    assert "MPC510" not in _codes(_validate(asm))


def test_a_slide_after_a_path_ending_beside_its_object_is_warned_about() -> None:
    beside = {"name": "beside", "type": "move", "movement": "free",
              "path": [{"position": [0.2, 0.6, 0.1]}]}
    over = {**beside, "name": "over", "path": [{"position": [0.11, 0.6, 0.1]}]}
    asm = _asm([over, beside, SLIDE], [("over", "beside", "success"),
                                       ("beside", "slide", "success"), ("slide", "ok", "success")],
               [TILE])
    warned = [d for d in _validate(asm) if d.code.code == "MPC510"]
    assert len(warned) == 1 and "'beside' leaves the hand at (0.2, 0.6, 0.1)" in warned[0].message
    asm = _asm([beside, over, SLIDE], [("beside", "over", "success"),
                                       ("over", "slide", "success"), ("slide", "ok", "success")],
               [TILE])
    assert "MPC510" not in _codes(_validate(asm))


def test_a_slide_that_would_tip_its_object_is_warned_about() -> None:
    """t03b's 5 x 5 x 4 cm tile on the default frictions (0.8 x 0.8): friction x height, 2.56
    cm, plus the press's 5 mm offset is more than its 2.5 cm half length: dragged from the top
    it tips (the Panda's, seed 0, tipped 43 degrees and the hand slid off it; a 6 cm tile tipped
    on the Panda and the iiwa). A 3 cm tile (1.92 + 0.5 cm), the same tile on friction 0.5
    (1.6 + 0.5 cm) and tasks/slide.yaml's book are not warned about: each was slid upright on
    the Panda, the iiwa and uji."""
    asm = _asm([ABOVE, SLIDE], [("above", "slide", "success"), ("slide", "ok", "success")],
               [TILE])
    warned = [d for d in _validate(asm) if d.code.code == "MPC511"]
    assert len(warned) == 1 and "3.06 cm" in warned[0].message and "2.5 cm" in warned[0].message
    low = {**TILE, "size": [0.05, 0.05, 0.03], "position": [0.1, 0.6, 0.015]}
    slippery = {**TILE, "friction": 0.5}
    for obj in (low, slippery):
        asm = _asm([ABOVE, SLIDE], [("above", "slide", "success"), ("slide", "ok", "success")],
                   [obj])
        assert "MPC511" not in _codes(_validate(asm)), obj
    along_y = {**SLIDE, "object": "book", "path": [{"position": [0.2, 0.48, 0.015]}]}
    asm = _asm([{**ABOVE, "object": "book"}, along_y],
               [("above", "slide", "success"), ("slide", "ok", "success")], [BOOK])
    assert not {"MPC510", "MPC511"} & set(_codes(_validate(asm)))


BLOCKER = {"name": "blocker", "shape": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1,
           "position": [0.25, 0.5, 0.025], "orientation": [0, 0, 0], "approach": [0, 0, -1]}
LOWER = {"name": "lower", "type": "move", "movement": "guarded", "hand_shape": "closed",
         "path": [{"position": [0.15, 0.5, 0.035]}]}
PUSH = {"name": "push", "type": "push", "movement": "guarded", "object": "blocker",
        "path": [{"position": [0.38, 0.5, 0.035]}]}
OVER = {"name": "over", "type": "move", "movement": "free", "object": "blocker",
        "distance": 0.1}


def _pushed(push: dict[str, Any], target: str = "panda") -> tuple[dict[str, Any], list[Any]]:
    asm = _asm([LOWER, push, OVER], [("lower", "push", "success"), ("push", "over", "success"),
                                     ("over", "ok", "success")], [BLOCKER])
    bun, diags = compile_asm(asm, target)
    assert bun is not None, diags
    return bun, diags


def test_a_state_after_a_push_plans_the_object_where_the_push_left_it() -> None:
    """tasks/push.xml's push: the hand's work point goes from x 0.15 to 0.38 (23 cm) and meets
    the 5 cm blocker's near face at 0.225 (a 7.5 cm gap): the blocker moves 15.5 cm, to
    x 0.405, and a state naming it after the push plans it there (before: at the ASM's 0.25;
    run on seed 0 it ends at 0.419-0.433, the hand's front ahead of its work point); the push
    itself still plans it where it starts."""
    for target in list_embodiments():   # every shipped robot maps push
        bun, diags = _pushed(PUSH, target)
        assert "MPC509" not in _codes(diags)
        assert _params(bun, "push")["object_pose_estimate"]["position"] == [0.25, 0.5, 0.025]
        assert _params(bun, "over")["object_pose_estimate"]["position"] == \
            [0.405, 0.5, 0.025], target


def test_a_push_whose_end_is_not_known_leaves_the_plan_alone() -> None:
    """A force stop (`force_threshold`: it stops wherever the blocker meets resistance), a
    line 5 cm beside the blocker (farther than its half width), one over its top and one that
    ends short of it: the state after plans the blocker where the ASM put it."""
    beside = {**PUSH, "path": [{"position": [0.38, 0.45, 0.035]}]}
    lower_beside = {**LOWER, "path": [{"position": [0.15, 0.45, 0.035]}]}
    short = {**PUSH, "path": [{"position": [0.22, 0.5, 0.035]}]}
    over = {**PUSH, "path": [{"position": [0.38, 0.5, 0.06]}]}
    lower_over = {**LOWER, "path": [{"position": [0.15, 0.5, 0.06]}]}
    cases = [([LOWER, {**PUSH, "force_threshold": 8}]), ([lower_beside, beside]),
             ([LOWER, short]), ([lower_over, over])]
    for lower, push in cases:
        asm = _asm([lower, push, OVER], [("lower", "push", "success"),
                                         ("push", "over", "success"), ("over", "ok", "success")],
                   [BLOCKER])
        bun, _ = compile_asm(asm, "panda")
        assert bun is not None
        assert _params(bun, "over")["object_pose_estimate"]["position"] == [0.25, 0.5, 0.025], push
