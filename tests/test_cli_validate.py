"""`mpc validate` as a user runs it: exit codes, text and JSON output, --strict."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from mpc.cli import cli, main

ROOT = Path(__file__).resolve().parent.parent
TASKS = sorted(str(p) for p in (ROOT / "tasks").iterdir() if p.suffix in (".xml", ".yaml"))
BAD = str(ROOT / "tests" / "golden" / "validate" / "graph_errors.xml")
FIG2 = str(ROOT / "tasks" / "grasp_and_lift.xml")


def run(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(cli, list(args))
    code = result.exit_code
    return code, result.output


def test_every_bundled_task_validates() -> None:
    code, out = run("validate", *TASKS)
    assert code == 0, out
    assert "error[" not in out
    assert out.count(": ok (") == len(TASKS)


def test_errors_exit_1_with_rustc_style_output() -> None:
    code, out = run("validate", BAD)
    assert code == 1
    assert "graph_errors.xml:6:25: error[MPC101] unknown state type 'grab'" in out
    assert " = help: did you mean 'grasp'?" in out
    assert '6 |   <state name="grab_it" type="grab">' in out


def test_json_output_lists_every_diagnostic() -> None:
    code, out = run("validate", "--format", "json", BAD, FIG2)
    assert code == 1
    items = json.loads(out)
    assert {"file", "line", "column", "severity", "code", "message"} <= set(items[0])
    codes = {i["code"] for i in items}
    assert {"MPC101", "MPC103", "MPC104", "MPC105", "MPC108", "MPC109", "MPC110"} <= codes
    assert any(i["file"] == FIG2 and i["severity"] == "warning" for i in items)


def test_diagnostics_are_sorted_by_position() -> None:
    items = json.loads(run("validate", "--format", "json", BAD)[1])
    keys = [(i["line"], i["column"]) for i in items]
    assert keys == sorted(keys)


def test_strict_turns_warnings_into_errors() -> None:
    assert run("validate", FIG2)[0] == 0
    code, out = run("validate", "--strict", FIG2)
    assert code == 1
    assert "error[MPC501]" in out


def test_usage_errors_exit_2(tmp_path: Path) -> None:
    assert main(["validate", str(tmp_path / "missing.xml")]) == 1  # an input error: MPC007
    assert main(["validate", "--format", "csv", FIG2]) == 2
    assert main(["validate"]) == 2
    assert main(["frobnicate"]) == 2


def test_main_returns_1_for_invalid_input() -> None:
    assert main(["validate", BAD]) == 1
    assert main(["validate", FIG2]) == 0


def _one_object(obj: str) -> str:
    return (f'<statemachine><environment><object name="o">{obj}<position>0.2 0.6 0.03</position>'
            '</object></environment><state name="g" type="grasp"/><state name="s" type="success"/>'
            '<transition origin="g" destination="s"><success/></transition>'
            '<transition origin="g" destination="s"><timeout duration="5"/></transition>'
            '</statemachine>')


def test_a_mesh_needs_no_size_and_a_cylinder_without_one_is_named(tmp_path: Path) -> None:
    """A mesh's URDF gives its geometry (the README lists no size for it): a duck without
    `size` validates, in XML and YAML. A cylinder without one is MPC010 naming the object and the
    form its shape takes (it said "environment is missing 'size'")."""
    duck = tmp_path / "duck.xml"
    duck.write_text(_one_object("<shape>mesh</shape><mesh>duck_vhacd.urdf</mesh><scale>0.6</scale>"))
    assert run("validate", str(duck)) == (0, f"{duck}: ok (no problems)\n")
    yml = tmp_path / "duck.yaml"
    yml.write_text("statemachine:\n  environment:\n    objects:\n"
                   "      - {name: o, shape: mesh, mesh: duck_vhacd.urdf, position: [0.2, 0.6, 0.03]}\n"
                   "  states: [{name: g, type: grasp}, {name: s, type: success}]\n"
                   "  transitions: [{origin: g, destination: s, events: [success]},\n"
                   "                {origin: g, destination: s, events: [{timeout: {duration: 5}}]}]\n")
    assert run("validate", str(yml))[0] == 0
    cylinder = tmp_path / "cylinder.xml"
    cylinder.write_text(_one_object("<shape>cylinder</shape>"))
    code, out = run("validate", "--format", "json", str(cylinder))
    [d] = json.loads(out)
    assert (code, d["code"], d["line"]) == (1, "MPC010", 1)
    assert d["message"] == "object 'o' of shape 'cylinder' is missing 'size'"
    assert d["hint"] == "add size: radius height (m)"
