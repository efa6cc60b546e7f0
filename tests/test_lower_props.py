"""Lowering properties (Hypothesis): the translation rules hold for random ASMs on every target,
and the result does not depend on the order of the transitions."""

from __future__ import annotations

import json
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from mpc.asm.model import Asm, SpanTable
from mpc.asm.vocabulary import EVENTS, HAND_SHAPES, MOVEMENTS, PRIMITIVE, PRIMITIVES
from mpc.diagnostics import has_errors
from mpc.lower import list_embodiments, load_embodiment
from mpc.lower.factory import Factory
from mpc.lower.translator import conditions_complete, translate

FACTORIES = {name: Factory(load_embodiment(name)[0]) for name in list_embodiments()}  # type: ignore[arg-type]
coord = st.floats(min_value=-0.2, max_value=0.9, allow_nan=False).map(lambda v: round(v, 3))
waypoint = st.fixed_dictionaries({"position": st.lists(coord, min_size=3, max_size=3)},
                                 optional={"orientation": st.lists(
                                     st.integers(-180, 180), min_size=3, max_size=3)})


@st.composite
def states(draw: st.DrawFn) -> list[dict[str, Any]]:
    out = []
    for i in range(draw(st.integers(1, 7))):
        kind = draw(st.sampled_from(PRIMITIVES))
        state: dict[str, Any] = {"name": f"s{i}", "type": kind}
        spec = PRIMITIVE[kind]
        if spec.arm_motion and "movement" in spec.parameters:  # not grasp's approach movement
            state["movement"] = draw(st.sampled_from(MOVEMENTS))
            if state["movement"] == "constrained":
                state["fixed_axes"] = ["x", "y"]
        if "path" in spec.required or (kind != "grasp" and draw(st.booleans())):
            state["path"] = draw(st.lists(waypoint, min_size=1, max_size=3))
        if kind != "place" and draw(st.booleans()):
            state["hand_shape"] = draw(st.sampled_from(HAND_SHAPES))
        out.append(state)
    return [*out, {"name": "ok", "type": "success"}, {"name": "ko", "type": "failure"}]


@st.composite
def asms(draw: st.DrawFn) -> dict[str, Any]:
    sts = draw(states())
    actives = [s["name"] for s in sts if s["type"] not in ("success", "failure")]
    names = [s["name"] for s in sts]
    transitions = []
    for _ in range(draw(st.integers(0, 12))):
        kinds = draw(st.lists(st.sampled_from(EVENTS), min_size=1, max_size=3, unique=True))
        events = [{"type": k, **({"duration": 5.0} if k == "timeout" else {})} for k in kinds]
        transitions.append({"origin": draw(st.sampled_from(actives)),
                            "destination": draw(st.sampled_from(names)), "events": events})
    objects = draw(st.sampled_from([[], [{"name": "box", "shape": "box", "size": [0.05] * 3,
                                          "position": [0.2, 0.6, 0.025]}]]))
    return {"name": "gen", "initial": "s0", "states": sts, "transitions": transitions,
            "environment": {"objects": objects}}


def _asm(data: dict[str, Any]) -> Asm:
    return Asm.from_data(data, SpanTable("gen.yaml"))


@settings(max_examples=150, deadline=None)
@given(asms(), st.sampled_from(sorted(FACTORIES)))
def test_translation_rules(data: dict[str, Any], target: str) -> None:
    asm = _asm(data)
    fsm, diags = translate(asm, FACTORIES[target])  # translate() itself asserts the rules
    assert [s["asm_state"] for s in fsm["states"]] == [s.name for s in asm.states]
    assert len({s["name"] for s in fsm["states"]}) == len(asm.states)
    assert [t["index"] for t in fsm["transitions"]] == list(range(len(asm.transitions)))
    for fsm_t, asm_t in zip(fsm["transitions"], asm.transitions, strict=True):
        assert len(fsm_t["events"]) == len(asm_t.events)
    if not has_errors(diags):
        assert conditions_complete(fsm)
        json.dumps(fsm, allow_nan=False)
    for state in fsm["states"]:
        assert (state["controller"] is None) == (state["terminal"] is not None or
                                                 state["params"] is None)


def _without_index(t: dict[str, Any]) -> str:
    return json.dumps({k: v for k, v in t.items() if k != "index"}, sort_keys=True)


@settings(max_examples=100, deadline=None)
@given(asms(), st.sampled_from(sorted(FACTORIES)), st.randoms(use_true_random=False))
def test_transition_order_does_not_matter(data: dict[str, Any], target: str, rnd: Any) -> None:
    shuffled = dict(data, transitions=list(data["transitions"]))
    rnd.shuffle(shuffled["transitions"])
    fsm_a, diags_a = translate(_asm(data), FACTORIES[target])
    fsm_b, diags_b = translate(_asm(shuffled), FACTORIES[target])
    assert fsm_a["states"] == fsm_b["states"]
    assert sorted(map(_without_index, fsm_a["transitions"])) == sorted(
        map(_without_index, fsm_b["transitions"]))
    assert sorted(d.message for d in diags_a) == sorted(d.message for d in diags_b)
