"""An object's approach poses (mpc.lower.approach) and the reach checks around them: a side
stand-off the arm cannot reach is shortened to one it reaches, MPC503 names the approaches that
reach the object, and a waypoint just outside a workspace box that the arm reaches is no MPC303."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from support import approach_and_grasp

from mpc.asm import load, read_bytes
from mpc.lower import compile_asm, jaws, list_embodiments, opening
from mpc.lower.embodiment import require
from mpc.lower.params import PREGRASP_MARGIN
from mpc.sim.robot.robot import quat_to_matrix

TASKS = Path(__file__).parent / "sim" / "tasks"
BOTTLE = """statemachine:
  name: bottle
  environment:
    surface: {{position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}}
    objects: [{{name: bottle, shape: cylinder, size: [0.03, 0.15], mass: 0.15,
                position: [0.2, 0.6, 0.075], approach: {approach}}}]
  states:
    - {{name: approach, type: move, movement: free, hand_shape: open, object: bottle{extra}}}
    - {{name: grasp_it, type: grasp, object: bottle}}
    - {{name: lift, type: transport, movement: guarded, path: [{{position: {lift}}}]}}
    - {{name: success_end, type: success}}
    - {{name: fail_end, type: failure}}
  transitions:
    - {{origin: approach, destination: grasp_it, events: [success]}}
    - {{origin: approach, destination: fail_end, events: [{{timeout: {{duration: 15}}}}]}}
    - {{origin: grasp_it, destination: lift, events: [success, grasp_stable]}}
    - {{origin: grasp_it, destination: fail_end, events: [{{timeout: {{duration: 20}}}}]}}
    - {{origin: lift, destination: success_end, events: [success, grasp_stable]}}
    - {{origin: lift, destination: fail_end, events: [{{timeout: {{duration: 20}}}}]}}
