"""Slide (Eq. 6) along +x, -x, +y and -y on every robot that maps it, and with each motion type."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import yaml
from support import sliders

from mpc.asm.read import read_bytes
from mpc.lower import compile_asm
from mpc.sim.execution.runner import run

START = (0.2, 0.6, 0.015)
STEP = 0.12  # m: the slide's length


def slide_task(direction: tuple[float, float], movement: str | None) -> dict[str, Any]:
    """tasks/slide.yaml's book slid STEP along `direction` from START."""
    target = [START[0] + STEP * direction[0], START[1] + STEP * direction[1], START[2]]
    slide = {"name": "slide_object", "type": "slide", "object": "book", "hand_shape": "hook",
             "path": [{"position": target}], "force_range": [6.0, 12.0], "velocity": 0.05}
    if movement is not None:
        slide["movement"] = movement
    return {"statemachine": {
        "name": "slide",
        "environment": {
            "surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0},
            "objects": [{"name": "book", "shape": "box", "size": [0.08, 0.08, 0.03], "mass": 0.2,
                         "position": list(START), "approach": [0, 0, -1], "friction": 0.4}]},
        "states": [
            {"name": "approach", "type": "move", "movement": "free", "hand_shape": "hook",
             "object": "book", "distance": 0.08},
            slide,
            {"name": "retreat", "type": "move", "movement": "guarded",
             "path": [{"position": [target[0], target[1], 0.2]}]},
            {"name": "success_end", "type": "success"},
            {"name": "fail_end", "type": "failure"}],
        "transitions": [
            {"origin": "approach", "destination": "slide_object", "events": ["success"]},
            {"origin": "approach", "destination": "fail_end", "events": [{"timeout": {"duration": 15}}]},
            {"origin": "slide_object", "destination": "retreat", "events": ["success"]},
            {"origin": "slide_object", "destination": "fail_end",
             "events": [{"timeout": {"duration": 20}}]},
            {"origin": "retreat", "destination": "success_end", "events": ["success"]},
            {"origin": "retreat", "destination": "fail_end", "events": [{"timeout": {"duration": 10}}]}]}}


def load_data(data: dict[str, Any], file: str) -> Any:
    return read_bytes(yaml.safe_dump(data, sort_keys=False).encode(), file)


def compiled(direction: tuple[float, float], target: str, movement: str | None) -> dict[str, Any]:
    asm, diags = load_data(slide_task(direction, movement), "slide.yaml")
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, target)
    assert bundle is not None, [d.message for d in diags]
    return bundle


DIRECTIONS = {"+x": (1.0, 0.0), "-x": (-1.0, 0.0), "+y": (0.0, 1.0), "-y": (0.0, -1.0)}


@pytest.mark.slow
@pytest.mark.parametrize("target", sliders())
@pytest.mark.parametrize("name", list(DIRECTIONS))
def test_slide_reaches_its_target_in_every_direction(target: str, name: str) -> None:
    direction = DIRECTIONS[name]
    trace = run(compiled(direction, target, None), seed=0)
    assert trace["outcome"] == "success", trace["reason"]
    book = trace["objects"]["book"]
    p0, p1 = (np.array(book[k]["position"]) for k in ("initial", "final"))
    goal = np.add(START, [STEP * direction[0], STEP * direction[1], 0.0])
    assert np.linalg.norm(p1[:2] - goal[:2]) < 0.02, (p1, goal)  # within 2 cm of the target
    assert abs(p1[2] - p0[2]) < 0.005  # still lying on the table


@pytest.mark.parametrize("movement", ["free", "guarded", "constrained"])
def test_slide_takes_the_motion_type(movement: str) -> None:
    bundle = None
    if movement == "constrained":
        data = slide_task((1.0, 0.0), movement)
        data["statemachine"]["states"][1]["fixed_axes"] = ["x", "y"]
        asm, diags = load_data(data, "slide.yaml")
        assert asm is not None, diags
        bundle, diags = compile_asm(asm, sliders()[0])
    else:
        bundle = compiled((1.0, 0.0), sliders()[0], movement)
    assert bundle is not None
    slide = next(s for s in bundle["fsm"]["states"] if s["primitive"] == "slide")
    assert slide["params"]["mode"] == movement


def test_a_slide_the_hand_cannot_drag_fails_at_once() -> None:
    """A 2 kg book: dragging it (Coulomb) takes a press F with pad_friction x 0.4 x F above the
    table's 0.8 x 0.4 x (19.6 N + F), over 22 N on every slider's pads (1.5 or 1.2), above the
    force range's 12 N: the slide fails before it presses, saying why, instead of sliding over
    the book to "at target"."""
    data = slide_task((1.0, 0.0), None)
    machine = data["statemachine"]
    machine["environment"]["objects"][0]["mass"] = 2.0
    machine["transitions"].insert(3, {"origin": "slide_object", "destination": "fail_end",
                                      "events": ["failure"]})
    asm, diags = load_data(data, "slide.yaml")
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, sliders()[0])
    assert bundle is not None, [d.message for d in diags]
    trace = run(bundle, seed=0)
    assert trace["final_state"] == "fail_end"
    slide = next(s for s in trace["states"] if s["primitive"] == "slide")
    assert "cannot slide the object: dragging it takes a press over" in slide["notes"][-1]
    book = trace["objects"]["book"]
    assert np.allclose(book["initial"]["position"], book["final"]["position"], atol=2e-3)
