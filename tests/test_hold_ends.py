"""MPC512: a state that ends a grasp's hold where nothing supports the object, or a move that
opens the hand on it (mpc/check/holds.py); tests/golden/validate/hold_ends.yaml has the
messages."""

from __future__ import annotations

from typing import Any

from mpc.asm.model import Asm, SpanTable
from mpc.check import check_asm

BOX = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1,
       "position": [0.2, 0.6, 0.025], "approach": [0, 0, -1]}
SHELF = {"name": "shelf", "shape": "box", "size": [0.2, 0.2, 0.1], "position": [0.4, 0.6, 0.05]}


def _warned(carry: dict[str, Any], last: dict[str, Any] | None = None) -> list[str]:
    """MPC512's messages for over -> grasp -> carry -> `last` (a release unless given)."""
    last = last or {"name": "let_go", "type": "release"}
    states = [{"name": "over", "type": "move", "movement": "free", "hand_shape": "open",
               "object": "box", "distance": 0.1},
              {"name": "grasp", "type": "grasp", "object": "box"},
              {"name": "carry", **carry}, last, {"name": "ok", "type": "success"}]
    chain = [("over", "grasp"), ("grasp", "carry"), ("carry", last["name"]), (last["name"], "ok")]
    trs = [{"origin": a, "destination": b, "events": [{"type": "success"}]} for a, b in chain]
    asm = Asm.from_data({"name": "t", "initial": "over", "states": states, "transitions": trs,
                         "environment": {"surface": {"position": [0.2, 0.55], "size": [1.0, 0.8],
                                                     "height": 0.0},
                                         "objects": [BOX], "obstacles": [SHELF]}},
                        SpanTable("t.yaml"))
    return [d.message for d in check_asm(asm) if d.code.code == "MPC512"]


def _to(x: float, z: float, **more: Any) -> dict[str, Any]:
    return {"type": "transport", "movement": "guarded",
            "path": [{"position": [x, 0.6, z]}], **more}


def test_a_release_in_the_air_is_warned_and_one_on_a_support_is_not() -> None:
    assert "at least 15 cm above" in _warned(_to(0.2, 0.2))[0]      # 20 cm up over the table
    assert _warned(_to(0.2, 0.05)) == []                            # box's top at the tool
    assert _warned(_to(0.4, 0.15)) == []                            # on the 10 cm shelf
    assert "at least 5 cm above" in _warned(_to(0.4, 0.2))[0]       # 5 cm over the shelf
    assert "nothing known is under it" in _warned(_to(0.8, 0.05))[0]  # past the table's edge
    assert _warned(_to(0.2, 0.2, force_threshold=5.0)) == []        # a force stop: on contact


def test_a_move_that_opens_the_hand_on_the_held_object_is_warned() -> None:
    opening = {"name": "spread", "type": "move", "movement": "guarded", "hand_shape": "open",
               "path": [{"position": [0.2, 0.6, 0.3]}]}
    warned = _warned(_to(0.2, 0.05), opening)
    assert len(warned) == 1 and "opens the hand" in warned[0] and "falls" not in warned[0]
    assert "so it falls" in _warned(_to(0.2, 0.2), opening)[0]
    keeping = {**opening, "hand_shape": "closed"}
    assert _warned(_to(0.2, 0.2), keeping) == []           # not a release: the hold goes on
    carrying = {**opening, "type": "transport"}            # a transport keeps the grasp's shape
    assert _warned(_to(0.2, 0.2), carrying) == []
