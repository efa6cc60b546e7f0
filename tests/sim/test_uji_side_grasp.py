"""Side grasps on uji (the BH8-282 with the naive grasp the uji hook picks for a side approach).

A compiled task's guarded move stands the tool at the grasp point; the naive grasp's forward
move then ends there (`approach_to`) instead of going on up to 10 cm until something touches:
from the side the knuckles touched a 5 x 5 x 16 cm box first, 7.6 cm on, with the box against
the palm behind the pads' sweep, and the fingers closed on nothing (+x, -x and +y alike).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from support import compile_data, grasp_and_carry, tilt_deg

from mpc.sim.execution.runner import run

OBJECTS: dict[str, dict[str, Any]] = {
    "box": {"shape": "box", "size": [0.05, 0.05, 0.16], "mass": 0.1},
    "can": {"shape": "cylinder", "size": [0.03, 0.12], "mass": 0.1},
    "bottle": {"shape": "cylinder", "size": [0.03, 0.15], "mass": 0.15},
}


def side_task(name: str, approach: list[float], xy: tuple[float, float]) -> dict[str, Any]:
    spec = OBJECTS[name]
    height = spec["size"][2] if spec["shape"] == "box" else spec["size"][1]
    position = [xy[0], xy[1], height / 2]
    return grasp_and_carry(
        "uji_side", {"name": "obj", **spec, "position": position, "approach": approach},
        [[xy[0], xy[1], height / 2 + 0.15]], carry="lift_object", carry_timeout=15)


def test_the_side_grasp_closes_at_the_grasp_point() -> None:
    """The naive grasp's `approach_to` is the preshape move's waypoint (the grasp point)."""
    bundle, _ = compile_data(side_task("box", [1, 0, 0], (0.2, 0.6)), "uji", "side.yaml")
    states = {s["name"]: s for s in bundle["fsm"]["states"]}
    grasp = states["grasp_object"]
    assert grasp["controller"] == "naive_grasp"
    [wp] = states["preshape_hand"]["params"]["waypoints"]
    assert grasp["params"]["approach_to"] == pytest.approx(wp["position"], abs=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize(("name", "approach", "xy"), [
    ("box", [1, 0, 0], (0.2, 0.6)), ("box", [-1, 0, 0], (0.2, 0.6)),
    ("box", [0, 1, 0], (0.2, 0.6)), ("box", [0, -1, 0], (0.2, 0.5)),
    ("bottle", [1, 0, 0], (0.2, 0.6)), ("can", [1, 0, 0], (0.2, 0.6))],
    ids=["box+x", "box-x", "box+y", "box-y", "bottle+x", "can+x"])
def test_uji_grasps_from_the_side_and_lifts_upright(name: str, approach: list[float],
                                                    xy: tuple[float, float]) -> None:
    """Seed 0; before, the box from every side and the bottle from +x closed on nothing
    (from -y, at y 0.6 and beyond, the arm cannot reach: MPC503)."""
    bundle, codes = compile_data(side_task(name, approach, xy), "uji", "side.yaml")
    assert "MPC503" not in [d.code.code for d in codes]
    trace = run(bundle, seed=0, max_time=40.0)
    assert trace["outcome"] == "success", (trace["reason"], trace["visited"])
    obj = trace["objects"]["obj"]
    p0, p1 = (np.array(obj[k]["position"]) for k in ("initial", "final"))
    assert p1[2] - p0[2] >= 0.12, (p0, p1)
    assert tilt_deg(obj["final"]["orientation"]) < 15
