"""Input surface: a scene given to a run (`mpc run --scene`, `run(scene=...)`) that lacks an
object the task's states act on is refused before the world is built (MPC707), with where the
scene's objects are written, the names the task expects and those the scene has."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from support import compiled

from mpc.sim.execution.run_setup import RunError, check_scene_objects
from mpc.sim.execution.runner import run


def _bundle() -> dict[str, Any]:
    return compiled("pick_and_place.xml", "panda")  # its states grasp and carry `box`


def _crate() -> dict[str, Any]:
    return {"name": "crate", "shape": "box", "size": [0.05, 0.05, 0.1], "mass": 0.15,
            "position": [0.2, 0.6, 0.05]}


def test_a_scene_file_without_the_tasks_object_is_refused_at_its_objects(tmp_path: Path) -> None:
    scene = tmp_path / "s.yaml"
    scene.write_text("surface: {height: 0.0}\nobjects:\n  - {name: crate, shape: box, "
                     "size: [0.05, 0.05, 0.1], position: [0.2, 0.6, 0.05]}\n")
    with pytest.raises(RunError) as info:
        run(_bundle(), scene=scene, max_time=1.0)
    (d,) = info.value.diagnostics
    assert d.code.code == "MPC707" and (d.span.file, d.span.line, d.span.col) == (str(scene), 2, 1)
    assert "'box'" in d.message and "'crate'" in d.message and d.hint and "'box'" in d.hint


def test_a_scene_mapping_without_the_object_names_its_source() -> None:
    with pytest.raises(RunError) as info:
        run(_bundle(), scene={"objects": [_crate()]}, max_time=1.0)
    (d,) = info.value.diagnostics
    assert d.code.code == "MPC707" and d.message.startswith("<scene>: ")
    assert "holds 'crate'" in d.message


def test_a_scene_with_the_tasks_object_or_none_at_all_passes_and_figure_2_names_none() -> None:
    bundle = _bundle()
    check_scene_objects(bundle, {"objects": [{**_crate(), "name": "box"}]}, {}, "<scene>")
    check_scene_objects(bundle, {"objects": []}, {}, "<scene>")  # a table without objects
    fig2 = compiled("grasp_and_lift.xml", "panda")  # no environment: moves relative to the default box
    check_scene_objects(fig2, {"objects": [_crate()]}, {}, "<scene>")
