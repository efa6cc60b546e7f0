"""Input surface: data handed to the library in memory (scene mappings, noise levels), which no
file reader has checked: the same refusals as for files (NaN, infinity, depth, huge integers)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
from support import compiled

from mpc.diagnostics import DiagnosticError
from mpc.sim.execution.runner import run
from mpc.sim.world import scene as scenes

ROOT = Path(__file__).resolve().parents[2]


def _bundle() -> dict[str, Any]:
    return compiled("grasp_and_lift.xml", "melfa")


def _box(**extra: Any) -> dict[str, Any]:
    return {"name": "target", "shape": "box", "size": [0.05, 0.05, 0.1],
            "position": [0.2, 0.6, 0.05], **extra}


@pytest.mark.parametrize(("scene", "where"), [
    ({"objects": [_box(friction=math.nan)]}, "objects/0/friction"),
    ({"objects": [_box(position=[0.2, math.inf, 0.05])]}, "objects/0/position/1"),
    ({"surface": {"height": -math.inf}}, "surface/height"),
    ({"noise": {"force": math.nan}}, "noise/force"),
])
def test_a_scene_mapping_with_nan_or_infinity_is_refused(scene: dict[str, Any], where: str) -> None:
    with pytest.raises(scenes.SceneError) as info:
        scenes.validate(scene)
    (d,) = info.value.diagnostics
    assert d.code.code == "MPC012" and d.message.startswith(f"<scene>: {where}: "), d.message


def test_a_run_with_a_nan_scene_mapping_is_refused_before_the_world_is_built() -> None:
    with pytest.raises(DiagnosticError) as info:
        run(_bundle(), scene={"objects": [_box(mass=math.nan)]}, max_time=1.0)
    assert [d.code.code for d in info.value.diagnostics] == ["MPC012"]


def test_a_scene_mapping_that_contains_itself_is_too_deep_not_a_recursion_error() -> None:
    scene: dict[str, Any] = {"objects": []}
    scene["noise"] = scene
    with pytest.raises(scenes.SceneError) as info:
        scenes.validate(scene)
    assert info.value.diagnostics[0].code.code == "MPC009"


def test_a_huge_integer_in_a_scene_mapping_is_refused() -> None:
    with pytest.raises(scenes.SceneError) as info:
        scenes.validate({"camera": {"width": 10 ** 100}})
    assert info.value.diagnostics[0].code.code == "MPC012"


@pytest.mark.parametrize("level", [math.nan, math.inf, -1.0, True, "0.1"])
def test_a_bad_noise_override_is_refused(level: Any) -> None:
    with pytest.raises(scenes.SceneError) as info:
        scenes.noise_of({}, {"force": level})
    assert info.value.diagnostics[0].code.code == "MPC802"
