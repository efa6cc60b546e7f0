"""Helpers the test suites share (importable from every test folder: tests/conftest.py's folder
is on sys.path)."""

from __future__ import annotations

import json
from collections.abc import Iterable
from functools import cache
from pathlib import Path
from typing import Any

from mpc import bundle as bundle_io
from mpc.asm import load
from mpc.lower import compile_asm, list_embodiments, load_embodiment
from mpc.resources import data_dir


@cache
def _compiled(task: str, target: str) -> str:
    asm, diags = load(task)
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, target)
    assert bundle is not None, diags
    return bundle_io.dumps(bundle)


def compiled(task: str | Path, target: str) -> dict[str, Any]:
    """A fresh copy (tests may modify it) of the bundle of `task` for `target`: a path, or the
    name of a shipped task in tasks/. Compiled once per process."""
    path = Path(task) if Path(task).is_absolute() else data_dir("tasks") / task
    return json.loads(_compiled(str(path), target))


class Pusher:
    """A known push on a robot link through a real contact: a small flat plate (friction 2)
    touching the link where the line of `force` (world, N) through `point` (world, m) enters it,
    its face across the line, pressed with that force each tick (its own weight compensated).
    The plate is thinner (3 mm to its face) than a fingertip's radius, so it rocks back onto
    the line rather than tipping off a curved tip. `slider`: a frictionless plate on a slider
    along the line (a prismatic constraint to the world), for a push square onto a face it
    would otherwise slip off (a 50 g plate pressed with 10 N leaves the bare Panda's finger
    within a few ticks); it carries only the push's normal part. The wrist F/T reads the loads that reach the
    hand through contacts, as a real hand's do (mpc.sim.robot.sensors.WristFT): a test that
    wants a known load on the hand applies it this way, not with applyExternalForce."""

    HALF = (0.008, 0.008, 0.003)   # m: the plate's half extents, thin along the push
    MASS = 0.05                    # kg

    def __init__(self, world: Any, body: int, link: int, point: Any, force: Any,
                 reach: float = 0.15, slider: bool = False) -> None:
        """`reach` (m): how far back along the line from `point` the plate may start."""
        import numpy as np

        c = world.client
        self.world, self.force = world, np.asarray(force, float)
        unit = self.force / np.linalg.norm(self.force)
        start = np.asarray(point, float) - reach * unit
        hit = c.rayTestBatch([start.tolist()], [np.asarray(point, float).tolist()])[0]
        assert hit[0] == body and hit[1] == link, f"the push's line meets {hit[:2]} first"
        centre = np.asarray(hit[3]) - (self.HALF[2] + 1e-4) * unit
        axis = np.cross([0.0, 0.0, 1.0], unit)
        angle = float(np.arccos(np.clip(unit[2], -1.0, 1.0)))
        if np.linalg.norm(axis) < 1e-9:
            axis = np.array([1.0, 0.0, 0.0])
        quat = c.getQuaternionFromAxisAngle((axis / np.linalg.norm(axis)).tolist(), angle)
        shape = c.createCollisionShape(c.GEOM_BOX, halfExtents=list(self.HALF))
        self.id = c.createMultiBody(self.MASS, shape, -1, centre.tolist(), quat)
        c.changeDynamics(self.id, -1, lateralFriction=0.0 if slider else 2.0)
        if slider:
            c.createConstraint(self.id, -1, -1, -1, c.JOINT_PRISMATIC, [0.0, 0.0, 1.0],
                               [0.0, 0.0, 0.0], centre.tolist(), childFrameOrientation=quat)
        world.add_pre_step(self.push)

    def push(self) -> None:
        c = self.world.client
        at = c.getBasePositionAndOrientation(self.id)[0]
        weight = [0.0, 0.0, 9.81 * self.MASS]
        c.applyExternalForce(self.id, -1, (self.force + weight).tolist(), at, c.WORLD_FRAME)


def grasp_and_carry(name: str, obj: dict[str, Any], path: list[list[float]], *,
                    carry: str = "carry", carry_timeout: float = 20) -> dict[str, Any]:
    """A task (YAML data) that approaches `obj` (an environment object) with the hand open,
    preshapes, grasps it and carries it along `path` in a state named `carry`; every state has
    a timeout to fail_end, the carry also grasp_lost (tests/sim/test_can_carry.py and
    test_side_grasp.py)."""
    fail = "fail_end"

    def timeout(seconds: float) -> list[dict[str, Any]]:
        return [{"timeout": {"duration": seconds}}]

    return {"statemachine": {
        "name": name,
        "environment": {
            "surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0},
            "objects": [obj]},
        "states": [
            {"name": "approach", "type": "move", "movement": "free", "hand_shape": "open"},
            {"name": "preshape_hand", "type": "move", "movement": "guarded",
             "hand_shape": "parallel_preshape"},
            {"name": "grasp_object", "type": "grasp"},
            {"name": carry, "type": "transport", "movement": "guarded",
             "path": [{"position": p} for p in path]},
            {"name": "success_end", "type": "success"},
            {"name": fail, "type": "failure"}],
        "transitions": [
            {"origin": "approach", "destination": "preshape_hand", "events": ["success"]},
            {"origin": "approach", "destination": fail, "events": timeout(15)},
            {"origin": "preshape_hand", "destination": "grasp_object", "events": ["success"]},
            {"origin": "preshape_hand", "destination": fail, "events": timeout(15)},
            {"origin": "grasp_object", "destination": carry, "events": ["success", "grasp_stable"]},
            {"origin": "grasp_object", "destination": fail, "events": timeout(20)},
            {"origin": carry, "destination": fail, "events": ["grasp_lost"]},
            {"origin": carry, "destination": "success_end", "events": ["success", "grasp_stable"]},
            {"origin": carry, "destination": fail, "events": timeout(carry_timeout)}]}}


