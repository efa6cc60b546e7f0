"""The trace records every obstacle's initial and final pose (a user checks that a wall stood)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from mpc.asm import load
from mpc.lower import compile_asm
from mpc.resources import data_dir
from mpc.sim.execution.runner import run, trace_text

# tasks/push.xml's scene, plus a light crate in the blocker's path (pushed along with it) and a
# static wall beside the path that nothing touches
SCENE = {
    "format": "mpc-scene", "name": "push with obstacles",
    "surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0},
    "objects": [
        {"name": "blocker", "shape": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1,
         "position": [0.25, 0.5, 0.025]},
        {"name": "target", "shape": "box", "size": [0.05, 0.05, 0.10], "mass": 0.15,
         "position": [0.2, 0.65, 0.05]}],
    "obstacles": [
        {"name": "crate", "shape": "box", "size": [0.04, 0.06, 0.04], "mass": 0.05,
         "position": [0.305, 0.5, 0.02]},
        {"name": "wall", "shape": "box", "size": [0.02, 0.3, 0.1], "position": [0.55, 0.75, 0.05]}],
}


def test_obstacle_poses_are_in_the_trace(tmp_path: Path) -> None:
    path = tmp_path / "obstacles.yaml"
    path.write_text(yaml.safe_dump(SCENE))
    asm, diags = load(data_dir("tasks") / "push.xml")
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, "panda")
    assert bundle is not None, diags
    trace = run(bundle, seed=0, scene=path)
    assert trace["outcome"] == "success", trace["reason"]
    assert set(trace["obstacles"]) == {"crate", "wall"}
    wall, crate = trace["obstacles"]["wall"], trace["obstacles"]["crate"]
    assert wall["initial"] == wall["final"]  # static: not moved
    assert wall["initial"]["position"] == [0.55, 0.75, 0.05]
    moved = np.subtract(crate["final"]["position"], crate["initial"]["position"])
    assert moved[0] > 0.05, moved  # pushed along +x with the blocker
    assert "obstacle wall: (0.550, 0.750, 0.050) -> (0.550, 0.750, 0.050), moved 0.000 m" \
        in trace_text(trace)
