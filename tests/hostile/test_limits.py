"""Input surface: run options and scenes. A run is bounded in wall-clock time as well as in
simulated time, whatever the scene makes the physics cost."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from mpc.cli import main
from mpc.sim.execution import runner

ROOT = Path(__file__).resolve().parents[2]
FIG2 = str(ROOT / "tasks" / "grasp_and_lift.xml")


def _crowded_scene(path: Path, side: int = 5, layers: int = 3) -> Path:
    """A slow but admissible scene: 75 boxes piled in layers, each touching its neighbours
    (boxes that start inside each other are refused, MPC705), so every tick solves hundreds of
    contacts (about 0.2 s a tick)."""
    pitch = 0.05
    objects = [{"name": f"b{i}_{j}_{k}", "shape": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1,
                "position": [0.1 + pitch * i, 0.5 + pitch * j, 0.025 + pitch * k]}
               for i in range(side) for j in range(side) for k in range(layers)]
    path.write_text(yaml.safe_dump({"objects": objects}), encoding="utf-8")
    return path


def test_max_wall_ends_a_slow_run_with_the_wall_clock_reason(tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    scene = _crowded_scene(tmp_path / "crowded.yaml")
    trace = tmp_path / "trace.json"
    code = main(["run", FIG2, "--target", "panda", "--scene", str(scene), "--max-time", "60",
                 "--max-wall", "1", "--trace", str(trace)])
    assert code == 1, capsys.readouterr()
    data = json.loads(trace.read_text(encoding="utf-8"))
    assert data["outcome"] == "failure"
    assert data["reason"].startswith("wall-clock limit (1 s) reached"), data["reason"]
    assert data["sim_time_s"] < 60
    # The run's own wall clock (from its first step, not the setup, which a loaded machine
    # stretches): 1 s of stepping and one check period (unbounded: ~20 s).
    assert data["wall_time_s"] < 3, data["wall_time_s"]


def test_the_default_wall_limit_is_wall_factor_times_max_time(monkeypatch: pytest.MonkeyPatch) -> None:
    from mpc.asm import load
    from mpc.lower import compile_asm

    asm, _ = load(FIG2)
    bundle, _ = compile_asm(asm, "melfa")
    assert runner.WALL_FACTOR == 20.0
    monkeypatch.setattr(runner, "WALL_FACTOR", 1e-9)  # 5 s simulated -> 5 ns of wall clock
    trace = runner.run(bundle, max_time=5.0)
    assert trace["reason"].startswith("wall-clock limit (5e-09 s) reached"), trace["reason"]


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf"])
def test_a_bad_wall_limit_is_refused_before_the_run(value: str,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", FIG2, "--target", "melfa", "--max-wall", value]) == 2
    err = capsys.readouterr().err
    assert "[MPC843]" in err and "wall-clock limit" in err, err
