"""The commands after validate, as a user runs them: outputs, files and exit codes."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from mpc.cli import cli, main
from mpc.experiment.cross import cross_robots
from mpc.lower import list_embodiments

ROOT = Path(__file__).resolve().parent.parent
TASKS = ROOT / "tasks"
FIG2 = str(TASKS / "grasp_and_lift.xml")
BAD = str(ROOT / "tests" / "golden" / "validate" / "graph_errors.xml")


def run(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(cli, list(args))
    return result.exit_code, result.output


def test_compile_writes_a_deterministic_bundle(tmp_path: Path) -> None:
    out = tmp_path / "b.json"
    code, text = run("compile", FIG2, "--target", "melfa", "-o", str(out))
    assert code == 0, text
    assert f"wrote {out} (melfa: 6 states, 5 transitions)" in text
    assert "note[MPC305]" in text  # pinch_grasp -> parallel on melfa
    first = out.read_bytes()
    assert run("compile", FIG2, "--target", "melfa", "-o", str(out))[0] == 0
    assert out.read_bytes() == first


def test_compile_default_output_name(tmp_path: Path) -> None:
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        assert run("compile", FIG2, "-t", "uji")[0] == 0
    finally:
        os.chdir(cwd)
    assert (tmp_path / "grasp_and_lift.uji.bundle.json").exists()


def test_a_failed_compile_leaves_the_previous_bundle_untouched(tmp_path: Path) -> None:
    out = tmp_path / "slide.bundle.json"
    out.write_text("previous\n")
    code, text = run("compile", str(TASKS / "slide.yaml"), "--target", "melfa", "-o", str(out))
    assert code == 1
    assert "error[MPC301]" in text and "melfa maps grasp, move, push, transport, place, release" in text
    assert out.read_text() == "previous\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["slide.bundle.json"]


def test_compile_json_diagnostics_and_usage_errors(tmp_path: Path) -> None:
    code, text = run("compile", BAD, "-t", "melfa", "--format", "json", "-o", str(tmp_path / "x.json"))
    assert code == 1
    assert {d["code"] for d in json.loads(text)} >= {"MPC101", "MPC110"}
    assert not (tmp_path / "x.json").exists()
    assert main(["compile", FIG2]) == 2  # --target is required
    assert main(["compile", FIG2, "--target", "robbie"]) == 1  # unknown target: a diagnostic


def test_targets_and_portability_matrix() -> None:
    code, text = run("targets")
    assert code == 0 and all(name in text for name in list_embodiments())
    code, text = run("targets", "--task", str(TASKS / "slide.yaml"), "--format", "json")
    rows = {r["target"]: r for r in json.loads(text)}
    assert not rows["melfa"]["compiles"] and rows["uji"]["compiles"]


def test_explain_prints_the_mapping_table() -> None:
    code, text = run("explain", "--target", "uji")
    assert code == 0
    assert "robust_grasp" in text and "wrist_ft" in text
    assert run("explain", "--target", "robbie")[0] == 1


def test_render_asm_and_bundle(tmp_path: Path) -> None:
    assert run("render", FIG2, "-o", str(tmp_path / "a.dot"))[0] == 0
    assert "approach" in (tmp_path / "a.dot").read_text()
    assert run("render", FIG2, "-o", str(tmp_path / "a.mmd"))[0] == 0
    bundle = tmp_path / "b.json"
    run("compile", FIG2, "-t", "panda", "-o", str(bundle))
    assert run("render", str(bundle), "-o", str(tmp_path / "b.dot"))[0] == 0
    assert "panda" in (tmp_path / "b.dot").read_text()
    code, text = run("render", BAD, "-o", str(tmp_path / "bad.dot"))
    assert code == 1 and "error[MPC101]" in text and not (tmp_path / "bad.dot").exists()
    assert run("render", FIG2, "-o", str(tmp_path / "a.txt"))[0] == 1


def test_render_without_dot_fails_binary_formats_only(tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: None)
    code, text = run("render", FIG2, "-o", str(tmp_path / "a.svg"))
    assert code == 1
    assert "graphviz" in text
    assert not (tmp_path / "a.svg").exists()
    assert run("render", FIG2, "-o", str(tmp_path / "a.dot"))[0] == 0


def test_run_prints_states_and_writes_the_trace(tmp_path: Path) -> None:
    trace = tmp_path / "t.json"
    code, text = run("run", FIG2, "--target", "melfa", "--trace", str(trace))
    assert code == 0, text
    assert "success_end" in text and "outcome: success" in text
    data = json.loads(trace.read_text())
    assert data["visited"][0] == "approach" and data["final_state"] == "success_end"


def test_run_exit_codes(tmp_path: Path) -> None:
    assert main(["run", FIG2]) == 2  # an ASM needs --target
    code, _ = run("run", str(TASKS / "pick_and_place.xml"), "-t", "panda",
                  "--inject", "hardware_failure@grasp_object")
    assert code == 1
    tampered = tmp_path / "b.json"
    run("compile", FIG2, "-t", "melfa", "-o", str(tampered))
    tampered.write_text(tampered.read_text().replace('"approach"', '"approach2"', 1))
    assert main(["run", str(tampered)]) == 2  # bad input
    bad_scene = tmp_path / "scene.yaml"
    bad_scene.write_text("objects:\n  - {name: a, shape: cube}\n")
    assert main(["run", FIG2, "-t", "melfa", "--scene", str(bad_scene)]) == 2
    assert main(["run", BAD, "-t", "melfa"]) == 2


def test_run_json_keeps_stdout_for_the_trace(tmp_path: Path) -> None:
    """In a real process: pybullet's import banner must not reach stdout."""
    bundle = tmp_path / "b.json"
    run("compile", FIG2, "-t", "melfa", "-o", str(bundle))
    out = subprocess.run([sys.executable, "-m", "mpc", "run", str(bundle), "--format", "json"],
                         capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["outcome"] == "success"


def test_experiment_cross_embodiment(tmp_path: Path) -> None:
    code, text = run("experiment", "cross-embodiment", "--out", str(tmp_path), "--workers", "2")
    assert code == 0, text
    assert "| melfa |" in text and "| uji |" in text
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert set(summary["table"]) == set(cross_robots()) == set(list_embodiments())
    assert len(list((tmp_path / "traces").glob("*.json"))) == 2 * len(cross_robots())
