"""Outputs (issue 10): files replaced atomically, links followed, devices and pipes written
through, and every output path that cannot be written refused with a code before any work."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

import pytest

from mpc import fileio
from mpc.cli import main
from mpc.diagnostics import DiagnosticError
from mpc.fileio import check_output, check_output_dir, write_atomic

ROOT = Path(__file__).resolve().parent.parent
FIG2 = str(ROOT / "tasks" / "grasp_and_lift.xml")
GOLDEN = ROOT / "tests" / "golden" / "bundles" / "grasp_and_lift.xml.panda.json"


def code_of(excinfo: pytest.ExceptionInfo[DiagnosticError]) -> str:
    [diagnostic] = excinfo.value.diagnostics
    return diagnostic.code.code


def mpc(*args: str) -> int:
    return main(list(args))


# --- the rule -------------------------------------------------------------------------------


def test_a_regular_file_is_replaced_keeping_its_mode(tmp_path: Path) -> None:
    out = tmp_path / "b.json"
    out.write_text("old")
    out.chmod(0o600)
    inode = out.stat().st_ino
    write_atomic(out, "new")
    assert out.read_text() == "new"
    assert out.stat().st_ino != inode  # a new file renamed over the old one
    assert stat.S_IMODE(out.stat().st_mode) == 0o600
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.json"]


def test_a_symlink_is_followed_and_its_target_replaced(tmp_path: Path) -> None:
    (tmp_path / "real").mkdir()
    target = tmp_path / "real" / "b.json"
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    assert mpc("compile", FIG2, "-t", "panda", "-o", str(link)) == 0
    assert link.is_symlink() and link.resolve() == target
    assert json.loads(target.read_text())["target"] == "panda"
    assert sorted(p.name for p in (tmp_path / "real").iterdir()) == ["b.json"]  # no temp file left


def test_dev_null_stays_a_character_device(capsys: pytest.CaptureFixture[str]) -> None:
    assert mpc("compile", FIG2, "-t", "panda", "-o", "/dev/null") == 0
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert "wrote /dev/null" in capsys.readouterr().err  # stdout stays for what was written


def test_a_fifo_is_written_through(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    write_atomic(fifo, "through the pipe\n")
    reader.join(timeout=10)
    assert got == [b"through the pipe\n"]
    assert stat.S_ISFIFO(fifo.lstat().st_mode)


def _compile_to_stdout(stdout: Any) -> subprocess.CompletedProcess[bytes]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "mpc", "compile", FIG2, "-t", "panda",
                           "-o", "/dev/stdout"], stdout=stdout, stderr=subprocess.PIPE,
                          env=env, cwd=ROOT, timeout=120, check=False)


def test_dev_stdout_pipes_the_bundle() -> None:
    result = _compile_to_stdout(subprocess.PIPE)
    assert result.returncode == 0, result.stderr
    assert result.stdout == GOLDEN.read_bytes()
    assert b"wrote /dev/stdout" in result.stderr


def test_dev_stdout_redirected_to_a_file_writes_into_that_file(tmp_path: Path) -> None:
    out = tmp_path / "redirected.json"
    with out.open("wb") as fh:
        inode = os.fstat(fh.fileno()).st_ino
        result = _compile_to_stdout(fh)
    assert result.returncode == 0, result.stderr
    assert out.stat().st_ino == inode  # written through the shell's file, not replaced
    assert out.read_bytes() == GOLDEN.read_bytes()


# --- paths that cannot be outputs: one code each ---------------------------------------------


def test_a_directory_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(DiagnosticError, match="is a directory") as excinfo:
        write_atomic(tmp_path, "x")
    assert code_of(excinfo) == "MPC402"
    assert tmp_path.is_dir()


@pytest.mark.parametrize(("path", "code"), [
    ("", "MPC401"),
    ("   ", "MPC401"),
    ("missing/b.json", "MPC403"),
    ("file/b.json", "MPC405"),
])
def test_unwritable_paths(tmp_path: Path, path: str, code: str) -> None:
    (tmp_path / "file").write_text("a file")
    target = str(tmp_path / path) if path.strip() else path
    with pytest.raises(DiagnosticError) as excinfo:
        write_atomic(target, "x")
    assert code_of(excinfo) == code
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_an_unwritable_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(fileio.os, "access", lambda path, mode: False)  # root may write anywhere
    with pytest.raises(DiagnosticError, match="not writable") as excinfo:
        check_output(tmp_path / "b.json")
    assert code_of(excinfo) == "MPC404"
    with pytest.raises(DiagnosticError, match="not writable") as excinfo:
        check_output_dir(tmp_path)
    assert code_of(excinfo) == "MPC404"


def test_an_unsupported_suffix(tmp_path: Path) -> None:
    with pytest.raises(DiagnosticError, match=r"unsupported suffix \.mp4") as excinfo:
        check_output(tmp_path / "run.mp4", suffixes=(".gif",), what="recording")
    assert code_of(excinfo) == "MPC406"
    assert check_output(tmp_path / "run.GIF", suffixes=(".gif",)) == tmp_path / "run.GIF"


def test_an_output_directory_under_a_file(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("a file")
    for path in (tmp_path / "file", tmp_path / "file" / "sub" / "dir"):
        with pytest.raises(DiagnosticError) as excinfo:
            check_output_dir(path)
        assert code_of(excinfo) == "MPC405"
    assert check_output_dir(tmp_path / "new" / "dir").is_dir()


# --- before any simulation ----------------------------------------------------------------------


@pytest.fixture
def no_world(monkeypatch: pytest.MonkeyPatch) -> list[Any]:
    """Building a PyBullet world (or starting a campaign) fails the test."""
    built: list[Any] = []

    def refuse(*args: Any, **kwargs: Any) -> None:
        built.append(args)
        raise AssertionError("a simulation was started")

    monkeypatch.setattr("mpc.sim.execution.runner.World", refuse)
    monkeypatch.setattr("mpc.experiment.campaign.run_campaign", refuse)
    return built


@pytest.mark.parametrize(("option", "name", "code"), [
    ("--record", "run.mp4", "MPC406"),
    ("--record", "missing/run.gif", "MPC403"),
    ("--trace", "missing/run.json", "MPC403"),
    ("--trace", "", "MPC401"),
    ("--record", "file/run.gif", "MPC405"),
])
def test_run_refuses_bad_outputs_before_simulating(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_world: list[Any],
    option: str, name: str, code: str,
) -> None:
    (tmp_path / "file").write_text("a file")
    path = str(tmp_path / name) if name else name
    assert mpc("run", FIG2, "-t", "panda", option, path) == 2
    assert f"error[{code}]" in capsys.readouterr().err
    assert no_world == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_the_runner_checks_the_recording_first(no_world: list[Any]) -> None:
    from mpc.sim.execution.runner import run

    bundle = json.loads(GOLDEN.read_text())
    with pytest.raises(DiagnosticError) as excinfo:
        run(bundle, record="run.avi")
    assert code_of(excinfo) == "MPC406"
    assert no_world == []


def test_experiment_out_under_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                     no_world: list[Any]) -> None:
    (tmp_path / "file").write_text("a file")
    assert mpc("experiment", "grasp", "--out", str(tmp_path / "file" / "out")) == 2
    assert "error[MPC405]" in capsys.readouterr().err
    assert no_world == []


def test_a_campaign_refuses_an_out_under_a_file(tmp_path: Path) -> None:
    from mpc.experiment.campaign import run_campaign

    (tmp_path / "file").write_text("a file")
    with pytest.raises(DiagnosticError) as excinfo:
        run_campaign(tmp_path / "file" / "out", [{"x": 1}], lambda t: {}, backend="inline")
    assert code_of(excinfo) == "MPC405"


@pytest.mark.parametrize(("command", "code"), [
    (["compile", FIG2, "-t", "panda", "-o", "{tmp}/missing/b.json"], "MPC403"),
    (["compile", FIG2, "-t", "panda", "-o", ""], "MPC401"),
    (["render", FIG2, "-o", "{tmp}/g.txt"], "MPC406"),
    (["render", FIG2, "-o", "{tmp}/missing/g.dot"], "MPC403"),
])
def test_compile_and_render_refuse_bad_outputs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], command: list[str], code: str,
) -> None:
    args = [a.replace("{tmp}", str(tmp_path)) for a in command]
    assert mpc(*args) == 2
    assert f"error[{code}]" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
