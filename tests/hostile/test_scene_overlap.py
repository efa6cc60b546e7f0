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


def test_movable_bodies_a_little_inside_static_ones_are_accepted() -> None:
    """Within overlap.STATIC_TOLERANCE (7.3 mm) of the table or a static obstacle the push-out
    leaves a body standing; static walls may cross at a corner."""
    scene = {"objects": [_box("a", 0.3, z=0.025 - 0.007)],
             "obstacles": [_box("wall", 0.4, z=0.0), _box("wall2", 0.41, z=0.0),
                           _box("shelf", 0.2, z=0.025)],
             }
    scene["objects"].append({**_box("b", 0.2, z=0.075 - 0.005)})  # on the shelf, 5 mm in
    with World(scenes.environment(scenes.validate(scene))) as world:
        assert overlap.interpenetrations(world) == [] and overlap.inside_static(world) == []


def test_a_movable_body_deep_inside_a_static_one_is_refused() -> None:
    """The duck at z = 0 starts 28 mm inside the table (it hops 13 mm when pushed out); a box
    15 mm inside a static wall."""
    scene = {"objects": [{"name": "duck", "shape": "mesh", "mesh": "duck", "position": [0.3, 0.6, 0.0]},
                         _box("a", 0.5 - 0.015 + 0.05, z=0.025)],
             "obstacles": [_box("wall", 0.5, z=0.025)]}
    with World(scenes.environment(scenes.validate(scene))) as world:
        found = overlap.inside_static(world)
    assert [(o.first, o.second, round(o.depth, 3)) for o in found] == \
        [("duck", overlap.TABLE, 0.028), ("a", "wall", 0.015)]


def test_a_box_with_no_position_in_centimetres_is_refused_at_its_line(tmp_path: Path) -> None:
    """A 4 m box with no position stands at the origin, 2 m inside the table: it ended the run
    with "moves faster than 50 m/s"; now MPC705 before the first tick, saying why."""
    path = tmp_path / "cm.yaml"
    path.write_text("objects:\n  - {name: target, shape: box, size: [4, 4, 4], mass: 0.15}\n")
    with pytest.raises(DiagnosticError) as info:
        run(_bundle(), scene=path, max_time=1.0)
    (d,) = info.value.diagnostics
    assert d.code.code == "MPC705" and (d.span.line, d.span.col) == (2, 5)
    assert d.message.startswith("'target' starts 2000 mm inside the table"), d.message
    assert d.hint and "no `position`" in d.hint and "metres" in d.hint


def test_a_sunk_box_is_told_the_height_that_rests_it(tmp_path: Path) -> None:
    """A 5 cm box at z = 0.01 starts 15 mm inside the table: the hint gives the z (0.025) that
    rests it, from the measured depth."""
    path = tmp_path / "sunk.yaml"
    path.write_text("objects:\n  - {name: target, shape: box, size: [0.05, 0.05, 0.05], "
                    "position: [0.3, 0.6, 0.01]}\n")
    with pytest.raises(DiagnosticError) as info:
        run(_bundle(), scene=path, max_time=1.0)
    (d,) = info.value.diagnostics
    assert d.code.code == "MPC705", d
    assert d.hint and "raise 'target' by 15 mm (z = 0.025)" in d.hint, d.hint


def test_the_static_tolerance_follows_bullets_push_out_speed() -> None:
    """RECOVERY_RATE is what Bullet does: a box 5 mm inside the table leaves it at 19.2/s x
    5 mm (so STATIC_TOLERANCE, derived from it, is the depth whose hop is 1 mm)."""
    depth = 0.005
    with World(scenes.environment(scenes.validate({"objects": [_box("a", 0.3, z=0.025 - depth)]}))) as w:
        body = w.objects["a"]
        top = 0.0
        for _ in range(24):
            w.client.stepSimulation()
            top = max(top, abs(w.client.getBaseVelocity(body)[0][2]))
    assert top == pytest.approx(overlap.RECOVERY_RATE * depth, rel=0.05)
    hop = (overlap.RECOVERY_RATE * overlap.STATIC_TOLERANCE) ** 2 / (2 * overlap.GRAVITY)
    assert hop == pytest.approx(overlap.PENETRATION_TOLERANCE)


def test_a_movable_obstacle_counts_as_movable() -> None:
    scene = {"objects": [_box("a", 0.3)], "obstacles": [_box("crate", 0.31, mass=1.0)]}
    assert [(o.first, o.second) for o in _overlaps(scene)] == [("a", "crate")]


def test_bodies_of_the_tasks_own_environment_are_placed_in_the_task_and_the_bundle(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """MPC705 for a body of the task's environment (no --scene) had no file position ("mpc:
    error[MPC705] asm environment: ..."): it points at the body's position in the task, or in
    the bundle compiled from it."""
    env = ("statemachine:\n  environment:\n    objects:\n"
           "      - {name: a, shape: box, size: [0.05, 0.05, 0.05], mass: 0.1, "
           "position: [0.2, 0.6, 0.025]}\n"
           "      - {name: b, shape: box, size: [0.05, 0.05, 0.05], mass: 0.1,\n"
           "         position: [0.23, 0.6, 0.025]}\n")  # 20 mm into each other
    task = tmp_path / "ov.yaml"
    task.write_text((ROOT / "tasks" / "grasp_and_lift.yaml").read_text(encoding="utf-8")
                    .replace("statemachine:\n", env, 1), encoding="utf-8")
    assert main(["run", str(task), "-t", "melfa", "--max-time", "1"]) == 2
    err = capsys.readouterr().err
    assert "ov.yaml:5:68: error[MPC705] 'a' and 'b' start 20 mm inside each other" in err, err
    bundle = tmp_path / "ov.json"
    assert main(["compile", str(task), "-t", "melfa", "-o", str(bundle)]) == 0
    capsys.readouterr()
    assert main(["run", str(bundle), "--max-time", "1"]) == 2
    err = capsys.readouterr().err
    line = next(x for x in err.splitlines() if "error[MPC705]" in x)
    at = line.split(": error")[0].split(":")
    assert at[0].endswith("ov.json") and int(at[1]) > 1, err
    lines = bundle.read_text(encoding="utf-8").splitlines()
    assert lines[int(at[1]) - 1].strip().startswith('"position"'), lines[int(at[1]) - 1]