"""


def compiled(text: str, target: str) -> tuple[dict[str, Any] | None, list[Any]]:
    asm, diags = read_bytes(text.encode(), "bottle.yaml")
    assert asm is not None, diags
    return compile_asm(asm, target)


def test_a_side_stand_off_out_of_reach_is_shortened_to_one_the_arm_reaches() -> None:
    asm, _ = load(TASKS / "side_bottle_from_mx.xml")  # the Melfa reaches 10 cm out, not 12
    bundle, diags = compile_asm(asm, "melfa")
    assert bundle is not None and "MPC503" not in {d.code.code for d in diags}
    first = bundle["fsm"]["states"][0]["params"]["waypoints"][0]["position"]
    assert 0.25 - 0.12 < first[0] <= 0.25 - 0.06  # shorter than 12 cm, the open hand clear
    text = BOTTLE.format(approach="[1, 0, 0]", extra=", distance: 0.12", lift="[0.2, 0.6, 0.2]")
    _, diags = compiled(text, "melfa")  # the author's own distance is kept, and said so
    hints = [d.hint for d in diags if d.code.code == "MPC503"]
    assert hints and "shorten the state's `distance`" in hints[0]


def test_an_unreachable_approach_names_the_approaches_that_reach() -> None:
    text = BOTTLE.format(approach="[0, -1, 0]", extra="", lift="[0.2, 0.6, 0.2]")
    _, diags = compiled(text, "panda")  # the hand pointing back at the base, 0.6 m out
    found = [d for d in diags if d.code.code == "MPC503"]
    assert found and "grasp pose" in found[0].message
    assert "1 0 0" in found[0].hint and "0 0 -1 (from above)" in found[0].hint
    assert "0 -1 0" not in found[0].hint.split("there:")[1]


def test_a_waypoint_outside_the_box_that_the_arm_reaches_is_accepted() -> None:
    reached = BOTTLE.format(approach="[0, 0, -1]", extra="", lift="[0.2, 0.6, 0.35]")
    bundle, diags = compiled(reached, "panda")  # the box's top is 0.3: IK reaches 0.35
    assert bundle is not None and "MPC303" not in {d.code.code for d in diags}
    beyond = BOTTLE.format(approach="[0, 0, -1]", extra="", lift="[0.2, 0.6, 1.5]")
    bundle, diags = compiled(beyond, "panda")
    assert bundle is None and "MPC303" in {d.code.code for d in diags}


def test_a_side_grasp_whose_hand_would_reach_into_the_table_is_mpc503() -> None:
    """The iiwa reaching a 12 cm can from +x: its IK solves, but the WSG-50 and wrist reach
    2-3 cm into the table even with the grasp raised the most (a quarter of the can's height),
    and the approach stopped 23.6 mm short at run time without a word. Now MPC503 says so and
    names the approaches that reach and clear the table."""
    can = BOTTLE.replace("size: [0.03, 0.15]", "size: [0.025, 0.12]").replace(
        "0.6, 0.075]", "0.6, 0.06]")
    _, diags = compiled(can.format(approach="[-1, 0, 0]", extra="", lift="[0.2, 0.6, 0.2]"), "iiwa")
    [d] = [d for d in diags if d.code.code == "MPC503"]
    assert "mm into the surface" in d.message and "(0.2, 0.6, 0.09)" in d.message
    assert "0 0 -1 (from above)" in d.hint and "-1 0 0" not in d.hint.split("there:")[1]
    _, diags = compiled(can.format(approach="[-1, 0, 0]", extra="", lift="[0.2, 0.6, 0.2]"), "panda")
    assert "MPC503" not in {d.code.code for d in diags}  # the Panda's hand clears it


def test_a_wrist_the_table_turns_within_the_settle_tolerance_is_no_mpc503() -> None:
    """The iiwa at a 12 cm can from +x and the Panda at a 16 cm box from +x at (0.2, 0.7):
    their home-seeded IK solutions at the free stand-off laid the wrist 1.8 mm and 11.7 mm into
    the table and MPC503 said the run would fail; the runs arrived with the wrist resting on
    the table, the tool turned within the move's orientation_tolerance (0.040 rad), and lifted.
    The check now settles the hand as the run does (reach.settled_clearance); the hand fixed
    to the tool with its fingers 15 mm into the table (a 4 cm cube from the side) stays
    MPC503, as does the iiwa's wrist 22 mm in at the can from -x (the run stopped 18 mm
    short)."""
    def mpc503(shape: str, size: str, xyz: str, approach: str, target: str) -> list[str]:
        text = BOTTLE.replace("shape: cylinder, size: [0.03, 0.15]", f"shape: {shape}, size: {size}"
                              ).replace("[0.2, 0.6, 0.075]", xyz)
        _, diags = compiled(text.format(approach=approach, extra="", lift="[0.2, 0.6, 0.3]"), target)
        return [d.message for d in diags if d.code.code == "MPC503"]

    assert mpc503("cylinder", "[0.03, 0.12]", "[0.2, 0.55, 0.06]", "[1, 0, 0]", "iiwa") == []
    assert mpc503("box", "[0.05, 0.05, 0.16]", "[0.2, 0.7, 0.08]", "[1, 0, 0]", "panda") == []
    [cube] = mpc503("box", "[0.04, 0.04, 0.04]", "[0.48, 0.6, 0.02]", "[1, 0, 0]", "panda")
    assert "mm into the surface" in cube and "orientation_tolerance" in cube
    assert mpc503("cylinder", "[0.03, 0.12]", "[0.2, 0.55, 0.06]", "[-1, 0, 0]", "iiwa")


def test_a_tall_object_from_above_stays_below_the_finger_links_between_the_pads() -> None:
    """The iiwa's WSG-50 finger bases reach in between its tips (its pads) as they close: its
    grasp of a 16 cm box from above closed 6 cm below the box's top (2 cm above its centre)
    and the finger bases met its top edges (tests/sim/test_side_grasp.py runs it). The grasp
    point now keeps the top where the closing bases would not touch it 5 mm nearer before the
    pads touch its sides (reach.fingers_clear on the box's own shape: 4.0 cm below the tool
    point); the Panda, whose fingers are its pads, keeps its palm depth, and so does the
    Melfa, whose pads stand 4 mm proud of its jaws."""
    box = BOTTLE.replace("shape: cylinder, size: [0.03, 0.15]",
                         "shape: box, size: [0.05, 0.05, 0.16]").replace("0.6, 0.075]", "0.6, 0.08]")
    text = box.format(approach="[0, 0, -1]", extra="", lift="[0.2, 0.6, 0.3]")

    def grasp_z(target: str) -> float:
        bundle, _ = compiled(text, target)
        assert bundle is not None
        return next(s["params"]["approach_to"][2] for s in bundle["fsm"]["states"]
                    if s["name"] == "grasp_it")

    top = 0.16
    assert 0.035 < top - grasp_z("iiwa") < 0.06 - 0.015  # well short of the 6 cm that failed
    assert grasp_z("panda") == pytest.approx(top - 0.035 + 0.005)  # the Panda's palm depth
    assert grasp_z("melfa") == pytest.approx(top - 0.035 + 0.005)  # the Melfa's palm depth


def test_the_finger_links_clear_the_objects_own_shape_not_its_box() -> None:
    """reach.fingers_clear: at the stand-off it returns, the WSG-50's finger bases closing onto
    a 5 cm box touch it (5 mm nearer) no sooner than both pads; 1 mm nearer still, they touch
    it first. Of random_urdfs/012 (a 9.2 cm blob, planned as its bounding box), the bases
    never touch the shape first anywhere the palm allows (check10's rule on its box's top
    raised the grasp 2.3 mm and the blob was not held: tests/sim/tasks/random_urdf.yaml)."""
    from mpc.lower import reach

    iiwa = require("iiwa")
    half = (0.025, 0.025, 0.08)
    args = ("parallel_preshape", "parallel", ("box", *half), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    low, high, margin = half[2] - 0.103 + 0.005, half[2] + 0.1, 0.005
    s = reach.fingers_clear(iiwa, *args, low, high, margin)
    assert s is not None and 0.08 - 0.06 + 0.005 < s < high
    assert reach.fingers_clear(iiwa, *args, s, high, margin) is None  # clear there
    assert reach.fingers_clear(iiwa, *args, s - 0.001, high, margin) is not None  # not 1 mm nearer
    assert reach.fingers_clear(require("melfa"), *args, low, high, margin) is None
    asm, _ = load(TASKS / "random_urdf.yaml")
    bundle, _ = compile_asm(asm, "iiwa")
    assert bundle is not None
    grasp = next(st["params"]["approach_to"] for st in bundle["fsm"]["states"]
                 if st["name"] == "grasp")
    # tips_in's close stand-off: the 2 cm guarded one above the box's centre (0.0492)
    assert grasp[2] == pytest.approx(0.0492 + 0.02)


def test_a_grasp_point_the_pads_barely_reach_is_mpc351(monkeypatch: pytest.MonkeyPatch) -> None:
    """The iiwa at a 16 cm box along `0.707 0 -0.707` (bench/side_grid.py's t+x) compiled
    without a warning and lifted it 1 mm: check10's finger-base rule held the grasp point
    5.25 cm before the box's centre along the approach, where only the tips' corners reach
    the box. The rule on the box's own shape lets tips_in's 2 cm stand-off stand (the run
    lifts it 15.1 cm, seed 0); held back as before, the grasp is MPC351 (approach.check_pads:
    the pads would not close on it with the arm 5 mm short)."""
    from mpc.lower import approach

    h = 0.70710678
    box = BOTTLE.replace("shape: cylinder, size: [0.03, 0.15]",
                         "shape: box, size: [0.05, 0.05, 0.16]").replace(
        "0.2, 0.6, 0.075]", "0.2, 0.55, 0.08]")
    text = box.format(approach=f"[{h}, 0, {-h}]", extra="", lift="[0.2, 0.55, 0.25]")

    def grasp() -> tuple[float, set[str]]:
        bundle, diags = compiled(text, "iiwa")
        assert bundle is not None
        point = next(s["params"]["approach_to"] for s in bundle["fsm"]["states"]
                     if s["name"] == "grasp_it")
        return round((0.2 - point[0]) / h, 4), {d.code.code for d in diags}

    assert grasp() == (0.02, set())  # tips_in's close stand-off, no warning
    half = 0.5 * h * (0.05 + 0.16)  # the box's half extent along the approach
    monkeypatch.setattr(approach, "finger_depth", lambda b, obj: round(
        half - 0.0525 + approach.PALM_CLEARANCE, 6))  # check10's grasp point on this box
    stand_off, codes = grasp()
    assert stand_off == pytest.approx(0.0525, abs=1e-4) and "MPC351" in codes


def test_a_small_objects_close_stand_off_puts_the_fingertips_past_its_top() -> None:
    """At the 2 cm guarded stand-off a 2 cm cube lay below the Panda's pads (its fingertips
    reach 11 mm past the tool point) and the jaws closed on nothing: the close stand-off now
    puts the tips 1.5 cm past the cube's top, 5 mm above the table at the lowest. A 10 cm box
    keeps the 2 cm stand-off."""
    cube = BOTTLE.replace("shape: cylinder, size: [0.03, 0.15]", "shape: box, size: [0.02, 0.02, 0.02]"
                          ).replace("0.6, 0.075]", "0.6, 0.01]").replace(
        "hand_shape: open, object: bottle{extra}",
        "hand_shape: open, object: bottle{extra}}}\n"
        "    - {{name: pre, type: move, movement: guarded, object: bottle")
    cube = cube.replace("destination: grasp_it", "destination: pre").replace(
        "    - {{origin: grasp_it, destination: lift",
        "    - {{origin: pre, destination: grasp_it, events: [success]}}\n"
        "    - {{origin: pre, destination: fail_end, events: [{{timeout: {{duration: 9}}}}]}}\n"
        "    - {{origin: grasp_it, destination: lift", 1)
    bundle, diags = compiled(cube.format(approach="[0, 0, -1]", extra="", lift="[0.2, 0.6, 0.2]"),
                             "panda")
    assert bundle is not None, diags
    states = {s["name"]: s["params"] for s in bundle["fsm"]["states"]}
    z = states["pre"]["waypoints"][0]["position"][2]
    assert states["grasp_it"]["approach_to"][2] == z
    tips = z - 0.0112  # the Panda's open fingertips below its tool point
    assert 0.005 - 1e-3 <= tips <= 0.02 - 0.015 + 1e-3, z
    tall = cube.replace("size: [0.02, 0.02, 0.02]", "size: [0.05, 0.05, 0.10]").replace(
        "0.6, 0.01]", "0.6, 0.05]")
    bundle, _ = compiled(tall.format(approach="[0, 0, -1]", extra="", lift="[0.2, 0.6, 0.2]"), "panda")
    assert bundle is not None
    assert bundle["fsm"]["states"][1]["params"]["waypoints"][0]["position"][2] == 0.07


def test_a_tilted_approach_from_above_is_checked_on_the_arm() -> None:
    """A 45 degree approach had no kinematic check: the iiwa found no IK solution at run time
    only; that is MPC503 now. It also kept the roll of a grasp from above, which on the Panda
    closed the jaws along the slope, the lower jaw 8 mm into the table: it closes horizontally
    now, like a side grasp (geometry.grasp_orientations), and clears the table; so does uji's."""
    cube = BOTTLE.replace("shape: cylinder, size: [0.03, 0.15]",
                          "shape: box, size: [0.045, 0.045, 0.045]").replace(
        "0.6, 0.075]", "0.6, 0.0225]")
    text = cube.format(approach="[0, 0.7071, -0.7071]", extra="", lift="[0.2, 0.6, 0.2]")
    def mpc503(target: str) -> list[str]:
        return [d.message for d in compiled(text, target)[1] if d.code.code == "MPC503"]

    iiwa = mpc503("iiwa")
    assert iiwa and "cannot reach the grasp pose" in iiwa[0]
    assert mpc503("panda") == [] and mpc503("uji") == []
    for target in list_embodiments():
        bundle, diags = compiled(text, target)
        assert bundle is not None
        if any(d.code.code == "MPC503" for d in diags):
            continue  # the iiwa, above
        axis = bundle["embodiment"]["description"]["hand"].get("closing_axis", [0, 1, 0])
        quat = bundle["fsm"]["states"][0]["params"]["waypoints"][0]["orientation"]
        rot = quat_to_matrix(quat)
        assert np.allclose(rot[:, 2], [0, 0.7071, -0.7071], atol=1e-3)
        assert abs((rot @ np.asarray(axis, float))[2]) < 1e-6, target  # jaws level


