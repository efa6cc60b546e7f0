"""Lowering: the mapping tables, concrete parameters, failure diagnostics, notes, determinism."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml

from mpc import bundle
from mpc.asm import load
from mpc.asm.model import Asm, SpanTable
from mpc.asm.vocabulary import EVENTS, PRIMITIVES
from mpc.lower import (
    compile_asm,
    explain,
    list_embodiments,
    load_embodiment,
    lower,
    portability,
    targets,
)
from mpc.lower.embodiment import EmbodimentError, description, parse_embodiment
from mpc.lower.geometry import quat_from_euler_deg
from mpc.lower.report import explain_text, portability_text, targets_text
from mpc.lower.translator import TranslationError, check_rules
from mpc.resources import data_dir

BOX = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.10], "mass": 0.15,
       "position": [0.2, 0.6, 0.05], "orientation": [0, 0, 0], "approach": [0, 0, -1]}
TABLE_5 = {"grasp": "grasp", "move": "move", "push": "move", "transport": "transport",
           "place": "transport", "slide": None, "release": "release"}
TABLE_3 = {"grasp": "robust_grasp", "move": "transport", "push": "transport",
           "transport": "transport", "place": "place", "slide": "slide", "release": "release"}
PANDA = {"grasp": "grasp", "move": "transport", "push": "transport", "transport": "transport",
         "place": "place", "slide": "slide", "release": "release"}


def make_asm(states: list[dict[str, Any]], transitions: list[dict[str, Any]] | None = None,
             objects: list[dict[str, Any]] | None = None, file: str = "t.yaml") -> Asm:
    """An ASM from canonical data: the states in a chain, each ending in success/failure;
    with `transitions` given, those and the terminal states ok and ko."""
    if transitions is not None:
        states = [*states, {"name": "ok", "type": "success"}, {"name": "ko", "type": "failure"}]
    else:
        names = [s["name"] for s in states]
        transitions = [{"origin": a, "destination": b, "events": [{"type": "success"}]}
                       for a, b in zip(names, [*names[1:], "done"], strict=True)]
        transitions += [{"origin": n, "destination": "failed",
                         "events": [{"type": "timeout", "duration": 10.0}]} for n in names]
        states = [*states, {"name": "done", "type": "success"},
                  {"name": "failed", "type": "failure"}]
    data: dict[str, Any] = {"name": "t", "initial": states[0]["name"], "states": states,
                            "transitions": transitions}
    data["environment"] = {"objects": [BOX] if objects is None else objects}
    return Asm.from_data(data, SpanTable(file))


def fsm_state(fsm: dict[str, Any], name: str) -> dict[str, Any]:
    return next(s for s in fsm["fsm"]["states"] if s["name"] == name) if "fsm" in fsm else next(
        s for s in fsm["states"] if s["name"] == name)


def codes(diags: list[Any]) -> list[str]:
    return [d.code.code for d in diags]


def every_primitive() -> list[dict[str, Any]]:
    path = [{"position": [0.2, 0.5, 0.2]}]
    return [
        {"name": "s_move", "type": "move", "movement": "free", "path": path},
        {"name": "s_push", "type": "push", "movement": "guarded", "path": path},
        {"name": "s_grasp", "type": "grasp"},
        {"name": "s_transport", "type": "transport", "movement": "guarded", "path": path},
        {"name": "s_place", "type": "place"},
        {"name": "s_release", "type": "release"},
        {"name": "s_slide", "type": "slide", "path": path},
    ]


# --- the mapping tables -----------------------------------------------------------------------


def test_embodiments_are_shipped() -> None:
    assert list_embodiments() == sorted(p.stem for p in data_dir("embodiments").glob("*.yaml"))
    for name in list_embodiments():
        embodiment, diags = load_embodiment(name)
        assert embodiment is not None, diags
        assert embodiment.name == name


@pytest.mark.parametrize(("target", "table"), [("melfa", TABLE_5), ("uji", TABLE_3),
                                               ("panda", PANDA)])
def test_explain_follows_the_paper(target: str, table: dict[str, str | None]) -> None:
    info = explain(target)
    rows = {r["primitive"]: r["controller"] for r in info["primitives"]}
    assert {p: rows[p] for p in table} == table  # the paper's primitives; later ones may follow
    assert set(rows) <= set(PRIMITIVES)
    events = {r["event"] for r in info["events"]}
    assert {"success", "grasp_stable", "grasp_lost", "timeout", "hardware_failure"} <= events
    assert events == set(EVENTS)  # Table 2 and the extension `failure`, on every robot
    timeout = next(r for r in info["events"] if r["event"] == "timeout")
    assert [d["implementation"] for d in timeout["detectors"]] == ["timer"]
    failure = next(r for r in info["events"] if r["event"] == "hardware_failure")
    assert [d["implementation"] for d in failure["detectors"]] == ["physics_fault", "joint_limits"]
    text = explain_text(info)
    assert "abstract primitive" in text and target in text


def test_table_requirements() -> None:
    uji = {r["primitive"]: r for r in explain("uji")["primitives"]}
    assert "wrist_ft" in uji["grasp"]["requires"] and "tactile" in uji["grasp"]["requires"]
    assert uji["place"]["requires"] == ["arm", "wrist_ft"]
    assert uji["move"]["requires"] == ["arm"]
    assert uji["grasp"]["other_parameters"] == "Pregrasp size, grasp preshape"
    melfa = {r["primitive"]: r for r in explain("melfa")["primitives"]}
    assert melfa["transport"]["requires"] == ["arm", "tactile"]
    assert melfa["slide"]["implementation"] is None


def test_explain_unknown_target_raises() -> None:
    with pytest.raises(EmbodimentError) as info:
        explain("melfx")
    assert codes(info.value.diagnostics) == ["MPC306"]
    assert info.value.diagnostics[0].hint == "did you mean 'melfa'?"


def test_targets_table() -> None:
    rows, skipped = targets()
    assert skipped == [] and all(r["loads"] for r in rows)
    assert [r["name"] for r in rows] == list_embodiments()
    by_name = {r["name"]: r for r in rows}
    assert "slide" not in by_name["melfa"]["maps"] and "slide" in by_name["uji"]["maps"]
    assert "melfa" in targets_text(rows)


@pytest.mark.parametrize(("target", "table"), [("uji", TABLE_3), ("panda", PANDA), ("iiwa", PANDA)])
def test_every_primitive_maps(target: str, table: dict[str, str]) -> None:
    bun, diags = compile_asm(make_asm(every_primitive()), target)
    assert bun is not None, diags
    for state in bun["fsm"]["states"]:
        if state["terminal"] is None:
            assert state["controller"] == table[state["primitive"]]


def test_melfa_maps_all_but_slide() -> None:
    states = [s for s in every_primitive() if s["type"] != "slide"]
    bun, diags = compile_asm(make_asm(states), "melfa")
    assert bun is not None, diags
    got = {s["primitive"]: (s["controller"], s["implementation"]) for s in bun["fsm"]["states"]}
    assert got["place"] == ("transport", "transport")
    assert got["push"] == ("move", "transport")
    assert got["grasp"] == ("grasp", "grasp")


# --- concrete parameters ----------------------------------------------------------------------


def test_move_without_path_goes_to_a_stand_off() -> None:
    asm = make_asm([
        {"name": "approach", "type": "move", "movement": "free", "hand_shape": "open"},
        {"name": "pre", "type": "move", "movement": "guarded", "distance": 0.05},
    ])
    bun, _ = compile_asm(asm, "melfa")
    assert bun is not None
    approach = fsm_state(bun, "approach")["params"]
    assert approach["waypoints"] == [{"position": [0.2, 0.6, 0.17],
                                      "orientation": [1.0, 0.0, 0.0, 0.0]}]
    assert approach["mode"] == "free" and approach["hand_shape"] == "open"
    assert approach["object_pose_estimate"]["position"] == [0.2, 0.6, 0.05]
    pre = fsm_state(bun, "pre")["params"]
    assert pre["waypoints"][0]["position"] == [0.2, 0.6, 0.1]


def test_side_approach_orientation() -> None:
    side = {**BOX, "approach": [1, 0, 0]}
    bun, _ = compile_asm(make_asm([{"name": "a", "type": "move", "movement": "free"}],
                                  objects=[side]), "uji")
    assert bun is not None
    waypoint = fsm_state(bun, "a")["params"]["waypoints"][0]
    assert waypoint["position"] == [0.08, 0.6, 0.05]
    assert waypoint["orientation"] == [0.5, 0.5, 0.5, 0.5]  # tool z along +x


def test_path_orientation_degrees_to_quaternion() -> None:
    path = [{"position": [0.2, 0.5, 0.2], "orientation": [180, 0, 90]}]
    bun, _ = compile_asm(make_asm([{"name": "t", "type": "transport", "movement": "guarded",
                                    "path": path}]), "panda")
    assert bun is not None
    q = fsm_state(bun, "t")["params"]["waypoints"][0]["orientation"]
    assert q == pytest.approx([0.707106781, 0.707106781, 0.0, 0.0], abs=1e-8)


@pytest.mark.parametrize("rpy", [(180, 0, 90), (10, 20, 30), (-45, 60, 170), (0, 90, 0)])
def test_euler_matches_pybullet(rpy: tuple[float, float, float]) -> None:
    p = pytest.importorskip("pybullet")
    expected = p.getQuaternionFromEuler([math.radians(a) for a in rpy])
    assert quat_from_euler_deg(rpy) == pytest.approx(list(expected), abs=1e-8)


def test_asm_parameters_override_defaults() -> None:
    asm = make_asm([
        {"name": "t", "type": "transport", "movement": "constrained", "fixed_axes": ["x", "y"],
         "path": [{"position": [0.2, 0.5, 0.2]}], "velocity": 0.1, "acceleration": 0.3,
         "force_threshold": 12.0},
        {"name": "g", "type": "grasp", "grip_force": 7.0},
        {"name": "r", "type": "release", "distance": 0.03},
        {"name": "s", "type": "slide", "path": [{"position": [0.3, 0.5, 0.05]}],
         "force_range": [1.0, 3.0]},
    ])
    bun, diags = compile_asm(asm, "uji")
    assert bun is not None, diags
    t = fsm_state(bun, "t")["params"]
    assert (t["mode"], t["fixed_axes"], t["max_velocity"], t["max_acceleration"],
            t["force_threshold"], t["hold"]) == ("constrained", ["x", "y"], 0.1, 0.3, 12.0, True)
    assert fsm_state(bun, "g")["params"]["grip_force"] == 7.0
    assert fsm_state(bun, "r")["params"]["retreat_distance"] == 0.03
    s = fsm_state(bun, "s")["params"]
    assert (s["target"], s["force_min"], s["force_max"]) == ([0.3, 0.5, 0.05], 1.0, 3.0)


def test_place_after_a_transport_puts_the_object_down() -> None:
    asm = make_asm([
        {"name": "carry", "type": "transport", "movement": "guarded",
         "path": [{"position": [0.0, 0.5, 0.2]}]},
        {"name": "put", "type": "place"},
    ])
    melfa, _ = compile_asm(asm, "melfa")
    assert melfa is not None
    params = fsm_state(melfa, "put")["params"]
    assert params["waypoints"] == [{"position": [0.0, 0.5, 0.04], "orientation": None}]
    assert params["hold"] is True and params["force_threshold"] == 3.0
    uji, _ = compile_asm(asm, "uji")
    assert uji is not None
    assert fsm_state(uji, "put")["params"]["max_distance"] == pytest.approx(0.2)


def test_an_object_picked_from_a_shelf_is_put_down_on_the_table() -> None:
    """The place reaches down to where the object rests on the table, from its size: its start
    height (on a 10 cm shelf) had stopped the place's travel at the shelf's height ("no support
    within max_distance"), and the Melfa's down waypoint in the air."""
    shelf_box = {"name": "box", "shape": "box", "size": [0.04, 0.04, 0.06],
                 "position": [0.3, 0.62, 0.13]}
    asm = make_asm([
        {"name": "carry", "type": "transport", "movement": "guarded",
         "path": [{"position": [0.08, 0.55, 0.25]}]},
        {"name": "put", "type": "place"},
    ], objects=[shelf_box])
    melfa, _ = compile_asm(asm, "melfa")
    assert melfa is not None
    assert fsm_state(melfa, "put")["params"]["waypoints"][0]["position"] == [0.08, 0.55, 0.02]
    uji, _ = compile_asm(asm, "uji")
    assert uji is not None  # 0.25 - 0.03 + PLACE_MARGIN
    assert fsm_state(uji, "put")["params"]["max_distance"] == pytest.approx(0.27)


def test_place_with_unknown_start_fails_on_melfa() -> None:
    asm = make_asm([{"name": "a", "type": "move", "movement": "free"},
                    {"name": "put", "type": "place"}])
    bun, diags = compile_asm(asm, "melfa")
    assert bun is None
    assert codes(diags) == ["MPC301"]
    assert "put" in diags[0].message
    assert compile_asm(asm, "uji")[0] is not None  # uji's place moves down to contact


def test_event_detectors() -> None:
    asm = make_asm([{"name": "g", "type": "grasp"}], transitions=[
        {"origin": "g", "destination": "ok", "events": [{"type": "success"},
                                                        {"type": "grasp_stable"}]},
        {"origin": "g", "destination": "ko", "events": [{"type": "grasp_lost"}]},
        {"origin": "g", "destination": "ko", "events": [{"type": "timeout", "duration": 5}]},
        {"origin": "g", "destination": "ko", "events": [{"type": "hardware_failure"}]},
    ])
    bun, diags = compile_asm(asm, "melfa")
    assert bun is not None, diags
    events = {e["event"]: e for t in bun["fsm"]["transitions"] for e in t["events"]}
    stable = events["grasp_stable"]
    assert stable["combine"] == "all"
    assert stable["detectors"][0]["params"]["pads"] == ["pad_left", "pad_right"]
    assert stable["detectors"][1]["negate"] is True
    assert events["grasp_lost"]["combine"] == "any"
    assert events["timeout"]["detectors"] == [{"implementation": "timer",
                                               "params": {"duration": 5.0}, "negate": False}]
    assert events["success"]["detectors"][0]["implementation"] == "controller_done"


# --- failures and notes -----------------------------------------------------------------------


def test_slide_on_melfa_is_unmapped() -> None:
    asm = make_asm([{"name": "slide_it", "type": "slide",
                     "path": [{"position": [0.3, 0.5, 0.05]}]}])
    bun, diags = compile_asm(asm, "melfa")
    assert bun is None
    assert codes(diags) == ["MPC301"]
    assert "slide_it" in diags[0].message
    assert diags[0].message.endswith("melfa maps grasp, move, push, transport, place, release")
    assert diags[0].span == asm.states[0].span


def test_fallback_is_a_note() -> None:
    asm = make_asm([{"name": "g", "type": "grasp", "hand_shape": "cylindrical"}])
    bun, diags = compile_asm(asm, "melfa")
    assert bun is not None
    assert codes(diags) == ["MPC305"]
    assert diags[0].level.value == "note"
    assert "'cylindrical'" in diags[0].message and "'parallel'" in diags[0].message
    assert fsm_state(bun, "g")["params"]["hand_shape"] == "parallel"


def test_shape_without_fallback_is_an_error() -> None:
    asm = make_asm([{"name": "m", "type": "move", "movement": "free", "hand_shape": "hook"}])
    bun, diags = compile_asm(asm, "melfa")
    assert bun is None
    assert codes(diags) == ["MPC304"]
    assert "hook" in diags[0].message and "parallel_preshape" in (diags[0].hint or "")


def test_waypoint_outside_workspace() -> None:
    asm = make_asm([{"name": "far", "type": "move", "movement": "free",
                     "path": [{"position": [0.2, 0.5, 0.2]}, {"position": [2.0, 0.5, 0.2]}]}])
    bun, diags = compile_asm(asm, "melfa")
    assert bun is None
    assert codes(diags) == ["MPC303"]
    assert "waypoint 2" in diags[0].message and "x 2 > 0.4" in diags[0].message
    # where it is, the bounds, and how to fix it: the nearest point inside
    assert "at (2, 0.5, 0.2)" in diags[0].message and "[0, 0.45, 0] .. [0.4, 0.66, 0.35]" in (
        diags[0].message)
    assert "(0.4, 0.5, 0.2)" in (diags[0].hint or "") and "mpc targets" in (diags[0].hint or "")


def test_a_stand_off_outside_the_workspace_says_what_it_is_computed_from() -> None:
    """Beyond the box and beyond the arm's reach (a point just outside the box that the arm
    reaches is accepted: tests/test_approach.py)."""
    far = {**BOX, "position": [0.2, 0.9, 0.05]}
    asm = make_asm([{"name": "near", "type": "move", "movement": "free", "distance": 0.15}],
                   objects=[far])
    _, diags = compile_asm(asm, "melfa")
    assert codes(diags) == ["MPC303"]
    assert "the target of state 'near'" in diags[0].message and "y 0.9 > 0.66" in diags[0].message
    assert "shorten `distance`" in (diags[0].hint or "") and "(0.2, 0.66, 0.2)" in (
        diags[0].hint or "")


def _edited(tmp_path: Path, name: str, edit: Any) -> str:
    """A user's edited copy of a shipped description: a name of its own, its model beside it."""
    data = description(name)
    data["name"] = f"{name}_edited"
    edit(data)
    shutil.copytree(data_dir("embodiments") / "models", tmp_path / "models", dirs_exist_ok=True)
    path = tmp_path / f"{name}_edited.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def test_missing_sensor_for_a_controller(tmp_path: Path) -> None:
    target = _edited(tmp_path, "uji", lambda d: d["sensors"].pop("wrist_ft"))
    bun, diags = compile_asm(make_asm([{"name": "g", "type": "grasp"}]), target)
    assert bun is None
    assert codes(diags) == ["MPC302"]
    assert "wrist force-torque" in diags[0].message and "grasp -> robust_grasp" in diags[0].message


def test_missing_sensor_for_an_event(tmp_path: Path) -> None:
    def no_encoders(d: dict[str, Any]) -> None:
        d["sensors"].pop("joint_encoders")

    target = _edited(tmp_path, "melfa", no_encoders)
    asm = make_asm([{"name": "m", "type": "move", "movement": "free"}], transitions=[
        {"origin": "m", "destination": "ko", "events": [{"type": "hardware_failure"}]}])
    bun, diags = compile_asm(asm, target)
    assert bun is None
    assert codes(diags) == ["MPC302"]
    assert "joint_limits" in diags[0].message


def test_unmapped_event(tmp_path: Path) -> None:
    target = _edited(tmp_path, "melfa", lambda d: d["events"].pop("grasp_lost"))
    asm = make_asm([{"name": "m", "type": "move", "movement": "free"}], transitions=[
        {"origin": "m", "destination": "ko", "events": [{"type": "grasp_lost"}]}])
    bun, diags = compile_asm(asm, target)
    assert bun is None and codes(diags) == ["MPC308"]


def test_unknown_target() -> None:
    asm = make_asm([{"name": "m", "type": "move", "movement": "free"}])
    bun, diags = compile_asm(asm, "pandaa")
    assert bun is None
    assert codes(diags) == ["MPC306"] and diags[0].hint == "did you mean 'panda'?"


def test_invalid_description_points_at_the_line() -> None:
    raw = (data_dir("embodiments") / "melfa.yaml").read_bytes()
    bad = raw.replace(b"implementation: grasp\n", b"implementation: grab\n", 1)
    embodiment, diags = parse_embodiment(bad, "melfa.yaml")
    assert embodiment is None
    assert codes(diags) == ["MPC307"]
    line = bad.decode().splitlines()[diags[0].span.line - 1]
    assert "grab" in line
    assert "controllers/grasp/implementation" in diags[0].message


def test_description_cross_references() -> None:
    broken = description("melfa")
    broken["primitives"]["grasp"]["controller"] = "gripper"
    broken["hand"]["fallbacks"]["hook"] = "spherical"
    _, diags = parse_embodiment(yaml.safe_dump(broken).encode(), "m.yaml")
    assert codes(diags) == ["MPC309", "MPC309"]  # embodiment-reference
    text = " ".join(d.message for d in diags)
    assert "'gripper'" in text and "'spherical'" in text


def test_finger_cross_references() -> None:
    broken = description("uji")
    broken["hand"]["fingers"]["F1"]["joints"][0] = "finger9_proximal_joint"
    broken["hand"]["fingers"]["F2"]["pad"] = "finger2_knuckle"
    broken["hand"]["spread"]["joint"] = "wrist_joint"
    broken["hand"]["opposition"][0]["sides"][0] = ["F4"]
    _, diags = parse_embodiment(yaml.safe_dump(broken).encode(), "u.yaml")
    assert codes(diags) == ["MPC309"] * 4  # embodiment-reference
    text = " ".join(d.message for d in diags)
    for name in ("finger9_proximal_joint", "finger2_knuckle", "wrist_joint", "'F4'"):
        assert name in text
    del broken["hand"]["fingers"]
    _, diags = parse_embodiment(yaml.safe_dump(broken).encode(), "u.yaml")
    assert codes(diags) == ["MPC307"] and "'fingers' is a required property" in diags[0].message


def test_unknown_keys_are_errors_with_a_hint() -> None:
    raw = (data_dir("embodiments") / "panda.yaml").read_bytes()
    bad = raw.replace(b"pad_friction: 1.5", b"pad_fricton: 1.5", 1)
    bad = bad.replace(b"joint_encoders: {}", b"joint_encoders: {rate: 100}", 1)
    embodiment, diags = parse_embodiment(bad, "panda.yaml")
    assert embodiment is None and codes(diags) == ["MPC307", "MPC307"]
    by_key = {d.message.split("'")[1]: d for d in diags}
    typo = by_key["pad_fricton"]
    assert typo.hint == "did you mean 'pad_friction'?"
    assert bad.decode().splitlines()[typo.span.line - 1][typo.span.col - 1:].startswith("pad_fricton")
    assert by_key["rate"].hint == "sensors/joint_encoders takes no keys"


def test_every_object_in_the_embodiment_schema_is_closed() -> None:
    schema = json.loads((data_dir("schemas") / "embodiment.schema.json").read_text())
    open_ = {"controller/properties/defaults", "primitive/oneOf/1/properties/defaults",
             "detector/properties/params"}  # checked per implementation (params_NAME) or open

    def walk(node: Any, path: str) -> list[str]:
        found = []
        if isinstance(node, dict):
            if node.get("type") == "object" and "additionalProperties" not in node:
                found.append(path)
            for k, v in node.items():
                found += walk(v, f"{path}/{k}".lstrip("/"))
        elif isinstance(node, list):
            for k, v in enumerate(node):
                found += walk(v, f"{path}/{k}")
        return found

    assert {p.removeprefix("$defs/") for p in walk(schema, "")} <= open_


def test_not_yaml() -> None:
    _, diags = parse_embodiment(b"name: [unclosed", "x.yaml")
    assert codes(diags) == ["MPC004"]  # the strict loader's yaml-syntax, as for every YAML file
    assert diags[0].span.file == "x.yaml" and diags[0].span.has_position  # where the parser stopped


# --- hooks, portability, determinism -----------------------------------------------------------


def test_uji_hook_chooses_grasp_and_preshape() -> None:
    can = {"name": "can", "shape": "cylinder", "size": [0.03, 0.1], "position": [0.2, 0.6, 0.05],
           "approach": [0, 0, -1]}
    top, _ = compile_asm(make_asm([{"name": "g", "type": "grasp"}], objects=[can]), "uji")
    assert top is not None
    assert fsm_state(top, "g")["controller"] == "robust_grasp"
    assert fsm_state(top, "g")["params"]["hand_shape"] == "cylindrical"
    side = {**can, "approach": [0, 1, 0]}
    bun, _ = compile_asm(make_asm([{"name": "g", "type": "grasp"}], objects=[side]), "uji")
    assert bun is not None
    assert fsm_state(bun, "g")["implementation"] == "naive_grasp"


def test_portability() -> None:
    asm = make_asm([{"name": "s", "type": "slide", "path": [{"position": [0.3, 0.5, 0.05]}]}])
    rows = {r["target"]: r for r in portability(asm)}
    assert not rows["melfa"]["compiles"] and rows["melfa"]["reasons"][0].startswith("MPC301")
    assert rows["uji"]["compiles"] and rows["panda"]["compiles"]
    assert "no" in portability_text(list(rows.values()))


def test_compile_is_deterministic(tmp_path: Path) -> None:
    task = data_dir("tasks") / "pick_and_place.xml"
    if not task.exists():
        pytest.skip("tasks/pick_and_place.xml not written yet")
    copy_dir = tmp_path / "elsewhere"
    copy_dir.mkdir()
    shutil.copy(task, copy_dir / task.name)
    texts = set()
    for path in (task, copy_dir / task.name, task):
        asm, _ = load(path)
        assert asm is not None
        bun, diags = compile_asm(asm, "uji")
        assert bun is not None, diags
        texts.add(bundle.dumps(bun))
    assert len(texts) == 1
    assert str(tmp_path) not in texts.pop()


def test_lower_returns_the_fsm_only() -> None:
    embodiment, _ = load_embodiment("panda")
    assert embodiment is not None
    fsm, diags = lower(make_asm([{"name": "m", "type": "move", "movement": "free"}]), embodiment)
    assert fsm is not None and not diags
    assert fsm["initial"] == "m"
    assert fsm_state(fsm, "done")["terminal"] == "success"


def test_default_environment_when_the_asm_names_no_object() -> None:
    bun, diags = compile_asm(make_asm([{"name": "a", "type": "move", "movement": "free"}],
                                      objects=[]), "uji")
    assert bun is not None, diags
    params = fsm_state(bun, "a")["params"]
    assert params["object"] == "target"
    assert params["waypoints"][0]["position"] == [0.2, 0.6, 0.17]
    assert "environment" not in bun["asm"] or not bun["asm"]["environment"].get("objects")


def test_check_rules_catches_a_broken_fsm() -> None:
    asm = make_asm([{"name": "m", "type": "move", "movement": "free"}])
    embodiment, _ = load_embodiment("melfa")
    assert embodiment is not None
    fsm, _ = lower(asm, embodiment)
    assert fsm is not None
    check_rules(asm, fsm)
    for broken in (
        {**fsm, "states": fsm["states"][:-1]},
        {**fsm, "transitions": fsm["transitions"][1:]},
        {**fsm, "transitions": [{**fsm["transitions"][0], "events": []},
                                *fsm["transitions"][1:]]},
    ):
        with pytest.raises(TranslationError):
            check_rules(asm, broken)


def test_a_grip_force_the_hand_cannot_press_is_a_compile_error() -> None:
    """The parallel grasp settles once its pads read within 15 % of grip_force, and the hand's
    motors saturate at hand.max_force: 40 N on the Panda (20 N) failed at run time after 5 s
    ("no stable grasp"); now MPC203 at the parameter, with the most the hand presses."""
    asm = make_asm([{"name": "g", "type": "grasp", "grip_force": 40.0}])
    panda, diags = compile_asm(asm, "panda")
    assert panda is None
    [d] = [d for d in diags if d.code.code == "MPC203"]
    assert "at most 20 N a finger (hand.max_force)" in d.message and "grip_force at most 20" in d.hint
    melfa, diags = compile_asm(asm, "melfa")  # 100 N
    assert melfa is not None and "MPC203" not in codes(diags)
    ok, _ = compile_asm(make_asm([{"name": "g", "type": "grasp", "grip_force": 20.0}]), "panda")
    assert ok is not None
    # uji's robust grasp squeezes at most hand.max_force (20 N) a fingertip too
    uji, diags = compile_asm(asm, "uji")
    [d] = [d for d in diags if d.code.code == "MPC203"]
    assert uji is None and "at most 20 N a finger" in d.message
    # the hint is worded for the hand: jaws on the Panda, the opposing fingertips on uji
    [p] = [d for d in compile_asm(asm, "panda")[1] if d.code.code == "MPC203"]
    assert "both jaws' pads" in p.hint
    assert "jaws" not in d.hint and "both pads" not in d.hint
    assert "opposing fingertips press (F3 against F1 and F2)" in d.hint
    ok, _ = compile_asm(make_asm([{"name": "g", "type": "grasp", "grip_force": 20.0}]), "uji")
    assert ok is not None


def test_portability_shows_warnings_as_warnings() -> None:
    """A target that compiles with a warning says so (a newcomer's side grasp of a 5 x 5 x 16 cm
    box showed "yes" on melfa and iiwa while `mpc compile` warned MPC503 and the run failed)."""
    tall = {**BOX, "size": [0.05, 0.05, 0.16], "position": [0.2, 0.6, 0.08], "approach": [0, 1, 0]}
    asm = make_asm([{"name": "a", "type": "move", "movement": "free", "hand_shape": "open",
                     "distance": 0.1}, {"name": "g", "type": "grasp"}], objects=[tall])
    rows = portability(asm, ["melfa"])
    assert rows[0]["compiles"] and rows[0]["warnings"] >= 1
    assert rows[0]["warning_reasons"][0].startswith("MPC503")
    line = portability_text(rows).splitlines()[2]
    assert "yes, 1 warning" in line and "warning MPC503" in line
    # the initial state, whose only other exit is a timeout to a failure state: certain failure
    assert "the run fails at t = 0" in rows[0]["warning_reasons"][0]


def test_an_unreachable_start_with_a_second_strategy_is_not_called_certain_failure() -> None:
    tall = {**BOX, "size": [0.05, 0.05, 0.16], "position": [0.2, 0.6, 0.08], "approach": [0, 1, 0]}
    states = [{"name": "a", "type": "move", "movement": "free", "hand_shape": "open",
               "distance": 0.1},
              {"name": "top", "type": "move", "movement": "free",
               "path": [{"position": [0.2, 0.6, 0.3]}]}]
    transitions = [{"origin": "a", "destination": "ok", "events": [{"type": "success"}]},
                   {"origin": "a", "destination": "top", "events": [{"type": "failure"}]},
                   {"origin": "top", "destination": "ok", "events": [{"type": "success"}]},
                   {"origin": "top", "destination": "ko",
                    "events": [{"type": "timeout", "duration": 5.0}]}]
    asm = make_asm(states, transitions, objects=[tall])
    (row,) = portability(asm, ["melfa"])
    assert row["warning_reasons"][0].startswith("MPC503")
    assert "fails at t = 0" not in row["warning_reasons"][0]


def test_portability_text_orders_errors_warnings_notes() -> None:
    row = {"target": "t", "compiles": True, "errors": 0, "warnings": 2, "notes": 1, "reasons": [],
           "warning_reasons": ["MPC503 a", "MPC505 b"]}
    text = portability_text([row, {**row, "target": "u", "compiles": False, "reasons": ["MPC301 c"]},
                             {**row, "target": "v", "warnings": 0, "warning_reasons": []}])
    t, u, v = text.splitlines()[2:]
    assert t.split() == ["t", "yes,", "2", "warnings", "warning", "MPC503", "a", "(+1", "more);",
                         "1", "note(s)"]
    assert u.split()[:4] == ["u", "no", "MPC301", "c;"]
    assert v.split() == ["v", "yes", "1", "note(s)"]


def test_targets_text_wraps_a_long_why_under_its_column() -> None:
    """user8's tilted can: `mpc targets --task` rows ran to 387 characters (the first MPC503);
    the text wraps `why` at report.WRAP columns, the rows (--format json) keep every word."""
    from mpc.lower.report import WRAP

    reason = "MPC503 " + " ".join(f"word{i}" for i in range(80))
    row = {"target": "t", "compiles": True, "errors": 0, "warnings": 1, "notes": 0, "reasons": [],
           "warning_reasons": [reason]}
    lines = portability_text([row, {**row, "target": "u"}]).splitlines()
    assert max(len(line) for line in lines) <= WRAP and len(lines) > 4
    column = lines[0].index("why")
    t_lines = lines[2:lines.index(next(x for x in lines[3:] if x.startswith("u")))]
    assert all(x[:column].strip() == "" for x in t_lines[1:])
    assert " ".join(x[column:] for x in t_lines) == "warning " + reason
    summary = {"name": "n", "loads": True, "maps": ["grasp"], "summary": reason}
    assert max(len(line) for line in targets_text([summary]).splitlines()) <= WRAP
