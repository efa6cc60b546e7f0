"""What a newcomer, reading only README.md and docs/, relied on and found unsaid: each claim the
README now makes is checked against the code, so the text cannot drift from what mpc does."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from support import compile_data

from mpc.asm import load
from mpc.check import validate_bytes
from mpc.lower import list_embodiments
from mpc.render.graph import MAX_TERMINAL_ORIGINS, build_graph
from mpc.resources import data_dir

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")
CLOSING = {"y": [0, 1, 0], "x": [1, 0, 0]}


def _lift(root: str = "<statemachine name=\"t\">", size: str = "0.03 0.12") -> bytes:
    return (f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- a comment before the root -->
{root}
  <environment><object name="can"><shape>cylinder</shape><size>{size}</size><mass>0.2</mass>
    <position>0.2 0.6 0.06</position><approach>0 0 -1</approach></object></environment>
  <!-- a comment between states -->
  <state name="g" type="grasp"><object>can</object></state>
  <state name="ok" type="success"/>
  <state name="ko" type="failure"/>
  <transition origin="g" destination="ok"><success/><grasp_stable/></transition>
  <transition origin="g" destination="ko"><timeout duration="5"/></transition>
</statemachine>
""").encode()


def _codes(raw: bytes) -> list[str]:
    _, diags = validate_bytes(raw, "t.xml")
    return [d.code.code for d in diags if d.level.value == "error"]


def test_xml_comments_and_cdata_are_read_as_the_readme_says() -> None:
    assert "CDATA" in README and "comments" in README
    assert _codes(_lift(size="<![CDATA[0.03 0.12]]>")) == []
    asm, _ = validate_bytes(_lift(size="<![CDATA[0.03 0.12]]>"), "t.xml")
    assert asm is not None and list(asm.environment.objects[0].data["size"]) == [0.03, 0.12]


def test_xml_namespaces_are_mpc011_as_the_readme_says() -> None:
    assert "xmlns" in README and "MPC011" in README
    assert _codes(_lift('<statemachine xmlns="urn:mpc:asm" name="t">')) == ["MPC011"]
    assert _codes(_lift('<statemachine xmlns:x="urn:x" name="t" x:author="me">')) == ["MPC011"]


@pytest.mark.parametrize("root", ['<statemachine xmlns="urn:mpc:asm" name="t">',
                                  '<a:statemachine xmlns:a="urn:mpc:asm" name="t">'])
def test_a_namespaced_root_is_pointed_at_with_what_to_delete(root: str) -> None:
    """user8's t06_ns.xml: MPC011 at 1:1 (the XML declaration), not at the root element."""
    end = root.split(maxsplit=1)[0].replace("<", "</").encode() + b">"
    raw = _lift(root).replace(b"</statemachine>", end)
    _, diags = validate_bytes(raw, "t.xml")
    (diag,) = [d for d in diags if d.code.code == "MPC011"]
    assert (diag.span.line, diag.span.col) == (3, 1)
    assert "urn:mpc:asm" in diag.message and "delete the xmlns attribute" in (diag.hint or "")


def _closing(robot: str) -> list[float]:
    desc = yaml.safe_load((data_dir("embodiments") / f"{robot}.yaml").read_text())
    return list(desc["hand"].get("closing_axis", [0, 1, 0]))


def test_the_closing_axes_the_readme_names_are_the_descriptions() -> None:
    """README, `path`: "tool y on the Melfa and the Panda, tool x on the iiwa and uji"."""
    said = re.search(r"\(tool (\w) on the (\w+) and the (\w+), tool (\w) on the (\w+) and (\w+)\)",
                     README)
    assert said is not None
    named = {said.group(2).lower(): said.group(1), said.group(3).lower(): said.group(1),
             said.group(5).lower(): said.group(4), said.group(6).lower(): said.group(4)}
    assert set(named) == set(list_embodiments())  # every shipped robot, each once
    for robot, axis in named.items():
        assert _closing(robot) == CLOSING[axis], robot


def _angle(q1: list[float], q2: list[float]) -> float:
    """Degrees between two orientations (quaternions x y z w)."""
    dot = abs(sum(a * b for a, b in zip(q1, q2, strict=True)))
    return math.degrees(2 * math.acos(min(1.0, dot)))