def test_a_mesh_is_planned_as_its_models_bounding_box() -> None:
    """pybullet_data's duck at scale 0.6 lies 2.6 cm along +y of its URDF's origin: the grasps
    aimed at the origin and the parallel grippers closed beside it. The factory plans with the
    box around the model where the ASM puts it (the scene keeps the mesh)."""
    duck = BOTTLE.replace("shape: cylinder, size: [0.03, 0.15]",
                          "shape: mesh, mesh: duck_vhacd.urdf, scale: 0.6").replace(
        "0.6, 0.075]", "0.574, 0.0205]")
    bundle, diags = compiled(duck.format(approach="[0, 0, -1]", extra="", lift="[0.2, 0.6, 0.2]"),
                             "panda")
    assert bundle is not None, diags
    grasp = next(s for s in bundle["fsm"]["states"] if s["name"] == "grasp_it")["params"]
    x, y, _ = grasp["object_pose_estimate"]["position"]
    assert abs(x - 0.196) < 0.002 and abs(y - 0.6) < 0.002, (x, y)
    assert grasp["approach_to"][:2] == [x, y]
    assert bundle["asm"]["environment"]["objects"][0]["position"] == [0.2, 0.574, 0.0205]


def box_task(*, across: float, along: float, height: float, z: float, approach: str) -> str:
    """A box on the table to approach (`approach`) and grasp: `across` x `along` x `height` m
    at z (its centre)."""
    return BOX.format(across=across, along=along, height=height, z=z,
                      approach=approach) + approach_and_grasp("box")


