"""Input surface: `--record` and the scene's camera. Frames are streamed to the file, and frame
size and count are bounded before the run starts."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from mpc.cli import main
from mpc.diagnostics import DiagnosticError
from mpc.sim.world import record
from mpc.sim.world.world import World

ROOT = Path(__file__).resolve().parents[2]
FIG2 = str(ROOT / "tasks" / "grasp_and_lift.xml")


def _scene(path: Path, **camera: float) -> Path:
    path.write_text(yaml.safe_dump({"camera": camera}), encoding="utf-8")
    return path


def test_a_run_that_could_take_too_many_frames_is_refused_before_it_starts(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = _scene(tmp_path / "s.yaml", fps=60)
    out = tmp_path / "run.gif"
    start = time.perf_counter()
    code = main(["run", FIG2, "--target", "melfa", "--scene", str(scene), "--max-time", "120",
                 "--record", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "error[MPC861]" in err and "7,201 frames" in err, err
    assert "lower --max-time to 60 s or less" in err
    assert not out.exists() and time.perf_counter() - start < 10


def test_an_oversized_camera_is_refused_before_the_run(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    scene = _scene(tmp_path / "s.yaml", width=3840, height=2160)
    out = tmp_path / "run.gif"
    code = main(["run", FIG2, "--target", "melfa", "--scene", str(scene), "--record", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "camera/width: 3840 is greater than the maximum of 1920" in err, err
    assert not out.exists() and not list(tmp_path.glob(".run.gif.*"))


def test_the_frame_count_limit_is_checked_for_any_camera() -> None:
    with pytest.raises(DiagnosticError) as info:
        record.check_limits({"fps": 30}, 120.0)  # 3601 frames
    assert info.value.diagnostics[0].code.code == "MPC861"
    record.check_limits({"width": 1920, "height": 1080, "fps": 30}, 119.0)  # 3571 frames: fine


def test_frames_are_streamed_to_the_file_not_held(tmp_path: Path) -> None:
    world = World(None, seed=0)
    try:
        rec = record.Recorder(world, tmp_path / "run.gif", {"width": 64, "height": 48, "fps": 10})
        sizes = []
        for _ in range(3):
            rec.capture("state")
            assert rec._file is not None
            rec._file.flush()
            assert rec._tmp is not None
            sizes.append(rec._tmp.stat().st_size)
        assert sizes[0] < sizes[1] < sizes[2]  # each frame is on disk once taken
        assert not any(isinstance(v, list) for v in vars(rec).values())  # no frame list
        path = rec.save()
    finally:
        world.close()
    from PIL import Image

    with Image.open(path) as gif:
        assert gif.size == (64, 48) and gif.n_frames == 3 and gif.info["loop"] == 0
        assert gif.info["duration"] == 100
    assert not list(tmp_path.glob(".run.gif.*"))  # the temporary file was renamed into place


def test_each_frame_is_cropped_to_what_changed_and_decodes_whole(tmp_path: Path) -> None:
    """Streaming once wrote every frame whole (grasp_and_lift on melfa: 221 KB against 165 KB
    when Pillow saved the frames at the end); each frame is again cropped to its changes."""
    from PIL import Image

    world = World({"objects": [{"name": "b", "shape": "box", "size": [0.05, 0.05, 0.05],
                                "position": [0.2, 0.6, 0.3]}]}, seed=0)
    try:
        rec = record.Recorder(world, tmp_path / "run.gif", {"width": 64, "height": 48, "fps": 10})
        shown = []
        for _ in range(3):
            rec.capture("state")
            shown.append(rec._previous.copy())
            for _ in range(rec.period):  # the box falls between frames
                world.step()
        path = rec.save()
    finally:
        world.close()
    with Image.open(path) as gif:
        extents = []
        for i in range(gif.n_frames):
            gif.seek(i)
            extents.append(gif.tile[0][1] if gif.tile else None)
            assert gif.convert("RGB").size == (64, 48)
            diff = np.abs(np.asarray(gif.convert("RGB"), dtype=int)
                          - np.asarray(shown[i], dtype=int))
            assert diff.mean() < 8  # the frame as shown: only quantisation differs
    assert extents[0] == (0, 0, 64, 48)
    assert all(e is not None and (e[2] - e[0]) * (e[3] - e[1]) < 64 * 48 for e in extents[1:])


def test_a_recording_whose_temporary_file_cannot_be_made_is_mpc404(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """`--record /sys/r.gif` (or /proc): the output checks pass (the directory exists and is
    writable to root) but no file can be made there, and the temporary GIF's mkstemp was an
    internal error (MPC999, PermissionError at tempfile.py); it is MPC404 now, exit 2, and
    nothing is written. The refusal is simulated here so that it holds for any user."""
    import tempfile

    def refuse(*args: object, **kwargs: object) -> None:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    out = tmp_path / "r.gif"
    task = str(Path(__file__).resolve().parents[2] / "tasks" / "grasp_and_lift.xml")
    code = main(["run", task, "--target", "melfa", "--record", str(out), "--max-time", "0.5"])
    err = capsys.readouterr().err
    assert code == 2 and "error[MPC404]" in err and "MPC999" not in err, err
    assert "Permission denied" in err and not out.exists()
