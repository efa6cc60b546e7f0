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
import difflib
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


MESH_HINT = ("an alias (mug, duck, teddy, soccerball, random_urdfs/NNN) or a path inside "
             "pybullet_data such as objects/mug.urdf (docs/SCENES.md)")


def mesh_path(mesh: str) -> str:
    """The absolute path of a mesh object's URDF inside pybullet_data (aliases resolved)."""
    name = MESH_ALIASES.get(mesh, mesh)
    match = _RANDOM.match(name)
    if match:
        name = f"random_urdfs/{match.group(1)}/{match.group(1)}.urdf"
    if ".." in Path(name).parts or Path(name).is_absolute():
        raise SceneError.of(UNKNOWN_MESH, f"mesh {mesh!r}: give a path inside pybullet_data",
                            hint=MESH_HINT)
    path = _data_path() / name
    if not path.resolve().is_relative_to(_data_path()):  # a link out of pybullet_data
        raise SceneError.of(UNKNOWN_MESH, f"mesh {mesh!r}: give a path inside pybullet_data",
                            hint=MESH_HINT)
    if path.suffix != ".urdf" or not path.is_file():
        raise SceneError.of(UNKNOWN_MESH, f"mesh {mesh!r}: no URDF {name!r} in pybullet_data",
                            hint=f"the aliases are {', '.join(MESH_ALIASES)}, "
                                 "random_urdfs/000 .. random_urdfs/999")
    problems = _urdf_problems(str(path))
    if problems:
        raise SceneError.of(UNKNOWN_MESH, f"mesh {mesh!r}: {name} is not a usable URDF: "
                            f"{'; '.join(problems[:3])}",
                            hint="choose another model (" + MESH_HINT + ")")
    return str(path)


@cache
def _urdf_problems(path: str) -> tuple[str, ...]:
    """What makes a mesh object's URDF unusable: the structure check every robot URDF gets
    before pybullet loads it (mpc.sim.robot.urdf: a link with two parents, a negative mass, a
    NaN limit, a DOCTYPE, over 1,000 links ...) and <mesh> files found neither beside it nor in
    pybullet_data. Cached per path: pybullet_data does not change during a process."""
    from mpc.sim.robot.urdf import Urdf, UrdfError

    try:
        urdf = Urdf(path)
    except UrdfError as err:  # a DTD is refused; XML lxml refuses but pybullet reads
        # (version="0.0", as in 29 of pybullet_data's 1,095 URDFs): pybullet decides, as in load_model
        return (str(err),) if "is refused" in str(err) else ()
    return (*urdf.problems, *urdf.missing_meshes(_data_path()))


@cache
def _validator() -> Any:
    return schema.validator("scene")


def validate(data: Any, name: str = "<scene>", *, where: _Where | None = None) -> dict[str, Any]:
    """The scene mapping if `data` is a valid scene; SceneError with a diagnostic per problem."""
    where = where or _Where(name)
    if data is None and where.is_file:  # 0 bytes or only comments: it used to run the default
        raise SceneError(Diagnostic(    # scene silently, as if no --scene had been given
            SCENE_SCHEMA, "the scene file is empty (nothing but whitespace or comments)",
            Span(where.name, 1, 1),
            "a scene is a mapping of surface, objects, obstacles, camera and noise, e.g. "
            "`objects: [{name: box, shape: box, size: [0.05, 0.05, 0.1], mass: 0.15}]` "
            "(docs/SCENES.md); or leave the option out: without --scene a run uses the task's "
            "own environment, without --objects the grasp campaign the ten shipped objects"))
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise where.error(SCENE_SCHEMA, "a scene is a mapping (surface, objects, obstacles, camera, "
                          f"noise), not a {type(data).__name__}",
                          hint="put the objects under a key: `objects: [{name: box, shape: box, "
                               "size: [0.05, 0.05, 0.1], mass: 0.15}]` (docs/SCENES.md)")
    problems = plain_problems(data, where.span)  # data from the Python API: NaN, depth
    if problems:
        raise SceneError([where.diagnostic(d.code, d.message, (), d.hint) for d in problems])
    if "statemachine" in data:
        raise where.error(SCENE_IS_TASK, "this is a task (ASM) file, not a scene",
                          hint="run the task without --scene: its environment is used (an "
                               "--objects set is a scene's objects: docs/SCENES.md; without "
                               "--objects the grasp campaign takes the ten shipped objects)")
    errors = list(_validator().iter_errors(data))
    if errors:
        raise SceneError(_schema_diagnostics(errors, where))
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


