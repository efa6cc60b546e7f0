"""A slide, then a grasp of the slid object (user10's t03b_slide_then_grasp), and a slide that
does not start over its object (t03), seed 0."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import yaml

from mpc.asm.read import read_bytes
from mpc.lower import compile_asm
from mpc.sim.execution.runner import run

TILE = {"name": "tile", "shape": "box", "size": [0.05, 0.05, 0.03], "mass": 0.1,
        "position": [0.1, 0.6, 0.015], "approach": [0, 0, -1]}
TARGET = [0.25, 0.6, 0.015]


def _task(first_move: bool) -> dict[str, Any]:
    """Slide the tile 15 cm along +x, lift the hand, grasp the tile and lift it. A 3 cm tile:
    t03b's 4 cm one tips on the Panda (MPC511, tests/test_slide_lowering.py)."""
    states = [
        {"name": "above", "type": "move", "movement": "free", "hand_shape": "hook",
         "object": "tile", "distance": 0.08},
        {"name": "slide_it", "type": "slide", "object": "tile", "hand_shape": "hook",
         "path": [{"position": TARGET}], "force_range": [3, 10]},
        {"name": "up", "type": "move", "movement": "guarded",
         "path": [{"position": [TARGET[0], TARGET[1], 0.2]}]},
        {"name": "approach", "type": "move", "movement": "free", "hand_shape": "open",
         "object": "tile", "distance": 0.1},
        {"name": "grasp", "type": "grasp", "object": "tile"},
        {"name": "lift", "type": "transport", "movement": "guarded",
         "path": [{"position": [TARGET[0], TARGET[1], 0.2]}]},
        {"name": "success_end", "type": "success"},
        {"name": "fail_end", "type": "failure"}]
    if not first_move:
        states = states[1:]
    names = [s["name"] for s in states[:-2]]
    trs = [{"origin": a, "destination": b, "events": ["success"]}
           for a, b in zip(names, [*names[1:], "success_end"], strict=True)]
    trs += [{"origin": n, "destination": "fail_end", "events": [{"timeout": {"duration": 20}}]}
            for n in names]
    trs += [{"origin": "slide_it", "destination": "fail_end", "events": ["failure"]},
            {"origin": "grasp", "destination": "fail_end", "events": ["failure"]}]
    return {"statemachine": {
        "name": "slide_then_grasp",
        "environment": {"surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0},
                        "objects": [TILE]},
        "states": states, "transitions": trs}}


def _bundle(first_move: bool, target: str) -> dict[str, Any]:
    raw = yaml.safe_dump(_task(first_move), sort_keys=False).encode()
    asm, diags = read_bytes(raw, "slide_then_grasp.yaml")
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, target)
    assert bundle is not None, [d.message for d in diags]
    return bundle


@pytest.mark.slow
def test_a_grasp_after_a_slide_takes_the_object_where_the_slide_left_it() -> None:
    """Before, the grasp aimed at the ASM's (0.10, 0.6): the iiwa slid the tile to x = 0.239
    and its jaws then closed on nothing there. Now the grasp is planned at the slide's target."""
    trace = run(_bundle(True, "iiwa"), seed=0)
    assert trace["outcome"] == "success", trace["reason"]
    final = np.array(trace["objects"]["tile"]["final"]["position"])
    assert final[2] >= TILE["position"][2] + 0.1
    assert np.linalg.norm(final[:2] - np.array(TARGET[:2])) < 0.03


@pytest.mark.slow
def test_a_slide_that_does_not_start_over_its_object_says_how_to_fix_it() -> None:
    """The slide as the first state comes down 25 cm from the Panda's home onto nothing; its
    failure said only "nothing under the hand"."""
    trace = run(_bundle(False, "panda"), seed=0, max_time=30.0)
    slide = next(s for s in trace["states"] if s["state"] == "slide_it")
    assert slide["status"] == "failure"
    note = slide["notes"][-1]
    assert "nothing under the hand" in note and "start the slide over its object" in note
