"""Malformed ASMs (hostile8's harness): every syntax or structure error is at a line and column
with a code and a hint, including the errors lxml keeps only in its error log."""

from __future__ import annotations

from pathlib import Path

import pytest

from mpc.check import validate_bytes
from mpc.diagnostics import Diagnostic
from mpc.resources import data_dir

TASK_XML = (data_dir("tasks") / "grasp_and_lift.xml").read_bytes()


def _errors(raw: bytes, file: str) -> list[Diagnostic]:
    _, diags = validate_bytes(raw, file)
    errors = [d for d in diags if d.level.value == "error"]
    assert errors, diags
    return errors


@pytest.mark.parametrize(("raw", "code", "line", "words"), [
    (b"", "MPC003", 1, "empty"),
    (b"   \n\n", "MPC003", 1, "empty"),
    (b'<statemachine>\n  <state name="&nbsp;" type="move"/>\n</statemachine>\n', "MPC003", 2, "nbsp"),
    (TASK_XML[: len(TASK_XML) // 2], "MPC003", None, ""),
    (b"<statemachine><state", "MPC003", 1, "state"),
    (TASK_XML + TASK_XML, "MPC003", 43, "Extra content"),
    (b'<statemachine xmlns="urn:x"/>\n', "MPC011", 1, "root element"),
])
def test_a_malformed_xml_task_is_placed_and_has_a_hint(raw: bytes, code: str, line: int | None,
                                                       words: str) -> None:
    first = _errors(raw, "t.xml")[0]
    assert first.code.code == code, first
    assert first.span.line >= 1 and first.span.col >= 1, first
    if line is not None:
        assert first.span.line == line, first
    assert words in first.message, first
    assert first.hint, first


@pytest.mark.parametrize(("raw", "code"), [
    (b"", "MPC004"),
    (b"statemachine: 3\n", "MPC011"),
    (b"statemachine: {states: []}\nextra: 1\n", "MPC011"),
    (b"statemachine:\n  states:\n    - {name: a}\n", "MPC010"),  # missing 'type': had no hint
    (b"statemachine:\n  states:\n    - {name: [a], type: move}\n", "MPC010"),
])
def test_a_malformed_yaml_task_is_placed_and_has_a_hint(raw: bytes, code: str) -> None:
    errors = _errors(raw, "t.yaml")
    found = [d for d in errors if d.code.code == code]
    assert found, errors
    assert all(d.hint and d.span.line >= 1 for d in found), found


@pytest.mark.parametrize(("raw", "code"), [(bytes(range(256)), "MPC002"), (b"[1, 2]\n", "MPC011"),
                                           (b"", "MPC006")])
def test_mpc_run_of_garbage_reports_its_errors_not_that_it_is_an_asm(
        raw: bytes, code: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from mpc.cli import main

    path = tmp_path / "g.json"
    path.write_bytes(raw)
    assert main(["run", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"[{code}]" in err and "MPC805" not in err, err  # was MPC805 "this is an ASM"


@pytest.mark.parametrize("options", [["--seed", "-1"], ["--max-time", "nan"], ["--inject", "grasp_lost@a+x"],
                                     ["--inject", "grasp_lost@a+-1"]])
def test_a_bad_run_option_has_a_hint(options: list[str], tmp_path: Path,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    from mpc.cli import main

    bundle = tmp_path / "b.json"
    task = str(data_dir("tasks") / "grasp_and_lift.xml")
    assert main(["compile", task, "-t", "panda", "-o", str(bundle)]) == 0
    capsys.readouterr()
    assert main(["run", str(bundle), *options]) == 2
    err = capsys.readouterr().err
    assert "error[MPC8" in err and "help:" in err, err