def test_one_waypoint_orientation_turns_the_held_box_by_the_robots_closing_axis() -> None:
    """README, `path`: `180 0 0` after a top grasp across a box's y: the Panda keeps its yaw
    (the grasp already had that tool orientation), the iiwa turns it 90 degrees."""
    box = {"name": "box", "shape": "box", "size": [0.08, 0.04, 0.06], "mass": 0.1,
           "position": [0.2, 0.62, 0.03], "approach": [0, 0, -1]}
    task = {"statemachine": {"name": "turn", "environment": {"objects": [box]}, "states": [
        {"name": "pre", "type": "move", "movement": "guarded", "hand_shape": "parallel_preshape",
         "object": "box"},
        {"name": "g", "type": "grasp", "object": "box"},
        {"name": "turn", "type": "transport", "movement": "free",
         "path": [{"position": [0.2, 0.5, 0.2], "orientation": [180, 0, 0]}]},
        {"name": "ok", "type": "success"}, {"name": "ko", "type": "failure"}], "transitions": [
        {"origin": "pre", "destination": "g", "events": ["success"]},
        {"origin": "pre", "destination": "ko", "events": [{"timeout": {"duration": 9}}]},
        {"origin": "g", "destination": "turn", "events": ["success", "grasp_stable"]},
        {"origin": "g", "destination": "ko", "events": [{"timeout": {"duration": 9}}]},
        {"origin": "turn", "destination": "ok", "events": ["success", "grasp_stable"]},
        {"origin": "turn", "destination": "ko", "events": [{"timeout": {"duration": 9}}]}]}}
    for robot in list_embodiments():
        b, _ = compile_data(task, robot, "turn.yaml")
        states = {s["name"]: s for s in b["fsm"]["states"]}
        grasp_q = states["pre"]["params"]["waypoints"][-1]["orientation"]
        turn_q = states["turn"]["params"]["waypoints"][-1]["orientation"]
        # across the box's y at the grasp: a tool-y closer keeps 180 0 0, a tool-x closer turns
        want = 0 if _closing(robot) == CLOSING["y"] else 90
        assert round(_angle(grasp_q, turn_q)) == want, robot
    assert "the Panda keeps its yaw, the iiwa turns it 90 degrees" in README


def test_a_shared_terminal_is_drawn_once_per_origin_as_the_readme_says() -> None:
    """README, `mpc render`: a terminal state entered from more than 3 states is drawn beside each."""
    assert f"entered from more than {MAX_TERMINAL_ORIGINS} states" in README
    asm, diags = load(str(ROOT / "tests" / "sim" / "tasks" / "bin.xml"))
    assert asm is not None, diags
    origins = {t.origin for t in asm.transitions if t.destination == "fail_end"}
    assert len(origins) > MAX_TERMINAL_ORIGINS
    graph = build_graph(asm.to_data())
    drawn = [n for n in graph.nodes if n.name == "fail_end"]
    assert len(drawn) == len(origins) and sum(not n.copy for n in drawn) == 1


def _yaml_task(state: dict[str, object], events: list[object], obj: dict[str, object] | None = None) -> bytes:
    env = {"objects": [obj]} if obj else {}
    return yaml.safe_dump({"statemachine": {"name": "t", "environment": env, "states": [
        state, {"name": "ok", "type": "success"}, {"name": "ko", "type": "failure"}],
        "transitions": [{"origin": state["name"], "destination": "ok", "events": ["success"]},
                        {"origin": state["name"], "destination": "ko", "events": events}]}},
        sort_keys=False).encode()


def _hint(raw: bytes, file: str, code: str) -> str:
    _, diags = validate_bytes(raw, file)
    (d,) = [d for d in diags if d.code.code == code]
    return d.hint or ""


def test_a_timeout_without_a_duration_is_told_in_the_files_own_syntax() -> None:
    """The YAML task was told to write `<timeout duration="5"/>`."""
    move = {"name": "m", "type": "move", "movement": "free", "path": [{"position": [0.2, 0.6, 0.2]}]}
    hint = _hint(_yaml_task(move, ["timeout"]), "t.yaml", "MPC203")
    assert "{timeout: {duration: 5}}" in hint and "<timeout" not in hint
    xml = _lift().replace(b'<timeout duration="5"/>', b"<timeout/>")
    assert '<timeout duration="5"/>' in _hint(xml, "t.xml", "MPC203")


def test_an_inverted_force_range_says_how_to_write_it() -> None:
    slide = {"name": "s", "type": "slide", "path": [{"position": [0.2, 0.5, 0.02]}],
             "force_range": [10, 5]}
    hint = _hint(_yaml_task(slide, [{"timeout": {"duration": 5}}]), "t.yaml", "MPC203")
    assert "force_range: [5, 10]" in hint and "newtons" in hint


def test_a_size_in_millimetres_is_one_error_per_value_not_also_a_sunk_object() -> None:
    """A 50 x 50 x 100 'mm' box was also told it starts 49950 mm below the table (MPC205)."""
    box = {"name": "box", "shape": "box", "size": [50, 50, 100], "mass": 0.15,
           "position": [0.2, 0.6, 0.05], "approach": [0, 0, -1]}
    move = {"name": "m", "type": "move", "movement": "free", "object": "box", "distance": 0.1}
    _, diags = validate_bytes(_yaml_task(move, [{"timeout": {"duration": 5}}], box), "t.yaml")
    codes = [d.code.code for d in diags]
    assert codes.count("MPC203") == 3 and "MPC205" not in codes


