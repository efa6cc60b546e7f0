"""The vocabulary is defined once (mpc/asm/vocabulary.py): its generated copies are current, the
registries and files it cannot generate agree with it, and docs/EXTENDING.md's recipes hold."""

from __future__ import annotations

import importlib
import pkgutil
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from mpc import schema
from mpc.asm import generate
from mpc.asm import vocabulary as v
from mpc.lower.embodiment import description

ROOT = Path(__file__).resolve().parent.parent
XS = "{http://www.w3.org/2001/XMLSchema}"


def embodiments() -> dict[str, dict]:
    return {p.stem: description(p.stem) for p in sorted((ROOT / "embodiments").glob("*.yaml"))}


# --- the generated copies ----------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(generate.FILES))
def test_generated_file_is_current(name: str) -> None:
    now, new = generate.generated()[name]
    assert now == new, f"{name} is stale: run python -m mpc.asm.generate --write"


@pytest.mark.parametrize("name", sorted(generate.FILES))
def test_generation_is_idempotent(name: str) -> None:
    _, new = generate.generated()[name]
    assert generate.FILES[name](new) == new


def test_generator_rewrites_a_stale_enumeration(tmp_path: Path) -> None:
    for name in generate.FILES:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text((ROOT / name).read_text(encoding="utf-8"), encoding="utf-8")
    xsd = tmp_path / "schemas/asm.xsd"
    xsd.write_text(xsd.read_text(encoding="utf-8").replace('<xs:enumeration value="hook"/>', ""),
                   encoding="utf-8")
    texts = generate.generated(tmp_path)
    assert texts["schemas/asm.xsd"][0] != texts["schemas/asm.xsd"][1]
    assert '<xs:enumeration value="hook"/>' in texts["schemas/asm.xsd"][1]
    assert all(now == new for name, (now, new) in texts.items() if name != "schemas/asm.xsd")


def test_cli_check_mode_passes_on_the_checkout() -> None:
    assert generate.main([]) == 0


def test_state_rules_follow_the_primitives() -> None:
    rules = schema.load("asm")["$defs"]["state"]["allOf"]
    got = {r["if"]["properties"]["type"]["const"]: r["then"] for r in rules}
    assert list(got) == list(v.STATE_TYPES)
    for p in v.PRIMITIVE_SPECS:
        assert set(got[p.name]["properties"]) - {"name", "type"} == set(p.parameters)
        assert got[p.name].get("required", []) == list(p.required)


# --- the facts that are not generated ------------------------------------------------------------


