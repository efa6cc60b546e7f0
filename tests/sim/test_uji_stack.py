"""A stacked object on uji: unstack a 4 cm cube from a 5 cm one and restack them (a newcomer's
task, session 8's t11). The robust grasp's descent to contact (Eq. 1) took the top cube's
fingertips, 8 cm apart, past the 5 cm cube beneath it down to the table, and the close took
both cubes (MPC505 had warned); the second grasp then closed on the empty spot. The uji hook
now grasps an object standing on one its open fingertips pass beside with the naive grasp,
which closes at the grasp point (mpc/lower/hooks/uji.py `choose_controller`)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from support import compile_data

from mpc.sim.execution.runner import run


def step(name: str, kind: str, **params: Any) -> dict[str, Any]:
    return {"name": name, "type": kind, **params}


def restack(top_size: float = 0.04) -> dict[str, Any]:
    """'top' on 'bottom' at (0.2, 0.6): put 'top' on the table at (0.05, 0.6), then 'bottom'
    on it."""
    states, transitions = [], []
    for obj, tag in (("top", "t"), ("bottom", "b")):
        states += [
            step(f"approach_{tag}", "move", movement="free", hand_shape="open", object=obj,
                 distance=0.12),
            step(f"pre_{tag}", "move", movement="guarded", hand_shape="pinch_grasp_preshape",
                 object=obj, velocity=0.1),
            step(f"grasp_{tag}", "grasp", object=obj),
            step(f"lift_{tag}", "transport", movement="guarded",
                 path=[{"position": [0.2, 0.6, 0.22]}]),
            step(f"carry_{tag}", "transport", movement="guarded",
                 path=[{"position": [0.05, 0.6, 0.22]}]),
            step(f"place_{tag}", "place", movement="guarded", object=obj, velocity=0.05),
            step(f"release_{tag}", "release", hand_shape="open", distance=0.1)]
    states += [step("success_end", "success"), step("fail_end", "failure")]
    names = [s["name"] for s in states[:-2]]
    for origin, destination in zip(names, [*names[1:], "success_end"], strict=True):
        held = origin.startswith(("lift", "carry"))
        events = ["success", "grasp_stable"] if held or origin.startswith("grasp") \
            else ["success"]
        transitions += [{"origin": origin, "destination": destination, "events": events},
                        {"origin": origin, "destination": "fail_end",
                         "events": [{"timeout": {"duration": 15}}]}]
        if held:
            transitions.append({"origin": origin, "destination": "fail_end",
                                "events": ["grasp_lost"]})
        if origin.startswith(("grasp", "place")):
            transitions.append({"origin": origin, "destination": "fail_end",
                                "events": ["failure"]})
    h = top_size
    return {"statemachine": {
        "name": "restack",
        "environment": {
            "surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0},
            "objects": [
                {"name": "bottom", "shape": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1,
                 "position": [0.2, 0.6, 0.025], "approach": [0, 0, -1]},
                {"name": "top", "shape": "box", "size": [h, h, h], "mass": 0.05,
                 "position": [0.2, 0.6, 0.05 + h / 2], "approach": [0, 0, -1]}]},
        "states": states, "transitions": transitions}}


def controllers(bundle: dict[str, Any]) -> dict[str, str]:
    return {s["name"]: s["controller"] for s in bundle["fsm"]["states"] if s.get("controller")}


def test_a_cube_on_a_narrower_one_is_grasped_where_it_stands() -> None:
    """The 4 cm cube's robust grasp would open to 8 cm over a 5 cm support: the naive grasp
    (MPC504); the 5 cm cube on the table keeps the robust grasp."""
    bundle, diags = compile_data(restack(), "uji", "restack.yaml")
    chosen = controllers(bundle)
    assert chosen["grasp_t"] == "naive_grasp"
    assert chosen["grasp_b"] == "robust_grasp"
    assert any(d.code.code == "MPC504" and "grasp_t" in d.message for d in diags)


@pytest.mark.slow
def test_uji_unstacks_and_restacks_two_cubes() -> None:
    """Seed 0: the first grasp lifts the top cube alone (the bottom one stays until its own
    grasp), and the bottom cube ends on the top one. Before: both were carried off together
    and grasp_b closed on nothing."""
    bundle, _ = compile_data(restack(), "uji", "restack.yaml")
    trace = run(bundle, seed=0, max_time=80.0)
    assert trace["outcome"] == "success", (trace["reason"], trace["visited"])
    top, bottom = (np.array(trace["objects"][n]["final"]["position"]) for n in ("top", "bottom"))
    assert top[2] == pytest.approx(0.02, abs=0.005)
    assert bottom[2] == pytest.approx(0.04 + 0.025, abs=0.005)   # on the top cube
    assert np.linalg.norm(bottom[:2] - top[:2]) < 0.025