def compile_data(task: dict[str, Any], target: str, file: str) -> tuple[dict[str, Any], list[Any]]:
    """The bundle of task data (as a YAML file named `file` would give it) and its diagnostics."""
    import yaml

    from mpc.asm.read import read_bytes

    asm, diags = read_bytes(yaml.safe_dump(task).encode(), file)
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, target)
    assert bundle is not None, [d.message for d in diags]
    return bundle, diags


def tilt_deg(quat: list[float]) -> float:
    """How far (degrees) a body's z axis is tilted from the vertical, for quaternion [x, y, z, w]."""
    import numpy as np

    x, y = quat[0], quat[1]
    return float(np.degrees(np.arccos(np.clip(1 - 2 * (x * x + y * y), -1, 1))))


def approach_and_grasp(obj: str, distance: float | None = None) -> str:
    """The YAML `states` and `transitions` of a task that approaches `obj` with the hand open
    (at the stand-off `distance`, m, when given) and grasps it; a timeout from each to fail_end
    (tests/test_approach.py, tests/test_jaws.py)."""
    stand_off = "" if distance is None else f", distance: {distance}"
    return f"""  states:
    - {{name: approach, type: move, movement: free, hand_shape: open, object: {obj}{stand_off}}}
    - {{name: grasp_it, type: grasp, object: {obj}}}
    - {{name: success_end, type: success}}
    - {{name: fail_end, type: failure}}
  transitions:
    - {{origin: approach, destination: grasp_it, events: [success]}}
    - {{origin: approach, destination: fail_end, events: [{{timeout: {{duration: 15}}}}]}}
    - {{origin: grasp_it, destination: success_end, events: [success, grasp_stable]}}
    - {{origin: grasp_it, destination: fail_end, events: [{{timeout: {{duration: 20}}}}]}}
"""


def sliders() -> list[str]:
    """Every embodiment that maps the slide primitive."""
    out = []
    for name in list_embodiments():
        embodiment, _ = load_embodiment(name)
        if embodiment is not None and "slide" in embodiment.mapped_primitives:
            out.append(name)
    return out


def compose_urdf(folder: Path, arm: str, mount: tuple[str, str, str, str, str],
                 parts: Iterable[Any], name: str, *, trees: Iterable[str] = (),
                 files: Iterable[str] = ()) -> Path:
    """docs/ADD_A_ROBOT.md's composition of an arm and a hand from pybullet_data: the arm's URDF
    (`arm`, a path in pybullet_data) with a fixed joint `mount` (its name, the flange link, the
    hand's root link, origin xyz and rpy, as URDF text) and the hand's `parts` (URDF link and
    joint elements) appended, written as folder/`name`; the mesh folders `trees` are copied
    into `folder` under their own names and the mesh `files` beside the URDF (paths in
    pybullet_data), so every mesh path stays relative."""
    import shutil
    import xml.etree.ElementTree as ET

    import pybullet_data

    data = Path(pybullet_data.getDataPath())
    root = ET.parse(data / arm).getroot()
    for tree in trees:
        shutil.copytree(data / tree, folder / Path(tree).name, dirs_exist_ok=True)
    for file in files:
        shutil.copy(data / file, folder)
    joint_name, parent, child, xyz, rpy = mount
    joint = ET.SubElement(root, "joint", name=joint_name, type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=xyz, rpy=rpy)
    root.extend(parts)
    out = folder / name
    ET.ElementTree(root).write(out)
    return out


def init_robot(folder: Path, compose: Any, name: str, monkeypatch: Any) -> tuple[Path, dict[str, Any]]:
    """`compose(folder)` (a URDF written there, as compose_urdf does), then `mpc embodiment init`
    of it as `name` in `folder` (the working directory from then on): the description's path
    and its data."""
    import yaml

    from mpc.cli import main

    folder.mkdir(exist_ok=True)
    urdf = compose(folder)
    monkeypatch.chdir(folder)
    assert main(["embodiment", "init", str(urdf), "--name", name, "-o", f"{name}.yaml"]) == 0
    path = folder / f"{name}.yaml"
    return path, yaml.safe_load(path.read_text(encoding="utf-8"))


def assert_lifted(trace: dict[str, Any], height: float = 0.10) -> None:
    """A run's trace ended in `success_end` with its one object at least `height` m higher."""
    (motion,) = trace["objects"].values()
    assert trace["final_state"] == "success_end", trace.get("reason")
    assert motion["final"]["position"][2] - motion["initial"]["position"][2] >= height

