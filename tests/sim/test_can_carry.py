"""A 3 cm radius, 12 cm can grasped from above and carried upright, on every robot.

The stand-off before the grasp keeps the palm clear of the can's top (`hand.palm_depth`): a
stand-off measured from the object's centre alone let the Panda's palm press the can into the
table, and the closing jaws tipped it over.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import yaml

from mpc.asm.read import read_bytes
from mpc.lower import compile_asm, list_embodiments

START, GOAL = [0.2, 0.6, 0.06], [0.35, 0.55, 0.25]


def can_task() -> dict[str, Any]:
    return {"statemachine": {
        "name": "can_carry",
        "environment": {
            "surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0},
            "objects": [{"name": "can", "shape": "cylinder", "size": [0.03, 0.12], "mass": 0.2,
                         "position": START, "approach": [0, 0, -1]}]},
        "states": [
            {"name": "approach", "type": "move", "movement": "free", "hand_shape": "open"},
            {"name": "preshape_hand", "type": "move", "movement": "guarded",
             "hand_shape": "parallel_preshape"},
            {"name": "grasp_object", "type": "grasp"},
            {"name": "carry", "type": "transport", "movement": "guarded",
             "path": [{"position": [START[0], START[1], GOAL[2]]}, {"position": GOAL}]},
            {"name": "success_end", "type": "success"},
            {"name": "fail_end", "type": "failure"}],
        "transitions": [
            {"origin": "approach", "destination": "preshape_hand", "events": ["success"]},
            {"origin": "approach", "destination": "fail_end", "events": [{"timeout": {"duration": 15}}]},
            {"origin": "preshape_hand", "destination": "grasp_object", "events": ["success"]},
            {"origin": "preshape_hand", "destination": "fail_end",
             "events": [{"timeout": {"duration": 15}}]},
            {"origin": "grasp_object", "destination": "carry", "events": ["success", "grasp_stable"]},
            {"origin": "grasp_object", "destination": "fail_end",
             "events": [{"timeout": {"duration": 20}}]},
            {"origin": "carry", "destination": "fail_end", "events": ["grasp_lost"]},
            {"origin": "carry", "destination": "success_end", "events": ["success", "grasp_stable"]},
            {"origin": "carry", "destination": "fail_end", "events": [{"timeout": {"duration": 20}}]}]}}


def tilt_deg(quat: list[float]) -> float:
    x, y = quat[0], quat[1]
    return float(np.degrees(np.arccos(np.clip(1 - 2 * (x * x + y * y), -1, 1))))


@pytest.mark.slow
@pytest.mark.parametrize("target", list_embodiments())
def test_a_can_is_carried_upright(target: str) -> None:
    from mpc.sim.execution.runner import run

    asm, diags = read_bytes(yaml.safe_dump(can_task()).encode(), "can.yaml")
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, target)
    assert bundle is not None, [d.message for d in diags]
    trace = run(bundle, seed=0)
    assert trace["outcome"] == "success", trace["reason"]
    can = trace["objects"]["can"]["final"]
    assert tilt_deg(can["orientation"]) < 10, can  # carried upright
    assert np.linalg.norm(np.subtract(can["position"][:2], GOAL[:2])) < 0.03, can
    assert can["position"][2] > START[2] + 0.1, can  # lifted with the hand
