"""Input surface: scenes whose movable bodies start inside each other (MPC705), refused after the
world is built and before its first tick, since one such tick can outlast --max-wall."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import pytest
import yaml
from support import compiled

from mpc.cli import main
from mpc.diagnostics import DiagnosticError
from mpc.sim.execution.runner import run
from mpc.sim.world import overlap
from mpc.sim.world import scene as scenes
from mpc.sim.world.world import World

ROOT = Path(__file__).resolve().parents[2]
FIG2 = str(ROOT / "tasks" / "grasp_and_lift.xml")


def _bundle() -> dict[str, Any]:
    return compiled("grasp_and_lift.xml", "melfa")


def _box(name: str, x: float, z: float = 0.025, **extra: Any) -> dict[str, Any]:
    return {"name": name, "shape": "box", "size": [0.05, 0.05, 0.05], "position": [x, 0.6, z],
            **extra}


def _overlaps(scene: dict[str, Any]) -> list[overlap.Overlap]:
    with World(scenes.environment(scenes.validate(scene))) as world:
        return overlap.interpenetrations(world)


def test_200_boxes_in_one_spot_are_refused_at_once_naming_pairs(tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "crowd.yaml"
    path.write_text(yaml.safe_dump({"objects": [_box(f"b{i}", 0.3) for i in range(200)]}))
    start = time.perf_counter()
    code = main(["run", FIG2, "-t", "melfa", "--scene", str(path), "--max-time", "5"])
    assert code == 2
    assert time.perf_counter() - start < 30  # one tick of this scene took over a minute
    err = capsys.readouterr().err
    assert "crowd.yaml:2:3: error[MPC705] 'b0' and 'b1' start 50 mm inside each other " \
           "(and 19899 more pairs)" in err, err
    assert "note: 'b0' and 'b1': 50.0 mm" in err and "... 19895 more" in err


def test_the_refusal_points_at_the_body_in_a_scene_mapping_too() -> None:
    scene = {"objects": [_box("a", 0.3), _box("b", 0.33)]}  # 20 mm overlap
    with pytest.raises(DiagnosticError) as info:
        run(_bundle(), scene=scene, max_time=1.0)
    (d,) = info.value.diagnostics
    assert d.code.code == "MPC705"
    assert d.message.startswith("<scene>: 'a' and 'b' start 20 mm inside each other"), d.message


def test_bodies_just_touching_or_within_the_tolerance_are_accepted() -> None:
    touching = {"objects": [_box("a", 0.3), _box("b", 0.35), _box("c", 0.3, z=0.075)]}
    assert _overlaps(touching) == []
    within = {"objects": [_box("a", 0.3), _box("b", 0.3495)]}  # 0.5 mm
    assert _overlaps(within) == []
    beyond = {"objects": [_box("a", 0.3), _box("b", 0.348)]}  # 2 mm
    assert [(o.first, o.second, round(o.depth, 4)) for o in _overlaps(beyond)] == \
        [("a", "b", 0.002)]


def test_movable_bodies_inside_static_ones_are_accepted() -> None:
    """The table and static obstacles push a movable body out cheaply: a duck at z = 0 starts
    28 mm inside the table; static walls may cross at a corner."""
    scene = {"objects": [{"name": "duck", "shape": "mesh", "mesh": "duck",
                          "position": [0.3, 0.6, 0.0]}],
             "obstacles": [_box("wall", 0.3, z=0.0), _box("wall2", 0.31, z=0.0)]}
    assert _overlaps(scene) == []


def test_a_movable_obstacle_counts_as_movable() -> None:
    scene = {"objects": [_box("a", 0.3)], "obstacles": [_box("crate", 0.31, mass=1.0)]}
    assert [(o.first, o.second) for o in _overlaps(scene)] == [("a", "crate")]