BOX = """statemachine:
  name: wide
  environment:
    surface: {{position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}}
    objects: [{{name: box, shape: box, size: [{across}, {along}, {height}], mass: 0.1,
                position: [0.2, 0.6, {z}], approach: {approach}}}]
"""


@pytest.mark.parametrize("target", list_embodiments())
@pytest.mark.parametrize("approach", ["[0, 0, -1]", "[0, 1, 0]"])
def test_an_object_wider_than_the_open_hand_is_an_error_and_a_tight_one_a_warning(
        target: str, approach: str) -> None:
    """Across the hand (along x: from above the box's narrower extent, from +y the horizontal
    across the approach) a box the model's pad opening plus 1 cm wide is MPC350 at the object,
    one with half the needed clearance a side MPC507, one with the clearance and 1 cm more
    neither; along the other axis it is 1 cm wider than the opening (from above the factory
    closes across the narrower extent)."""
    emb = require(target)
    fits, _ = compiled(box_task(across=0.01, along=0.03, height=0.05, z=0.025,
                                  approach=approach), target)
    assert fits is not None
    grasp = next(s for s in fits["fsm"]["states"] if s["name"] == "grasp_it")
    shape = jaws._resolve(emb, f"{grasp['params']['hand_shape']}_preshape")
    span = opening.opening(emb, shape)
    assert span is not None and 0.05 < span < 0.3, (target, shape, span)
    need, _ = opening.clearance_needed(emb, PREGRASP_MARGIN)
    top = approach == "[0, 0, -1]"
    for across, want in ((span + 0.01, "MPC350"), (span - need, "MPC507"),
                         (span - 2 * need - 0.01, None)):
        along = max(across, span) + 0.01 if top else 0.03
        text = box_task(across=round(across, 4), along=round(along, 4), height=0.05, z=0.025,
                          approach=approach)
        bundle, diags = compiled(text, target)
        found = [d for d in diags if d.code.code in ("MPC350", "MPC507")]
        assert [d.code.code for d in found] == ([want] if want else []), (target, across, found)
        if want == "MPC350":
            assert bundle is None and found[0].span.line == 5 and found[0].hint
            assert f"{span * 1000:.1f} mm" in found[0].message
        elif want:
            assert bundle is not None and "a side" in found[0].message