def test_vocabulary_imports_cheaply() -> None:
    code = ("import sys, mpc.asm.vocabulary, mpc.asm.generate; "
            "print(sorted({'numpy', 'pybullet', 'jsonschema', 'yaml'} & set(sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=ROOT, env={"PYTHONPATH": str(ROOT)})
    assert out.stdout.strip() == "[]"


def test_parameters_are_known_to_the_checker_and_the_xsd() -> None:
    assert list(schema.load("asm")["$defs"]["parameters"]["properties"]) == list(v.PARAMETERS)
    tree = ET.parse(ROOT / "schemas/asm.xsd")
    state = tree.find(f"{XS}complexType[@name='state']/{XS}choice")
    assert [e.get("name") for e in state] == list(v.PARAMETERS)
    for p in v.PRIMITIVE_SPECS:
        assert set(p.parameters) <= set(v.PARAMETERS), p.name
        assert len(set(p.parameters)) == len(p.parameters), p.name


def test_exclusions_are_between_events_and_symmetric() -> None:
    assert all(len(pair) == 2 and pair <= set(v.EVENTS) for pair in v.EXCLUSIVE)
    for event, others in v.EXCLUDES.items():
        assert all(event in v.EXCLUDES[o] for o in others)
    assert set(v.FAILURE_EXITS) <= set(v.EVENTS) and set(v.EVENT_PARAMETERS) <= set(v.EVENTS)


def test_runner_and_detectors_use_the_vocabulary_exclusions() -> None:
    from mpc.sim.execution import detectors, runner

    assert detectors.EXCLUDES == v.EXCLUDES
    assert set(runner.INJECTABLE) <= set(v.EVENTS)
    assert {f: v.EXCLUDES[f] for f in runner.INJECTABLE} == runner.SUPPRESSES


def test_controller_registry_equals_the_vocabulary() -> None:
    from mpc.sim.execution import controllers
    from mpc.sim.execution.controllers.base import CONTROLLERS

    for module in pkgutil.iter_modules(controllers.__path__):
        importlib.import_module(f"{controllers.__name__}.{module.name}")
    assert sorted(CONTROLLERS) == sorted(v.CONTROLLERS)
    assert all(CONTROLLERS[name].__module__.endswith(f".{name}") for name in v.CONTROLLERS)


def test_factory_builders_are_for_controller_implementations() -> None:
    from mpc.lower.params import BUILDERS

    assert set(BUILDERS) <= set(v.CONTROLLERS)  # the others get the generic builder


def test_detector_registry_equals_the_vocabulary() -> None:
    from mpc.sim.execution.detectors import DETECTORS

    assert sorted(DETECTORS) == sorted(v.DETECTORS)


def _hand_classes() -> dict[str, type]:
    from mpc.sim.robot import hands

    for module in pkgutil.iter_modules(hands.__path__):
        importlib.import_module(f"{hands.__name__}.{module.name}")
    found, todo = {}, [hands.Hand]
    while todo:
        for sub in todo.pop().__subclasses__():
            todo.append(sub)
            if sub.kind != hands.Hand.kind:
                found[sub.kind] = sub
    return found


def test_hand_classes_are_the_vocabulary_hand_kinds() -> None:
    assert sorted(_hand_classes()) == sorted(v.HAND_KINDS)


def test_hand_registry_equals_the_vocabulary() -> None:
    from mpc.sim.robot import hands

    registry = getattr(hands, "HANDS", None)
    if registry is None:
        pytest.skip("mpc.sim.robot.hands has no HANDS registry (yet)")
    assert sorted(registry) == sorted(v.HAND_KINDS)


def test_hand_kinds_default_shapes_are_hand_shapes() -> None:
    for kind, shapes in v.HAND_KINDS.items():
        assert set(shapes) <= set(v.HAND_SHAPES), kind


def test_every_primitive_has_a_controller_on_some_embodiment() -> None:
    mapped = {p for desc in embodiments().values() for p, m in desc["primitives"].items() if m}
    assert set(v.PRIMITIVES) <= mapped, set(v.PRIMITIVES) - mapped


def test_embodiments_use_vocabulary_names() -> None:
    used_controllers, used_kinds = set(), set()
    for name, desc in embodiments().items():
        used_controllers |= {c["implementation"] for c in desc["controllers"].values()}
        used_kinds.add(desc["hand"]["kind"])
        assert set(desc["events"]) == set(v.EVENTS), name
        assert set(desc["sensors"]) <= set(v.SENSORS), name
    assert used_controllers == set(v.CONTROLLERS)
    assert used_kinds == set(v.HAND_KINDS)


def test_every_state_type_has_its_own_render_style() -> None:
    from mpc.render import mermaid
    from mpc.render.graph import DRAWN, STYLES

    assert list(STYLES) == [*v.STATE_TYPES, "unknown"]
    assert set(DRAWN) <= set(v.STATE_TYPES)
    looks = [(s.shape, s.fill) for s in STYLES.values()]
    assert len(set(looks)) == len(looks)
    assert set(mermaid.SHAPES) <= set(STYLES)


def test_a_new_primitive_gets_a_fallback_style() -> None:
    from mpc.render.graph import DRAWN, fallback_style

    style = fallback_style("wipe")
    assert style == fallback_style("wipe")
    assert (style.shape, style.fill) not in {(s.shape, s.fill) for s in DRAWN.values()}


# --- docs/EXTENDING.md ---------------------------------------------------------------------------


def test_extending_names_only_files_that_exist() -> None:
    text = (ROOT / "docs/EXTENDING.md").read_text(encoding="utf-8")
    paths = set(re.findall(r"`((?:mpc|schemas|embodiments|tests|docs)/[A-Za-z0-9_./]+\.[a-z]+)`", text))
    assert paths, "EXTENDING.md names no files"
    placeholder = re.compile(r"/[A-Z]+\.")  # controllers/NAME.py, hands/KIND.py
    missing = sorted(p for p in paths if not placeholder.search(p) and not (ROOT / p).exists())
    assert not missing, missing


def test_an_implementation_without_a_builder_gets_the_generic_one(monkeypatch: pytest.MonkeyPatch) -> None:
    from mpc.asm.model import Asm, SpanTable
    from mpc.lower import compile_asm, params

    monkeypatch.delitem(params.BUILDERS, "slide")  # as a new implementation would be
    box = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.1], "position": [0.3, 0.5, 0.05]}
    data = {"name": "t", "initial": "s", "environment": {"objects": [box]},
            "states": [{"name": "s", "type": "slide", "velocity": 0.04, "hand_shape": "hook",
                        "path": [{"position": [0.35, 0.5, 0.05]}]}, {"name": "ok", "type": "success"}],
            "transitions": [{"origin": "s", "destination": "ok", "events": [{"type": "success"}]}]}
    bun, diags = compile_asm(Asm.from_data(data, SpanTable("t.yaml")), "panda")
    assert bun is not None, diags
    got = bun["fsm"]["states"][0]["params"]
    assert got["velocity"] == 0.04  # the ASM's parameter over the default 0.05
    assert got["force_min"] == 2.0 and got["down_velocity"] == 0.02  # the defaults
    assert got["hand_shape"] == "closed"  # panda's fallback for hook
    assert [w["position"] for w in got["waypoints"]] == [[0.35, 0.5, 0.05]]
    assert got["object"] == "box"
