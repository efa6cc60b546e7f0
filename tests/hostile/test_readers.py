"""Every reader bounded and strict (issue 10), by input surface: each hostile input gets a coded
diagnostic and the documented exit code, never an internal error or a traceback."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from mpc.resources import data_dir

ROOT = Path(__file__).resolve().parents[2]
TASKS = data_dir("tasks")
ALIAS_BOMB = b"a: &a [x, x, x, x, x, x, x, x, x]\n" + b"".join(
    b"%c: &%c [%s]\n" % (98 + i, 98 + i, b",".join([b"*%c" % (97 + i)] * 9)) for i in range(9))
SCENE_OBJECT = b"{name: box, shape: box, size: [0.05, 0.05, 0.1], mass: 0.15, position: [0.2, 0.6, 0.05]"


def mpc(*args: str, shell: str | None = None, timeout: float = 120) -> tuple[int, str]:
    """Run `python -m mpc ARGS` (or a bash line using $MPC) in a child; exit code and all output."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPC": f"{sys.executable} -m mpc"}
    cmd = ["bash", "-c", shell] if shell else [sys.executable, "-m", "mpc", *args]
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout, check=False)
    return done.returncode, done.stdout + done.stderr


def refused(result: tuple[int, str], code: str, exit_code: int = 1) -> str:
    status, output = result
    assert "Traceback" not in output and "internal error" not in output, output
    assert f"[{code}]" in output, output
    assert status == exit_code, output
    return output


