"""Every input file a command reads (task, bundle, embodiment description, scene, object set,
trace, URDF) that is missing, a directory or unreadable is one diagnostic: MPC007 at its path,
an error in the input (exit 1; `mpc run`'s bad input is exit 2), in text, JSON and SARIF, and
nothing is done (no output written)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from mpc.cli import main

ROOT = Path(__file__).resolve().parents[1]
TASK = str(ROOT / "tasks" / "pick_and_place.xml")

# (argv with {missing} where the missing input goes, the exit code)
COMMANDS = [
    (["validate", "{missing}"], 1),
    (["compile", "{missing}", "-t", "panda", "-o", "{out}"], 1),
    (["compile", TASK, "-t", "{missing}", "-o", "{out}"], 1),
    (["targets", "--task", "{missing}"], 1),
    (["explain", "-t", "{missing}"], 1),
    (["render", "{missing}", "-o", "{out}.dot"], 1),
    (["render", TASK, "--trace", "{missing}", "-o", "{out}.dot"], 1),
    (["run", "{missing}"], 2),
    (["run", TASK, "-t", "panda", "--scene", "{missing}"], 2),
    (["run", TASK, "-t", "{missing}"], 2),
    (["embodiment", "check", "{missing}"], 1),
    (["embodiment", "init", "{missing}", "--name", "x", "-o", "{out}"], 1),
    (["experiment", "grasp", "--objects", "{missing}", "--out", "{out}"], 1),
]


def _argv(argv: list[str], missing: Path, out: Path) -> list[str]:
    return [a.format(missing=missing, out=out) for a in argv]


@pytest.mark.parametrize(("argv", "status"), COMMANDS, ids=[" ".join(a[:2]) for a, _ in COMMANDS])
@pytest.mark.parametrize("kind", ["missing", "directory"])
def test_a_missing_input_is_mpc007(argv: list[str], status: int, kind: str, tmp_path: Path,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "nowhere.yaml"
    if kind == "directory":
        missing.mkdir()
    out = tmp_path / "out"
    assert main([*_argv(argv, missing, out), "--format", "json"]) == status
    printed = json.loads(capsys.readouterr().out)
    diags = printed if isinstance(printed, list) else printed["diagnostics"]
    assert [(d["code"], d["file"], d["line"]) for d in diags] == [("MPC007", str(missing), None)]
    assert ("does not exist" if kind == "missing" else "is a directory") in diags[0]["message"]
    assert diags[0]["hint"]
    assert not any(p.name.startswith("out") for p in tmp_path.iterdir())  # nothing written


def test_text_and_sarif_name_the_path(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "t.xml"
    assert main(["compile", str(missing), "-t", "panda"]) == 1
    text = capsys.readouterr().out
    assert text.startswith(f"{missing}: error[MPC007] the task file '{missing}' does not exist")
    assert "= help: check the path" in text
    assert main(["validate", str(missing), "--format", "sarif"]) == 1
    results = json.loads(capsys.readouterr().out)["runs"][0]["results"]
    assert [r["ruleId"] for r in results] == ["MPC007"]
    assert results[0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"].endswith("t.xml")


def test_validate_reports_a_missing_file_and_checks_the_others(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(tmp_path / "a.xml"), TASK, "--format", "json"]) == 1
    diags = json.loads(capsys.readouterr().out)
    assert diags[0]["code"] == "MPC007" and all(d["code"] != "MPC007" for d in diags[1:])
    assert main(["validate", TASK]) == 0  # the same file alone is valid


def test_a_bare_unknown_target_name_stays_mpc306(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compile", TASK, "-t", "pandaa", "--format", "json"]) == 1
    diags = json.loads(capsys.readouterr().out)
    assert [d["code"] for d in diags] == ["MPC306"] and "panda" in diags[0]["hint"]


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads a file without read permission")
def test_an_unreadable_input_is_mpc007(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    task = tmp_path / "t.xml"
    task.write_bytes(Path(TASK).read_bytes())
    task.chmod(0)
    assert main(["validate", str(task), "--format", "json"]) == 1
    diags = json.loads(capsys.readouterr().out)
    assert [d["code"] for d in diags] == ["MPC007"] and "permission" in diags[0]["message"]
