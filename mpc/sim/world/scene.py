"""Simulation stage: scenes, the world a bundle runs in (the ASM's environment or a scene file).

A scene file (`mpc run --scene FILE.yaml`, validated by `schemas/scene.schema.json`) is the
ASM's `environment` mapping plus a camera and noise; every key is optional::

    format: mpc-scene                     # optional marker
    name: two mugs                        # optional, shown in traces
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0, friction: 0.8}
    objects:                              # movable bodies (need a mass, default 0.1 kg)
      - {name: box, shape: box, size: [0.05, 0.05, 0.10], mass: 0.15,
         position: [0.2, 0.6, 0.05], orientation: [0, 0, 0], friction: 0.8,
         color: [0.2, 0.4, 0.8, 1]}
      - {name: can, shape: cylinder, size: [0.03, 0.12], mass: 0.2, position: [0.3, 0.6, 0.06]}
      - {name: ball, shape: sphere, size: [0.03], mass: 0.05, position: [0.1, 0.6, 0.03]}
      - {name: mug, shape: mesh, mesh: mug, mass: 0.3, position: [0.2, 0.6, 0.0]}
    obstacles:                            # static unless given a mass
      - {name: wall, shape: box, size: [0.02, 0.3, 0.1], position: [0.4, 0.6, 0.05]}
    camera: {target: [0.2, 0.55, 0.15], distance: 1.2, yaw: 140, pitch: -30,
             width: 320, height: 240, fps: 10}           # for --record
    noise: {object_position: 0.01, object_yaw: 5, force: 0.1, torque: 0.005, tactile: 0.05}

Shapes: `box` (size = full x, y, z extents), `cylinder` ([radius, height], axis z), `sphere`
([radius]), `mesh` (a URDF inside pybullet_data, e.g. `objects/mug.urdf`, or an alias: `mug`,
`duck`, `teddy`, `soccerball`, `random_urdfs/NNN` for `random_urdfs/NNN/NNN.urdf`; optional
`scale`). A box's position is its centre; a mesh's is its URDF origin. `friction` (lateral,
default 0.8), `rolling_friction` and `spinning_friction` (lever arms in m, default 0.001: see
mpc/sim/world/world.py) are optional. A file holding a whole
ASM is not a scene; a scene with only a surface (or nothing) is a table without objects.

`noise` (all default 0, drawn from the run's seed, so a seed gives the same world every time):
`object_position` (m, standard deviation of each object's x and y), `object_yaw` (deg),
`force` / `torque` (wrist F/T, N / N m, per reading), `tactile` (N per pad reading).
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Mapping
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from mpc import schema
from mpc.asm.defaults import environment_or_default
from mpc.diagnostics import (
    BAD_RUN_OPTION,
    NO_FILE,
    SCENE_DUPLICATE,
    SCENE_IS_TASK,
    SCENE_SCHEMA,
    UNKNOWN_MESH,
    Code,
    Diagnostic,
    DiagnosticError,
    Span,
)
from mpc.strictload import (
    MAX_DESCRIPTION_BYTES,
    SpanTable,
    load_yaml,
    plain_problems,
    read_bounded,
)

MESH_ALIASES = {
    "mug": "objects/mug.urdf",
    "duck": "duck_vhacd.urdf",
    "teddy": "teddy_vhacd.urdf",
    "soccerball": "soccerball.urdf",
}
_RANDOM = re.compile(r"^random_urdfs/(\d{3})$")
NOISE_KEYS = ("object_position", "object_yaw", "force", "torque", "tactile")
DEFAULT_CAMERA: dict[str, Any] = {"distance": 1.2, "yaw": 140.0, "pitch": -30.0, "width": 320,
                                  "height": 240, "fps": 10.0}
MAX_BYTES = MAX_DESCRIPTION_BYTES  # the limit and its reason: mpc/strictload.py


class SceneError(DiagnosticError):
    """A scene that cannot be used; its diagnostics say what is wrong and where."""


class _Where:
    """Spans in a scene: key paths to line and column when it came from a file, else none (the
    message then names where the scene came from, e.g. "asm environment")."""

    def __init__(self, name: str, spans: SpanTable | None = None) -> None:
        self.name, self.spans, self.is_file = name, spans, spans is not None

    def span(self, path: tuple[Any, ...] = ()) -> Span:
        return self.spans.at(path) if self.spans is not None else NO_FILE

    def diagnostic(self, code: Code, message: str, path: tuple[Any, ...] = (),
                   hint: str | None = None) -> Diagnostic:
        text = message if self.is_file else f"{self.name}: {message}"
        return Diagnostic(code, text, self.span(path), hint)

    def error(self, code: Code, message: str, path: tuple[Any, ...] = (),
              hint: str | None = None) -> SceneError:
        return SceneError(self.diagnostic(code, message, path, hint))


def _data_path() -> Path:
    from mpc.sim.world.models import pybullet_root  # pybullet_data only: validate needs no physics

    return pybullet_root()


def mesh_path(mesh: str) -> str:
    """The absolute path of a mesh object's URDF inside pybullet_data (aliases resolved)."""
    name = MESH_ALIASES.get(mesh, mesh)
    match = _RANDOM.match(name)
    if match:
        name = f"random_urdfs/{match.group(1)}/{match.group(1)}.urdf"
    if ".." in Path(name).parts or Path(name).is_absolute():
        raise SceneError.of(UNKNOWN_MESH, f"mesh {mesh!r}: give a path inside pybullet_data")
    path = _data_path() / name
    if not path.resolve().is_relative_to(_data_path()):  # a link out of pybullet_data
        raise SceneError.of(UNKNOWN_MESH, f"mesh {mesh!r}: give a path inside pybullet_data")
    if path.suffix != ".urdf" or not path.is_file():
        raise SceneError.of(UNKNOWN_MESH, f"mesh {mesh!r}: no URDF {name!r} in pybullet_data",
                            hint=f"the aliases are {', '.join(MESH_ALIASES)}, "
                                 "random_urdfs/000 .. random_urdfs/999")
    return str(path)