def test_a_model_mixing_package_and_relative_meshes_loads_from_another_folder(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """docs/ADD_A_ROBOT.md: "Mesh paths may be relative to the URDF or package://NAME/...". A
    composed iiwa + PR2 gripper (the arm's meshes as package://kuka_iiwa/..., the gripper's .stl
    copied beside the URDF) ran from the URDF's folder and was MPC804 from anywhere else: the
    cached rewrite (mpc.sim.world.models.loadable) keeps the relative mesh paths, which then
    point into the cache (pybullet also finds a mesh it loaded before by its name, so only a
    first load shows it: the load runs in a fresh process). The rewrite now makes every mesh
    path absolute."""
    import shutil

    import pybullet_data

    from mpc.sim.world.models import loadable

    data = Path(pybullet_data.getDataPath())
    model = tmp_path / "model"
    model.mkdir()
    shutil.copy(data / "l_finger_tip.stl", model)
    link = ('<link name="{0}"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" '
            'iyy="1e-4" iyz="0" izz="1e-4"/></inertial><visual><geometry><mesh filename="{1}"/>'
            '</geometry></visual><collision><geometry><mesh filename="{1}"/></geometry></collision>'
            '</link>')
    (model / "m.urdf").write_text(
        '<robot name="m">' + link.format("a", "package://kuka_iiwa/meshes/link_0.stl")
        + link.format("b", "l_finger_tip.stl")
        + '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>')
    # apart: pybullet also looks for a mesh in the URDF's parent folders (the cache is CACHE/mpc/)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    path = loadable("m.urdf", model)
    assert Path(path).parent != model  # rewritten into the cache (package:// into pybullet_data)
    assert 'filename="l_finger_tip.stl"' not in Path(path).read_text()
    # a fresh process: pybullet finds a mesh it loaded before by its name alone
    load = ("import sys, pybullet as pb; c = pb.connect(pb.DIRECT); "
            "pb.loadURDF(sys.argv[1], physicsClientId=c)")  # pb.error: a mesh is not found
    done = subprocess.run([sys.executable, "-c", load, path], capture_output=True, text=True,
                          timeout=60, check=False)
    assert done.returncode == 0, done.stdout[-600:] + done.stderr[-600:]


def _carry(z: float, movement: str = "guarded", wall: dict[str, object] | None = None,
           **extra: object) -> bytes:
    box = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.08], "mass": 0.12,
           "position": [0.3, 0.55, 0.04], "approach": [0, 0, -1]}
    wall = wall or {"name": "wall", "shape": "box", "size": [0.02, 0.3, 0.15],
                    "position": [0.2, 0.55, 0.075]}
    states = [{"name": "g", "type": "grasp", "object": "box"},
              {"name": "lift", "type": "transport", "movement": "guarded",
               "path": [{"position": [0.3, 0.55, z]}]},
              {"name": "over", "type": "transport", "movement": movement,
               "path": [{"position": [0.05, 0.55, z]}], **extra},
              {"name": "ok", "type": "success"}, {"name": "ko", "type": "failure"}]
    transitions = [{"origin": a, "destination": b, "events": ["success", "grasp_stable"]}
                   for a, b in (("g", "lift"), ("lift", "over"), ("over", "ok"))]
    transitions += [{"origin": a, "destination": "ko", "events": [{"timeout": {"duration": 9}}]}
                    for a in ("g", "lift", "over")]
    return yaml.safe_dump({"statemachine": {"name": "t", "environment": {
        "objects": [box], "obstacles": [wall]}, "states": states, "transitions": transitions}},
        sort_keys=False).encode()


def _mpc508(raw: bytes) -> list[tuple[int, str]]:
    _, diags = validate_bytes(raw, "t.yaml")
    return [(d.span.line, d.message) for d in diags if d.code.code == "MPC508"]


def test_a_straight_carry_through_a_wall_is_a_warning_at_its_waypoint() -> None:
    """A box carried at z = 0.12 across a 15 cm wall compiled without a word and stopped 17 cm
    short on the Panda ("waypoint 0 not reached ... blocked by contact")."""
    raw = _carry(0.12)
    ((line, message),) = _mpc508(raw)
    assert "'over'" in message and "'wall'" in message and "z = 0.15" in message
    lines = raw.decode().splitlines()
    assert "position" in lines[line - 1] and "0.05" in lines[line]  # the blocked waypoint
    assert _mpc508(_carry(0.3)) == []                          # over the wall
    assert _mpc508(_carry(0.12, force_threshold=5)) == []      # a force stop is meant
    assert _mpc508(_carry(0.12, movement="free")) == []        # joint space: not this line
    post = {"name": "post", "shape": "cylinder", "size": [0.02, 0.2], "position": [0.2, 0.56, 0.1]}
    assert len(_mpc508(_carry(0.12, wall=post))) == 1
    turned = {"name": "wall", "shape": "box", "size": [0.02, 0.3, 0.15],
              "position": [0.2, 0.8, 0.075], "orientation": [0, 0, 90]}  # along x, beside the path
    assert _mpc508(_carry(0.12, wall=turned)) == []


def test_no_shipped_task_warns_of_a_path_through_an_obstacle() -> None:
    files = sorted((ROOT / "tasks").glob("*.*")) + sorted((ROOT / "tests" / "sim" / "tasks").glob("*.*"))
    for f in files:
        _, diags = validate_bytes(f.read_bytes(), str(f))
        assert [d for d in diags if d.code.code == "MPC508"] == [], f.name
    assert "MPC508" in README