@pytest.fixture(scope="module")
def bundle(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("bundle") / "b.json"
    status, output = mpc("compile", str(TASKS / "grasp_and_lift.xml"), "-t", "melfa", "-o", str(out))
    assert status == 0, output
    return out


def bundle_text(bundle: Path, edit: str, to: str) -> str:
    text = bundle.read_text(encoding="utf-8")
    assert edit in text
    return text.replace(edit, to, 1)


# --- scene files (mpc run --scene): exit 2, bad input ------------------------------------------
def test_dev_zero_as_a_scene(bundle: Path) -> None:
    refused(mpc("run", str(bundle), "--scene", "/dev/zero", timeout=30), "MPC001", 2)


@pytest.mark.parametrize(
    ("body", "code"),
    [
        (ALIAS_BOMB, "MPC005"),
        (b"objects: !!python/object/apply:os.system [echo hi]\n", "MPC005"),
        (b"objects: []\nobjects: []\n", "MPC008"),
        (b"noise: " + b"[" * 100_000 + b"]" * 100_000 + b"\n", "MPC009"),
        (b"objects: [" + SCENE_OBJECT + b", friction: .nan}]\n", "MPC012"),
        (b"objects: [" + SCENE_OBJECT + b", friction: .inf}]\n", "MPC012"),
        (b"camera: {width: " + b"9" * 10_000 + b"}\n", "MPC012"),
        (b"name: \xff\xfe\n", "MPC002"),
    ],
    ids=["alias-bomb", "tag", "duplicate-key", "depth-bomb", "nan", "inf", "huge-int", "utf8"],
)
def test_hostile_scene(bundle: Path, tmp_path: Path, body: bytes, code: str) -> None:
    scene = tmp_path / "scene.yaml"
    scene.write_bytes(body)
    output = refused(mpc("run", str(bundle), "--scene", str(scene)), code, 2)
    assert "outcome" not in output
    if body is ALIAS_BOMB:
        assert len(output) < 2000  # its message once ran to 6.5 MB


# --- embodiment descriptions (--target FILE.yaml) ----------------------------------------------
@pytest.mark.parametrize(
    ("edit", "code"),
    [
        (lambda t: ALIAS_BOMB + t, "MPC005"),
        (lambda t: t + b"\nsummary: again\n", "MPC008"),
        (lambda t: t.replace(b"\nworkspace:", b"\nbad: !!binary aGk=\nworkspace:", 1), "MPC005"),
        (lambda t: t + b"\nx: " + b"9" * 10_000 + b"\n", "MPC012"),
        (lambda t: t + b"\n# \xff\n", "MPC002"),
    ],
    ids=["alias-bomb", "duplicate-key", "tag", "huge-int", "utf8"],
)
def test_hostile_embodiment(tmp_path: Path, edit: object, code: str) -> None:
    description = tmp_path / "robot.yaml"
    description.write_bytes(edit((data_dir("embodiments") / "melfa.yaml").read_bytes()))  # type: ignore[operator]
    output = refused(mpc("compile", str(TASKS / "grasp_and_lift.xml"), "-t", str(description),
                         "-o", str(tmp_path / "b.json")), code)
    assert "robot.yaml:" in output


# --- ASM files (YAML and XML) ------------------------------------------------------------------
YAML_ASM = (b"statemachine:\n  states:\n    - {name: go, type: move, movement: free}\n"
            b"    - {name: end, type: success}\n"
            b"  transitions:\n    - {origin: go, destination: end, events: [success]}\n")


@pytest.mark.parametrize(
    ("body", "code", "line"),
    [
        (YAML_ASM.replace(b"movement: free}", b"movement: free, movement: [a, b]}"), "MPC008", 3),
        (YAML_ASM.replace(b"movement: free}", b"movement: free, movement: {a: b}}"), "MPC008", 3),
        (YAML_ASM + b"  ? [a, b]\n  : x\n", "MPC014", 7),
        (YAML_ASM.replace(b"{name: go,", b'{name: "go\\n",'), "MPC203", 3),
    ],
    ids=["duplicate-list-value", "duplicate-map-value", "list-as-key", "trailing-newline-name"],
)
def test_hostile_yaml_asm(tmp_path: Path, body: bytes, code: str, line: int) -> None:
    task = tmp_path / "t.yaml"
    task.write_bytes(body)
    output = refused(mpc("validate", str(task)), code)
    assert f"t.yaml:{line}:" in output


def test_go_and_go_newline_are_not_two_states(tmp_path: Path) -> None:
    task = tmp_path / "t.yaml"
    twin = b'    - {name: "go\\n", type: move, movement: free}\n'
    task.write_bytes(YAML_ASM.replace(b"  states:\n", b"  states:\n" + twin))
    refused(mpc("validate", str(task)), "MPC203")


XML_ASM = """<statemachine name="t">
  <!-- an old draft: <state name="draft" type="move"><movement>free</movement></state> -->
  <state name="go" type="move"><movement>free</movement><distance>{distance}</distance></state>
  <state name="end" type="success"/>
  <transition origin="go" destination="end"><success/></transition>
  <transition origin="go" destination="nowhere"><timeout duration="5"/></transition>
</statemachine>
"""


@pytest.mark.parametrize("distance", ["0_3", "\uff10.\uff11"], ids=["underscore", "full-width"])
def test_xml_numbers_the_xsd_refuses(tmp_path: Path, distance: str) -> None:
    task = tmp_path / "t.xml"
    task.write_text(XML_ASM.format(distance=distance), encoding="utf-8")
    assert "t.xml:3:" in refused(mpc("validate", str(task)), "MPC203")


def test_a_comment_holding_a_state_does_not_shift_later_positions(tmp_path: Path) -> None:
    task = tmp_path / "t.xml"
    task.write_text(XML_ASM.format(distance="0.1"), encoding="utf-8")
    output = refused(mpc("validate", str(task)), "MPC105")
    assert re.search(r"t\.xml:6:\d+: error\[MPC105\]", output), output


def test_utf7_declaration_cannot_smuggle_a_doctype(tmp_path: Path) -> None:
    task = tmp_path / "t.xml"
    task.write_bytes(b'<?xml version="1.0" encoding="UTF-7"?>\n+ADw-!DOCTYPE s +AFs-+ADw-!ENTITY e '
                     b'SYSTEM "file:///etc/passwd"+AD4-+AF0-+AD4-\n<statemachine>+ACY-e+ADs-</statemachine>\n')
    output = refused(mpc("validate", str(task)), "MPC002")
    assert "root:" not in output


# --- bundles and tasks given to mpc run / mpc render -------------------------------------------
def test_flow_style_yaml_asm_is_not_a_bundle(tmp_path: Path) -> None:
    task = tmp_path / "flow.yaml"
    task.write_text("{statemachine: {states: [{name: go, type: move, movement: free}, {name: end, "
                    "type: success}], transitions: [{origin: go, destination: end, events: [success]}]}}\n")
    status, output = mpc("render", str(task), "-o", str(tmp_path / "f.dot"))
    assert status == 0 and "MPC601" not in output, output
    status, output = mpc("run", str(task), "-t", "melfa", "--max-time", "1")
    assert status in (0, 1) and "MPC601" not in output and "outcome:" in output, output


def test_a_bundle_through_a_pipe_is_read_once(bundle: Path, tmp_path: Path) -> None:
    dot = tmp_path / "x.dot"
    status, output = mpc(shell=f'$MPC render <(cat "{bundle}") -o "{dot}"')
    assert status == 0 and dot.read_text().startswith("digraph"), output
    status, output = mpc(shell=f'$MPC run <(cat "{bundle}") --max-time 1')
    assert status in (0, 1) and "outcome:" in output and "error" not in output, output


@pytest.mark.parametrize(
    ("edit", "to", "code"),
    [
        ('"format": "mpc-bundle"', '"format": "mpc-bundle", "format": "mpc-bundle"', "MPC008"),
        ('"format": "mpc-bundle"', '"format": "mpc-bundle", "x": ' + "9" * 10_000, "MPC012"),
        ('"format": "mpc-bundle"', '"format": "mpc-bundle", "x": NaN', "MPC012"),
        ('"format": "mpc-bundle"', '"format": "mpc-bundle", "x": ' + "[" * 100_000 + "]" * 100_000, "MPC009"),
        ('"format": "mpc-bundle"', '"format": "mpc-bundle",', "MPC013"),
    ],
    ids=["duplicate-key", "huge-int", "nan", "depth-bomb", "syntax"],
)
def test_hostile_bundle(bundle: Path, tmp_path: Path, edit: str, to: str, code: str) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(bundle_text(bundle, edit, to), encoding="utf-8")
    refused(mpc("run", str(bad)), code, 2)
    refused(mpc("render", str(bad), "-o", str(tmp_path / "x.dot")), code)


def test_bundle_with_bad_utf8(tmp_path: Path, bundle: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_bytes(bundle.read_bytes().replace(b'"format"', b'"\xff"', 1))
    refused(mpc("run", str(bad)), "MPC002", 2)


def test_dev_zero_as_the_task(tmp_path: Path) -> None:
    refused(mpc("run", "/dev/zero", timeout=30), "MPC001", 2)


# --- traces (mpc render --trace) ---------------------------------------------------------------
def test_dev_zero_as_a_trace(bundle: Path, tmp_path: Path) -> None:
    refused(mpc("render", str(bundle), "--trace", "/dev/zero", "-o", str(tmp_path / "x.dot"), timeout=30),
            "MPC001")


@pytest.mark.parametrize(
    ("text", "code"),
    [
        ('{"visited": [], "visited": []}', "MPC008"),
        ('{"visited": [], "sim_time_s": NaN}', "MPC012"),
        ('{"visited": ' + "[" * 100_000 + "]" * 100_000 + "}", "MPC009"),
        ('{"visited": [], "seed": ' + "9" * 10_000 + "}", "MPC012"),
        ('{"visited": [', "MPC013"),
        ("[1, 2]", "MPC902"),  # bad-trace
    ],
    ids=["duplicate-key", "nan", "depth-bomb", "huge-int", "syntax", "not-a-trace"],
)
def test_hostile_trace(bundle: Path, tmp_path: Path, text: str, code: str) -> None:
    trace = tmp_path / "run.json"
    trace.write_text(text, encoding="utf-8")
    refused(mpc("render", str(bundle), "--trace", str(trace), "-o", str(tmp_path / "x.dot")), code)


# --- campaign files ----------------------------------------------------------------------------
def test_a_bad_results_line_is_a_coded_diagnostic(tmp_path: Path) -> None:
    from mpc.diagnostics import DiagnosticError
    from mpc.experiment.campaign import read_results

    good = json.dumps({"key": "a", "trial": {"key": "a"}, "result": {}})  # a record: MPC952
    (tmp_path / "results.jsonl").write_text(f'{good}\n{{"key": "b", "key": "c", "result": {{}}}}\n'
                                            '{"key": "torn')
    with pytest.raises(DiagnosticError) as info:
        read_results(tmp_path)
    d = info.value.diagnostics[0]
    assert (d.code.code, d.span.line) == ("MPC008", 2)
    (tmp_path / "results.jsonl").write_text(f'{good}\n{{"key": "torn')
    assert list(read_results(tmp_path)) == ["a"]  # a torn last line is skipped, as before