@cache
def _validator() -> Any:
    return schema.validator("scene")


def validate(data: Any, name: str = "<scene>", *, where: _Where | None = None) -> dict[str, Any]:
    """The scene mapping if `data` is a valid scene; SceneError with a diagnostic per problem."""
    where = where or _Where(name)
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise where.error(SCENE_SCHEMA, "a scene is a mapping (surface, objects, obstacles, camera, "
                          f"noise), not a {type(data).__name__}")
    problems = plain_problems(data, where.span)  # data from the Python API: NaN, depth
    if problems:
        raise SceneError([where.diagnostic(d.code, d.message, (), d.hint) for d in problems])
    if "statemachine" in data:
        raise where.error(SCENE_IS_TASK, "this is a task (ASM) file, not a scene",
                          hint="run the task without --scene: its environment is used")
    errors = sorted(_validator().iter_errors(data), key=lambda e: [str(p) for p in e.path])
    if errors:
        raise SceneError([where.diagnostic(
            SCENE_SCHEMA, f"{'/'.join(str(p) for p in e.absolute_path) or 'top level'}: {schema.message(e)}",
            tuple(e.absolute_path), "see schemas/scene.schema.json") for e in errors])
    items = [(("objects", i), o) for i, o in enumerate(data.get("objects", []))]
    items += [(("obstacles", i), o) for i, o in enumerate(data.get("obstacles", []))]
    seen: set[str] = set()
    for path, item in items:
        if item["name"] in seen:
            raise where.error(SCENE_DUPLICATE, f"the name {item['name']!r} is used twice",
                              (*path, "name"), "objects and obstacles need distinct names")
        seen.add(item["name"])
    out = dict(data)
    out["objects"] = [_resolve_mesh(o, ("objects", i), where)
                      for i, o in enumerate(data.get("objects", []))]
    out["obstacles"] = [_resolve_mesh(o, ("obstacles", i), where)
                        for i, o in enumerate(data.get("obstacles", []))]
    return out


def _resolve_mesh(spec: Mapping[str, Any], path: tuple[Any, ...], where: _Where) -> dict[str, Any]:
    out = dict(spec)
    if out.get("shape") == "mesh":
        try:
            out["mesh"] = mesh_path(str(out["mesh"]))
        except SceneError as err:
            d = err.diagnostics[0]
            raise where.error(d.code, f"{'/'.join(map(str, path))}/mesh: {d.message}",
                              (*path, "mesh"), d.hint) from None
    return out


def span_of_body(scene: str | Path | Mapping[str, Any] | None, name: str) -> Span:
    """Where the object or obstacle `name` is written in the scene file `scene` (the file as a
    whole when it cannot be found; no file for a scene that is a mapping or the ASM's)."""
    if not isinstance(scene, str | Path):
        return NO_FILE
    loaded = load_yaml(read_bounded(str(scene), MAX_BYTES, "scene file"), str(scene))
    data = loaded.data if isinstance(loaded.data, Mapping) else {}
    for group in ("objects", "obstacles"):
        for i, item in enumerate(data.get(group) or []):
            if isinstance(item, Mapping) and item.get("name") == name:
                return loaded.spans.at((group, i))
    return Span.of_file(str(scene))


