"""Property tests of the front end: no input crashes it; XML -> model -> YAML -> model is lossless."""

from __future__ import annotations

import random

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mpc.asm import read_bytes
from mpc.asm.vocabulary import EVENTS, HAND_SHAPES, MOVEMENTS, PRIMITIVE, STATE_TYPES
from mpc.asm.write_xml import to_xml
from mpc.asm.write_yaml import to_yaml
from mpc.check import check_asm, check_bytes
from mpc.diagnostics import Diagnostic

NAMES = st.sampled_from(["a", "b", "c", "d", "e", "grasp_it", "lift", "done", "fail"])
coord = st.floats(-1, 1, allow_nan=False).map(lambda x: round(x, 3))


@st.composite
def states(draw: st.DrawFn) -> dict:
    kind = draw(st.sampled_from(STATE_TYPES))
    state = {"name": draw(NAMES), "type": kind}
    required = PRIMITIVE[kind].required if kind in PRIMITIVE else ()
    if "movement" in required:
        state["movement"] = draw(st.sampled_from(MOVEMENTS))
        if state["movement"] == "constrained":
            state["fixed_axes"] = ["x", "y"]
    if "path" in required or (kind == "move" and draw(st.booleans())):
        state["path"] = [{"position": [draw(coord), draw(coord), draw(coord)]}]
    if kind not in ("success", "failure") and draw(st.booleans()):
        state["hand_shape"] = draw(st.sampled_from(HAND_SHAPES))
    return state


@st.composite
def asms(draw: st.DrawFn) -> dict:
    sts = draw(st.lists(states(), min_size=1, max_size=8))
    names = [s["name"] for s in sts]
    events = st.lists(st.sampled_from([e for e in EVENTS if e != "timeout"]), min_size=1, max_size=3,
                      unique=True).map(lambda es: [{"type": e} for e in es])
    timeout = st.floats(0.5, 60).map(lambda d: [{"type": "timeout", "duration": round(d, 2)}])
    trs = draw(st.lists(st.fixed_dictionaries({
        "origin": st.sampled_from(names), "destination": st.sampled_from(names),
        "events": events | timeout}), max_size=12))
    return {"states": sts, "transitions": trs}


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.binary(max_size=400), st.sampled_from(["x.xml", "x.yaml"]))
def test_random_bytes_never_crash(raw: bytes, name: str) -> None:
    asm, diags = read_bytes(raw, name)
    assert all(isinstance(d, Diagnostic) for d in diags)
    checked, all_diags = check_bytes(raw, name)
    assert all(isinstance(d, Diagnostic) for d in all_diags)
    assert (checked is None) == (asm is None)


@settings(max_examples=100, deadline=None)
@given(asms())
def test_random_graphs_never_crash_and_order_does_not_matter(data: dict) -> None:
    asm, _ = read_bytes(to_xml(data).encode(), "g.xml")
    assert asm is not None
    found = {(d.code.code, d.message) for d in check_asm(asm)}
    shuffled = dict(data, transitions=random.Random(0).sample(data["transitions"], len(data["transitions"])))
    asm2, _ = read_bytes(to_xml(shuffled).encode(), "g.xml")
    assert {(d.code.code, d.message) for d in check_asm(asm2)} == found


@settings(max_examples=100, deadline=None)
@given(asms())
def test_xml_to_model_to_yaml_to_model_is_the_same_model(data: dict) -> None:
    from_xml, _ = read_bytes(to_xml(data).encode(), "a.xml")
    assert from_xml is not None
    from_yaml, _ = read_bytes(to_yaml(from_xml).encode(), "a.yaml")
    assert from_yaml is not None
    assert from_yaml.to_data() == from_xml.to_data()
    assert [s.name for s in from_yaml.states] == [s.name for s in from_xml.states]


def test_fig2_xml_and_yaml_are_the_same_model() -> None:
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent / "tasks"
    xml, _ = read_bytes((root / "grasp_and_lift.xml").read_bytes(), "grasp_and_lift.xml")
    yml, _ = read_bytes((root / "grasp_and_lift.yaml").read_bytes(), "grasp_and_lift.yaml")
    assert xml is not None and yml is not None
    assert xml.to_data() == yml.to_data()


def test_accelerated_schema_check_agrees_with_the_reference() -> None:
    from pathlib import Path

    from mpc.asm.read import parse
    from mpc.asm.source import admit
    from mpc.check.schema import schema_diagnostics

    root = Path(__file__).resolve().parent.parent
    files = [*root.glob("tasks/*.*"), *root.glob("tests/golden/validate/*.xml"),
             *root.glob("tests/golden/validate/*.yaml")]
    checked = 0
    for path in files:
        source, _ = admit(path.name, path.read_bytes())
        if source is None:
            continue
        data, spans, _ = parse(source)
        if data is None:
            continue
        fast = sorted(d.sort_key() for d in schema_diagnostics(data, spans))
        reference = sorted(d.sort_key() for d in schema_diagnostics(data, spans, accelerate=False))
        assert fast == reference, path.name
        checked += 1
    assert checked >= 8
