"""Output surface: an output never replaces an input or another output of the same command, a
failure while writing is a diagnostic, and a bundle runs on the robot it was compiled for."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from mpc.cli import main
from mpc.diagnostics import DiagnosticError
from mpc.fileio import check_distinct, write_atomic

ROOT = Path(__file__).resolve().parents[2]
FIG2 = ROOT / "tasks" / "grasp_and_lift.xml"


@pytest.fixture
def task(tmp_path: Path) -> Path:
    return Path(shutil.copy(FIG2, tmp_path / "task.xml"))


@pytest.fixture
def bundle(task: Path, tmp_path: Path) -> Path:
    out = tmp_path / "b.json"
    assert main(["compile", str(task), "-t", "melfa", "-o", str(out)]) == 0
    return out


def test_compile_refuses_to_write_over_its_task(task: Path, capsys: pytest.CaptureFixture[str]) -> None:
    before = task.read_bytes()
    assert main(["compile", str(task), "-t", "melfa", "-o", str(task)]) == 2
    assert "error[MPC407]" in capsys.readouterr().err
    assert task.read_bytes() == before


def test_compile_refuses_to_write_over_its_description(task: Path, tmp_path: Path) -> None:
    desc = Path(shutil.copy(ROOT / "embodiments" / "melfa.yaml", tmp_path / "robot.yaml"))
    link = tmp_path / "link.yaml"
    link.symlink_to(desc)  # through a link too
    before = desc.read_bytes()
    assert main(["compile", str(task), "-t", str(desc), "-o", str(link)]) == 2
    assert desc.read_bytes() == before and link.is_symlink()


def test_run_refuses_a_trace_over_its_bundle_or_scene(bundle: Path, tmp_path: Path) -> None:
    before = bundle.read_bytes()
    assert main(["run", str(bundle), "--trace", str(bundle), "--max-time", "0.2"]) == 2
    assert bundle.read_bytes() == before
    scene = tmp_path / "scene.yaml"
    scene.write_text("objects: []\n", encoding="utf-8")
    assert main(["run", str(bundle), "--scene", str(scene), "--trace", str(scene)]) == 2
    assert scene.read_text(encoding="utf-8") == "objects: []\n"


def test_run_refuses_one_path_for_trace_and_recording(bundle: Path, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    both = tmp_path / "out.gif"
    assert main(["run", str(bundle), "--trace", str(both), "--record", str(both)]) == 2
    assert "is also the trace" in capsys.readouterr().err
    assert not both.exists()


def test_render_refuses_to_draw_over_its_input(tmp_path: Path) -> None:
    dot = tmp_path / "task.dot"
    dot.write_text("digraph {}", encoding="utf-8")
    with pytest.raises(DiagnosticError) as info:
        check_distinct([(dot, "diagram")], [dot, None])
    assert info.value.diagnostics[0].code.code == "MPC407"


def test_streams_may_be_named_twice() -> None:
    check_distinct([("/dev/null", "trace"), ("/dev/null", "recording")], ["/dev/null"])


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_full_device_is_a_write_diagnostic_not_an_internal_error(
        task: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(DiagnosticError) as info:
        write_atomic("/dev/full", "x" * 100_000)
    assert info.value.diagnostics[0].code.code == "MPC404"
    assert main(["compile", str(task), "-t", "melfa", "-o", "/dev/full"]) == 1
    out = capsys.readouterr()
    assert "error[MPC404]" in out.out + out.err and "internal error" not in out.out + out.err


def test_a_bundle_run_with_another_target_is_refused(bundle: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(bundle), "--target", "uji", "--max-time", "0.2"]) == 2
    err = capsys.readouterr().err
    assert "error[MPC804] this bundle was compiled for 'melfa', not for 'uji'" in err, err