def load(path: str | Path) -> dict[str, Any]:
    """Read and validate a scene file. What cannot be read (too large, not UTF-8, not strict
    YAML: mpc.strictload) raises its DiagnosticError; what is not a valid scene, SceneError with
    the span of the key it concerns."""
    file = str(path)
    loaded = load_yaml(read_bounded(file, MAX_BYTES, "scene file"), file)
    return validate(loaded.data, file, where=_Where(file, loaded.spans))


def resolve(asm_data: Mapping[str, Any],
            scene: str | Path | Mapping[str, Any] | None) -> tuple[dict[str, Any], str]:
    """The scene to build and where it came from: the scene file or mapping when given, else
    the ASM's environment (or the default environment when the ASM names no object)."""
    if scene is None:
        asm_env = asm_data.get("environment") or {}
        env = environment_or_default(dict(asm_data))
        source = "asm environment" if env is asm_env else "default environment"
        return validate(copy.deepcopy(dict(env)), source), source
    if isinstance(scene, str | Path):
        return load(scene), Path(scene).name
    return validate(copy.deepcopy(dict(scene)), "<scene>"), "<scene>"


def noise_of(scene: Mapping[str, Any], override: Mapping[str, Any] | float | None) -> dict[str, float]:
    """The noise levels: the scene's, replaced key by key by `override` (a mapping)."""
    levels = dict.fromkeys(NOISE_KEYS, 0.0)
    levels.update({k: float(v) for k, v in (scene.get("noise") or {}).items()})
    if override is None:
        return levels
    if not isinstance(override, Mapping):
        raise SceneError.of(BAD_RUN_OPTION, f"noise must be a mapping of {', '.join(NOISE_KEYS)}")
    unknown = sorted(set(override) - set(NOISE_KEYS))
    if unknown:
        raise SceneError.of(BAD_RUN_OPTION, f"unknown noise {unknown[0]!r}",
                            hint=f"the noise keys are {', '.join(NOISE_KEYS)}")
    for key, value in override.items():
        if isinstance(value, bool) or not isinstance(value, int | float) \
                or not math.isfinite(value) or value < 0:
            raise SceneError.of(BAD_RUN_OPTION, f"noise {key} must be a number >= 0, not {value!r}")
        levels[key] = float(value)
    return levels


def perturb(scene: Mapping[str, Any], noise: Mapping[str, float], seed: int) -> dict[str, Any]:
    """The scene with each object's x, y and yaw drawn around its nominal pose (seeded)."""
    out = dict(scene)
    sigma_p, sigma_yaw = noise.get("object_position", 0.0), noise.get("object_yaw", 0.0)
    if sigma_p <= 0 and sigma_yaw <= 0:
        return out
    rng = np.random.default_rng([seed, 11])
    objects = []
    for spec in scene.get("objects", []):
        obj = dict(spec)
        dx, dy, dyaw = rng.normal(0.0, 1.0, 3) * [sigma_p, sigma_p, sigma_yaw]
        pos = list(obj.get("position", [0.0, 0.0, 0.0]))
        obj["position"] = [float(pos[0] + dx), float(pos[1] + dy), float(pos[2])]
        rpy = list(obj.get("orientation", [0.0, 0.0, 0.0]))
        obj["orientation"] = [float(rpy[0]), float(rpy[1]), float(rpy[2] + dyaw)]
        objects.append(obj)
    out["objects"] = objects
    return out


def camera_of(scene: Mapping[str, Any]) -> dict[str, Any]:
    """The recording camera: the scene's settings over the defaults, aimed at the table."""
    surface = scene.get("surface") or {}
    x, y = list(surface.get("position", [0.2, 0.55]))[:2]
    cam = {**DEFAULT_CAMERA, "target": [float(x), float(y), float(surface.get("height", 0.0))
                                        + 0.15]}
    cam.update(scene.get("camera") or {})
    return cam


def environment(scene: Mapping[str, Any]) -> dict[str, Any]:
    """The part of a scene the World builds (surface, objects, obstacles)."""
    env: dict[str, Any] = {"surface": dict(scene.get("surface") or {})}
    env["objects"] = list(scene.get("objects") or [])
    env["obstacles"] = list(scene.get("obstacles") or [])
    return env