# What a user needs to fix a value the schema refuses: its unit and its meaning (the keys of
# schemas/scene.schema.json; the same table is in docs/SCENES.md).
UNITS: dict[str, str] = {
    "size": "metres (box: [x, y, z] full extents; cylinder: [radius, height]; sphere: [radius])",
    "position": "metres, in the task frame (z up from the table)", "height": "metres",
    "mass": "kilograms", "scale": "a factor on the mesh's URDF size",
    "friction": "a coefficient (pybullet multiplies it with the other body's)",
    "rolling_friction": "metres (a lever arm)", "spinning_friction": "metres (a lever arm)",
    "orientation": "degrees (roll, pitch, yaw)", "approach": "a unit vector",
    "color": "RGBA, each 0..1", "distance": "metres", "yaw": "degrees", "pitch": "degrees",
    "target": "metres, in the task frame", "width": "pixels", "fps": "frames per second",
    "object_position": "metres (standard deviation)", "object_yaw": "degrees (standard deviation)",
    "force": "newtons (standard deviation)", "torque": "newton metres (standard deviation)",
    "tactile": "newtons (standard deviation)",
}
_BOUNDS = ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum")
SHAPE_FORMS = "box: size [x, y, z]; cylinder: size [radius, height]; sphere: size [radius]; " \
              "mesh: mesh NAME (a pybullet_data URDF or an alias), no size"


def _unit_key(path: tuple[Any, ...]) -> str | None:
    """The key whose unit applies at `path` (the last string key: `size` for objects/0/size/1)."""
    return next((str(k) for k in reversed(path) if isinstance(k, str)), None)


