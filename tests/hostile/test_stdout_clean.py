"""Output surface: stdout carries only mpc's result (a JSON trace with --format json), never
PyBullet's own prints from C (URDF warnings of a scene mesh); the test session never writes into
the user's ~/.cache/mpc."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_urdf_warnings_of_a_scene_mesh_do_not_corrupt_json_on_stdout(tmp_path: Path) -> None:
    scene = tmp_path / "humanoid.yaml"  # pybullet_data's humanoid warns about every joint
    # named `blocker`, the object push.xml pushes (a scene without it is MPC707)
    scene.write_text("objects:\n  - {name: blocker, shape: mesh, mesh: humanoid/humanoid.urdf, "
                     "position: [0.2, 0.6, 0.5], scale: 0.1}\n", encoding="utf-8")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-m", "mpc", "run", str(ROOT / "tasks" / "push.xml"),
                           "-t", "melfa", "--scene", str(scene), "--max-time", "0.2",
                           "--format", "json"], capture_output=True, text=True, env=env,
                          timeout=120, check=False)
    assert "b3Warning" not in done.stdout
    assert json.loads(done.stdout)["format"] == "mpc-trace", done.stdout[:300]


def test_the_session_caches_models_in_a_temporary_directory() -> None:
    from mpc.sim.world import models

    cache = Path(os.environ["XDG_CACHE_HOME"]).resolve()
    assert cache.is_relative_to(Path(tempfile.gettempdir()).resolve())
    assert not cache.is_relative_to(Path.home() / ".cache")
    assert models.cache_dir().resolve() == cache / "mpc"
