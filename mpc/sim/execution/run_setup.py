"""Simulation stage: what a run checks and builds before its first tick (the runner's setup):
the bundle verified, the run's options and limits, the scene and its noise, the robot model
(from where, and that it is the one the bundle was compiled for), the GUI camera.
"""

from __future__ import annotations

import hashlib
import math
import os
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from mpc import bundle as bundle_io
from mpc.diagnostics import (
    BAD_LIMIT,
    BAD_RUN_OPTION,
    NO_DISPLAY,
    ROBOT_MISMATCH,
    SCENE_MISSING_OBJECT,
    SCENE_OVERLAP,
    Diagnostic,
    DiagnosticError,
    Span,
)
from mpc.resources import data_dir
from mpc.sim.world import models
from mpc.sim.world import scene as scenes
from mpc.sim.world.world import World, pb
from mpc.strictload import MAX_DESCRIPTION_BYTES

WALL_FACTOR = 20.0  # the default wall-clock limit, in multiples of the simulated max_time


class RunError(DiagnosticError):
    """Input the runner cannot use (a bad bundle, scene, injection or option): its diagnostics."""


def verify_bundle(data: Any) -> dict[str, Any]:
    """The bundle, intact and meaning what the compiler writes (mpc.bundle_semantics), also
    one compiled in memory."""
    try:
        bundle_io.verify(data)
    except bundle_io.BundleError as err:
        raise RunError(err.diagnostics) from None
    return data


def model_root(data: Mapping[str, Any]) -> Path:
    """Where the bundle's model may be loaded from besides pybullet_data and MPC_MODEL_PATH: the
    folder of the user's description it was compiled from (`model.root`), but only while that
    folder still holds that very description (a file whose SHA-256 is the bundle's embodiment
    hash), so a re-sealed bundle cannot name a folder of its choosing; else the shipped folder."""
    root = (data.get("embodiment") or {}).get("description", {}).get("model", {}).get("root")
    digest = (data.get("embodiment") or {}).get("sha256")
    if isinstance(root, str) and isinstance(digest, str) and _holds_description(Path(root), digest):
        return Path(root)
    return data_dir("embodiments")


def _holds_description(folder: Path, digest: str) -> bool:
    try:
        candidates = sorted(folder.glob("*.yaml"))[:200] if folder.is_dir() else []
        return any(p.is_file() and p.stat().st_size <= MAX_DESCRIPTION_BYTES
                   and hashlib.sha256(p.read_bytes()).hexdigest() == digest for p in candidates)
    except OSError:
        return False


def make_robot(world: World, description: Mapping[str, Any], base: Path) -> Any:
    from mpc.sim.robot.robot import Robot

    model = description["model"]
    path = models.resolve(str(model["urdf"]), base, f"embodiment '{description.get('name')}'")
    expected = model.get("sha256")
    if expected:
        actual = hashlib.sha256(path.read_bytes()).hexdigest()
        if actual != expected:
            raise RunError.of(ROBOT_MISMATCH, f"the model {path.name} of embodiment "
                              f"'{description.get('name')}' differs from the one the bundle was "
                              f"compiled for (sha256 {actual[:12]}... != {str(expected)[:12]}...)",
                              hint="recompile the task")
    try:
        return Robot(world, description, base_dir=base)
    except (KeyError, ValueError, pb.error) as err:
        raise RunError.of(ROBOT_MISMATCH, f"cannot build the robot '{description.get('name')}' from "
                          f"the bundle: {err.args[0] if err.args else err}",
                          hint="check the description with 'mpc embodiment check FILE', then "
                               "recompile the task (mpc compile TASK --target NAME)") from None


def add_noise(robot: Any, noise: Mapping[str, float]) -> None:
    if robot.wrist_ft is not None and (noise["force"] or noise["torque"]):
        robot.wrist_ft.noise = np.array([noise["force"]] * 3 + [noise["torque"]] * 3)
    if robot.tactile is not None and noise["tactile"]:
        robot.tactile.noise = float(noise["tactile"])


def gui_camera(world: World, camera: Mapping[str, Any]) -> None:
    c = world.client
    c.configureDebugVisualizer(pb.COV_ENABLE_GUI, 0)
    c.resetDebugVisualizerCamera(cameraDistance=float(camera["distance"]),
                                 cameraYaw=float(camera["yaw"]),
                                 cameraPitch=float(camera["pitch"]),
                                 cameraTargetPosition=[float(v) for v in camera["target"]])


def check_wall(max_wall: Any) -> None:
    if max_wall is None:
        return
    if isinstance(max_wall, bool) or not isinstance(max_wall, int | float) or \
            not math.isfinite(max_wall) or max_wall <= 0:
        raise RunError.of(BAD_LIMIT, f"the wall-clock limit must be a positive number of "
                          f"seconds, not {max_wall!r}", hint="pass e.g. --max-wall 60, or leave "
                          f"it out for {WALL_FACTOR:g} x --max-time")