def _number_like(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _schema_hint(e: Any, path: tuple[Any, ...]) -> tuple[Code, str, str]:
    """(code, message, hint) for one schema error: a hint that says how to fix it (the unit,
    the allowed keys, the form a shape takes) instead of pointing at the schema."""
    where = "/".join(str(p) for p in path) or "top level"
    message = f"{where}: {schema.message(e)}"
    key = _unit_key(path)
    unit = UNITS.get(key or "")
    kind, value = e.validator, e.instance
    if path[:1] == ("surface",) and kind != "additionalProperties":
        return (SCENE_SCHEMA, message, "the surface is `position: [x, y]` (its centre) and "
                "`size: [x, y]` in metres, `height` in metres (its top), `friction` a coefficient")
    if key == "mesh" and kind in ("pattern", "not"):
        return (UNKNOWN_MESH, f"{where}: {str(value)[:80]!r} is not a path inside pybullet_data",
                "give a URDF inside pybullet_data (e.g. objects/mug.urdf) or an alias: "
                f"{', '.join(MESH_ALIASES)}, random_urdfs/000 .. random_urdfs/999; "
                "no absolute path, no '..'")
    if kind == "type" and isinstance(value, str):
        if value.strip().lower().lstrip("+-.") in ("nan", "inf", "infinity"):
            return SCENE_SCHEMA, message, "NaN and infinity are refused: write a finite number"
        if _number_like(value):
            return (SCENE_SCHEMA, message, f"YAML reads {value} as text (an exponent needs a dot: "
                    f"{float(value):.1e}); write it as a plain number" + (f" in {unit}" if unit else ""))
        return SCENE_SCHEMA, message, "write a number" + (f" in {unit}" if unit else "")
    if kind in _BOUNDS:
        lo = (f"more than {e.schema['exclusiveMinimum']}" if "exclusiveMinimum" in e.schema else
              f"at least {e.schema['minimum']}" if "minimum" in e.schema else None)
        hi = (f"less than {e.schema['exclusiveMaximum']}" if "exclusiveMaximum" in e.schema else
              f"at most {e.schema['maximum']}" if "maximum" in e.schema else None)
        span = " and ".join(b for b in (lo, hi) if b)
        hint = f"{key} is in {unit}: {span}" if unit else f"give a value {span}"
        if key in ("size", "mass", "position") and isinstance(value, int | float) and value > 5:
            hint += " (a 5 cm box is size 0.05; 150 g is mass 0.15)"
        return SCENE_SCHEMA, message, hint
    if kind == "additionalProperties":
        allowed = sorted(e.schema.get("properties") or {})
        unknown = sorted(set(value) - set(allowed)) if isinstance(value, Mapping) else []
        close = difflib.get_close_matches(str(unknown[0]), allowed, n=1) if unknown else []
        hint = (f"did you mean {close[0]!r}? " if close else "") + f"the keys here are {', '.join(allowed)}"
        return SCENE_SCHEMA, message, hint
    if kind in ("minItems", "maxItems", "required") and (key == "size" or "size" in str(e.message)
                                                          or "mesh" in str(e.message)):
        return SCENE_SCHEMA, message, SHAPE_FORMS
    if kind == "enum" and key == "shape":
        close = difflib.get_close_matches(str(value), ["box", "cylinder", "sphere", "mesh"], n=1)
        return SCENE_SCHEMA, message, (f"did you mean {close[0]!r}? " if close else "") + SHAPE_FORMS
    if kind in ("minItems", "maxItems") and unit:
        return SCENE_SCHEMA, message, f"{key} is in {unit}"
    if kind == "pattern" and key == "name":
        return SCENE_SCHEMA, message, "a name starts with a letter or _ and holds letters, " \
                                      "digits, _, . and - (at most 128 characters)"
    if kind == "type" and unit:
        return SCENE_SCHEMA, message, f"{key} is in {unit}"
    return SCENE_SCHEMA, message, "see schemas/scene.schema.json and docs/SCENES.md"


def _schema_diagnostics(errors: list[Any], where: _Where) -> list[Diagnostic]:
    """One diagnostic per key the schema refuses (a mesh path refused by two patterns is one
    problem), sorted by where it is written."""
    out: dict[tuple[Any, ...], Diagnostic] = {}
    for e in errors:
        path = tuple(e.absolute_path)
        code, message, hint = _schema_hint(e, path)
        ident = (path, code.code) if code is UNKNOWN_MESH else (path, message)
        out.setdefault(ident, where.diagnostic(code, message, path, hint))
    return sorted(out.values(), key=lambda d: (d.span.line, d.span.col, d.message))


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


def span_of_key(scene: str | Path | Mapping[str, Any] | None, path: tuple[Any, ...]) -> Span:
    """Where the key at `path` (e.g. ("objects",)) is written in the scene file `scene`, else the
    file's first line; no file for a scene that is a mapping or the ASM's."""
    if not isinstance(scene, str | Path):
        return NO_FILE
    loaded = load_yaml(read_bounded(str(scene), MAX_BYTES, "scene file"), str(scene))
    data = loaded.data if isinstance(loaded.data, Mapping) else {}
    return loaded.spans.at(path if path and path[0] in data else ())


def missing_objects(asm_data: Mapping[str, Any], states: list[Mapping[str, Any]],
                    scene: Mapping[str, Any]) -> tuple[list[str], list[str]]:
    """(the objects the task describes and its states act on (a state's `object`) that
    `scene` lacks, sorted; the scene's object names). A task that describes no object (the
    paper's Fig. 2) names none: its moves go relative to where the default box is."""
    described = {o.get("name") for o in (asm_data.get("environment") or {}).get("objects") or []}
    wanted = {p.get("object") for p in (s.get("params") or {} for s in states)} & described
    have = [str(o["name"]) for o in scene.get("objects") or []]
    return sorted(str(n) for n in wanted if n not in have), have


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
        raise SceneError.of(BAD_RUN_OPTION, f"noise must be a mapping of {', '.join(NOISE_KEYS)}",
                            hint="e.g. {'force': 0.1} (docs/SCENES.md, noise.*)")
    unknown = sorted(set(override) - set(NOISE_KEYS))
    if unknown:
        raise SceneError.of(BAD_RUN_OPTION, f"unknown noise {unknown[0]!r}",
                            hint=f"the noise keys are {', '.join(NOISE_KEYS)}")
    for key, value in override.items():
        if isinstance(value, bool) or not isinstance(value, int | float) \
                or not math.isfinite(value) or value < 0:
            raise SceneError.of(BAD_RUN_OPTION, f"noise {key} must be a number >= 0, not {value!r}",
                                hint="a finite standard deviation in the unit docs/SCENES.md gives it")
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
