"""A 3 cm radius, 12 cm can grasped from above and carried upright, on every robot.

The stand-off before the grasp keeps the palm clear of the can's top (`hand.palm_depth`): a
stand-off measured from the object's centre alone let the Panda's palm press the can into the
table, and the closing jaws tipped it over.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from support import compile_data, grasp_and_carry, tilt_deg

from mpc.lower import list_embodiments

START, GOAL = [0.2, 0.6, 0.06], [0.35, 0.55, 0.25]


def can_task() -> dict[str, Any]:
    return grasp_and_carry(
        "can_carry", {"name": "can", "shape": "cylinder", "size": [0.03, 0.12], "mass": 0.2,
                      "position": START, "approach": [0, 0, -1]},
        [[START[0], START[1], GOAL[2]], GOAL])


@pytest.mark.slow
@pytest.mark.parametrize("target", list_embodiments())
def test_a_can_is_carried_upright(target: str) -> None:
    from mpc.sim.execution.runner import run

    bundle, _ = compile_data(can_task(), target, "can.yaml")
    trace = run(bundle, seed=0)
    assert trace["outcome"] == "success", trace["reason"]
    can = trace["objects"]["can"]["final"]
    assert tilt_deg(can["orientation"]) < 10, can  # carried upright
    assert np.linalg.norm(np.subtract(can["position"][:2], GOAL[:2])) < 0.03, can
    assert can["position"][2] > START[2] + 0.1, can  # lifted with the hand