def check_options(seed: Any, max_time: Any, gui: bool) -> None:
    if gui and sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise RunError.of(NO_DISPLAY, "--gui needs a display (no DISPLAY is set)",
                          hint="run without --gui, or record a GIF with --record")
    if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed < 2 ** 64:
        raise RunError.of(BAD_RUN_OPTION, f"the seed must be a whole number from 0 to "
                                          f"{2 ** 64 - 1}, not {seed!r}",
                          hint="give --seed a whole number in ASCII digits, e.g. --seed 0")
    if not isinstance(max_time, int | float) or not math.isfinite(max_time) or max_time <= 0:
        raise RunError.of(BAD_RUN_OPTION, "the maximum time must be a positive number of seconds, "
                          f"not {max_time!r}", hint="give --max-time a finite number of simulated "
                          "seconds >= 0.1, e.g. --max-time 120 (the default)")


def _body_span(scene: Any, name: str, world_scene: Mapping[str, Any] | None,
               locate: Callable[[tuple[Any, ...]], Span] | None) -> Span:
    """Where the body `name` is written: in the scene file, else (the ASM's own environment,
    whose bodies keep the ASM's order) at its `position` in the task or bundle by `locate`."""
    where = scenes.span_of_body(scene, name)
    if where.file or locate is None:
        return where
    for group in ("objects", "obstacles"):
        for i, spec in enumerate((world_scene or {}).get(group) or []):
            if spec.get("name") == name:
                return locate(("environment", group, i, *(("position",) if "position" in spec
                                                          else ())))
    return where


def check_overlaps(world: World, scene: Any, source: str,
                   world_scene: Mapping[str, Any] | None = None,
                   locate: Callable[[tuple[Any, ...]], Span] | None = None) -> None:
    """Refuse a world whose movable bodies start inside each other, or inside a static body
    deeper than the push-out leaves them standing (mpc.sim.world.overlap). `locate` places a
    body of the ASM's own environment (no scene file) in the task or the bundle."""
    from mpc.sim.world import overlap

    diags = []
    found = overlap.interpenetrations(world)
    if found:
        message, notes = overlap.describe(found)
        where = _body_span(scene, found[0].first, world_scene, locate)
        diags.append(Diagnostic(SCENE_OVERLAP, message if where.file else f"{source}: {message}",
                                where, "move the bodies apart (a box's position is its centre; "
                                "stack bodies by their heights)", notes))
    inside = overlap.inside_static(world)
    if inside:
        message, notes = overlap.describe_static(inside)
        name = inside[0].first
        where = _body_span(scene, name, world_scene, locate)
        spec = next((o for group in ("objects", "obstacles")
                     for o in (world_scene or {}).get(group) or [] if o.get("name") == name), {})
        unplaced = f"'{name}' has no `position`, so it stands at the origin; " \
            if world_scene is not None and "position" not in spec else ""
        raise_by = ""
        position = spec.get("position")
        if inside[0].second == overlap.TABLE and isinstance(position, list | tuple) \
                and len(position) == 3:
            # the table's contact normal is vertical: the depth is how far it is sunk
            raise_by = (f"raise '{name}' by {inside[0].depth * 1000:.0f} mm (z = "
                        f"{float(position[2]) + inside[0].depth:.3f}) to rest it on the table, or ")
        diags.append(Diagnostic(SCENE_OVERLAP, message if where.file else f"{source}: {message}",
                                where, f"{unplaced}{raise_by}give '{name}' a position that stands it on the "
                                "surface (a box of height h: z = the surface's height + h / 2; a "
                                "mesh: see its URDF origin); positions and sizes are in metres",
                                notes))
    if diags:
        raise RunError(diags)


def check_scene_objects(data: Mapping[str, Any], world_scene: Mapping[str, Any], scene: Any,
                        source: str) -> None:
    """Refuse a scene (`--scene`, or a mapping) that holds objects but not one the task
    describes and one of its states acts on: the bundle plans with the task's description, so
    the run would grasp, push or carry at a pose where nothing is (MPC707, before the world is
    built). A scene with no object at all is a table without objects (docs/SCENES.md), given
    on purpose: every grasp closes on nothing (how the failure paths are exercised)."""
    if scene is None:
        return  # the bundle's own environment: every such object is in it (MPC111)
    missing, have = scenes.missing_objects(data["asm"], data["fsm"]["states"], world_scene)
    if not missing or not have:
        return
    listed = ", ".join(repr(n) for n in missing)
    there = ", ".join(repr(n) for n in have)
    message = (f"the scene has no object {listed}, which the task's states act on; "
               f"the scene holds {there}")
    where = scenes.span_of_key(scene, ("objects",))
    raise RunError(Diagnostic(
        SCENE_MISSING_OBJECT, message if where.file else f"{source}: {message}", where,
        f"name the scene's object {missing[0]!r} (under `objects:`, where the task says it is), "
        "or compile the task against the objects the scene holds"))


def check_recording(path: str | Path) -> Path:
    """The recording path when a GIF can be written there; DiagnosticError (an output code of
    mpc.diagnostics) otherwise. `run` calls it before it builds the world."""
    from mpc.fileio import check_output
    from mpc.sim.world.record import SUFFIXES

    return check_output(path, suffixes=SUFFIXES, what="recording")


def resolve_scene(asm: Mapping[str, Any], scene: Any, noise: Any,
                 seed: int) -> tuple[dict[str, Any], str, dict[str, float]]:
    """The scene to build (perturbed by the seeded object noise), its source, the noise."""
    try:
        world_scene, source = scenes.resolve(asm, scene)
        levels = scenes.noise_of(world_scene, noise)
    except scenes.SceneError as err:
        raise RunError(err.diagnostics) from None
    return scenes.perturb(world_scene, levels, seed), source, levels