@pytest.mark.parametrize("target", list_embodiments())
def test_the_pads_reach_is_the_grasps_need_where_the_pads_are_long_enough(
        target: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """PAD_REACH (1.5 cm past an object's near face) is what a grasp needs, so it holds for a
    hand whose pads (the model's, along the approach) are at least that long, which every
    shipped robot's are; the pads' own length otherwise (approach.pad_reach)."""
    from mpc.lower import approach, reach
    from mpc.lower.params import Build

    emb = require(target)
    lengths = [high[2] - low[2] for low, high in reach.pad_boxes(emb, "open").values()]
    assert len(lengths) == len(emb.data["hand"]["fingers"]) and min(lengths) > 0.035, lengths
    asm, _ = read_bytes(box_task(across=0.03, along=0.03, height=0.05, z=0.025,
                                   approach="[0, 0, -1]").encode(), "wide.yaml")
    assert asm is not None
    b = Build(emb, asm.states[1], asm.environment.objects[0], asm.environment, asm.spans, {}, {},
              None, kinematic=True)
    assert approach.pad_reach(b) == approach.PAD_REACH
    short = {f: ((lo[0], lo[1], hi[2] - 0.01), hi) for f, (lo, hi) in
             reach.pad_boxes(emb, "open").items()}  # pads 1 cm long
    monkeypatch.setattr(reach, "pad_boxes", lambda embodiment, shape: short)
    assert approach.pad_reach(b) == pytest.approx(0.01)
