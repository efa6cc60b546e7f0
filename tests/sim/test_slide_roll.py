"""Slide (Eq. 6) of a lying cylinder: dragged along its axis it comes along; pushed across it, it
rolls under the hand (no press on its top stops that: the hand's friction on its top and the
table's on its bottom turn it the same way), and the slide says so from the wrist's force
instead of reporting "at target" for where the hand went."""

from __future__ import annotations

from typing import Any

import numpy as np
from test_slide_directions import load_data, slide_task

from mpc.lower import compile_asm
from mpc.sim.execution.runner import run

CENTRE = (0.2, 0.6, 0.028)  # the box campaign's cylinder (2.8 cm radius, 12 cm, 0.15 kg)


def cylinder_slide(press: tuple[float, float], target: tuple[float, float]) -> dict[str, Any]:
    """The cylinder lying along y (roll 90) at CENTRE, the hook hand brought over `press` (x, y)
    and slid to `target`; the slide's `failure` leads to fail_end."""
    data = slide_task((1.0, 0.0), None)
    machine = data["statemachine"]
    obj = machine["environment"]["objects"][0]
    obj.update(shape="cylinder", size=[0.028, 0.12], mass=0.15, friction=0.8,
               position=list(CENTRE), orientation=[90.0, 0.0, 0.0])
    approach = machine["states"][0]
    del approach["object"], approach["distance"]
    approach["path"] = [{"position": [press[0], press[1], 0.1], "orientation": [180.0, 0.0, 0.0]}]
    machine["states"][1]["path"] = [{"position": [target[0], target[1], CENTRE[2]]}]
    machine["transitions"].insert(3, {"origin": "slide_object", "destination": "fail_end",
                                      "events": ["failure"]})
    asm, diags = load_data(data, "roll.yaml")
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, "uji")
    assert bundle is not None, [d.message for d in diags]
    return bundle


def _slid(bundle: dict[str, Any]) -> tuple[dict[str, Any], np.ndarray, np.ndarray]:
    trace = run(bundle, seed=0)
    book = trace["objects"]["book"]
    return trace, np.array(book["initial"]["position"]), np.array(book["final"]["position"])


def test_a_cylinder_slid_across_its_axis_is_reported_rolling_not_at_target() -> None:
    """Pressed 3 cm along its axis off its middle and slid 12 cm across it (and 3 cm along):
    before, the hand went on to "at target, error 0.0097 m" while the cylinder rolled and
    turned 5.6 cm of the 12 (its top, under a hand that slides over it, moves at half the
    hand's speed at most). Now the wrist's resistance along the hand's heading is far below
    what dragging it takes, and the slide fails (the `failure` transition runs) where the hand
    first slid at speed, with the object still about where it was."""
    trace, start, end = _slid(cylinder_slide((0.2, 0.63), (0.32, 0.63)))
    slide = next(s for s in trace["states"] if s["primitive"] == "slide")
    assert trace["final_state"] == "fail_end", slide["notes"]
    assert "it does not come along" in slide["notes"][-1]
    assert np.linalg.norm(end[:2] - start[:2]) < 0.03, end


def test_a_cylinder_dragged_along_its_axis_reaches_the_target() -> None:
    """The same press on its middle, slid 12 cm along its axis: the hand's friction on its top
    drags it (no rolling that way), the resistance is the table's friction, and it arrives."""
    trace, _, end = _slid(cylinder_slide(CENTRE[:2], (0.2, 0.72)))
    assert trace["outcome"] == "success", trace["reason"]
    assert np.linalg.norm(end[:2] - [0.2, 0.72]) < 0.02, end
