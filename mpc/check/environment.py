"""Checks: environment meshes resolve inside pybullet_data, by the scene's own resolver, so
`mpc validate` refuses what `mpc run` would (an absolute or `../` path, a link out); objects
that start below the surface, and approaches that bring the hand up from under an object."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping, Sequence
from functools import lru_cache
from typing import Any

from mpc.asm.model import Asm, EnvObject
from mpc.diagnostics import (
    APPROACH_FROM_BELOW,
    BELOW_SURFACE,
    Diagnostic,
    DiagnosticError,
    Severity,
)

# m: how far below the surface an object's underside may start. The run's own bound (MPC705,
# mpc/sim/world/overlap.py): deeper, Bullet's push-out throws the object higher than the 1 mm
# a scene is written at. Kept here as the number (7.3 mm) so `validate` loads no physics.
SINK_TOLERANCE = 0.0073
# |a_z| at or above which an approach is from above or below (within about 45 degrees of
# vertical): the compiler's own bound (mpc.lower.geometry.TOP_APPROACH)
UPRIGHT = 0.7
# m: an object whose underside is this near the surface stands on it (a scene rounds its
# positions to the millimetre; the run accepts SINK_TOLERANCE inside it)
ON_SURFACE = 0.01
MAX_SIZE = 5.0  # m: the schema's bound on a size (schemas/asm.schema.json)
DEFAULT_SURFACE_HEIGHT = 0.0  # the default scene's table top (mpc/asm/defaults.py)


def mesh_rules(asm: Asm) -> Iterator[Diagnostic]:
    """A diagnostic (MPC704) for each mesh object or obstacle whose URDF is not in pybullet_data."""
    for group in ("objects", "obstacles"):
        for i, obj in enumerate(getattr(asm.environment, group)):
            mesh = obj.data.get("mesh")
            if obj.shape == "mesh" and isinstance(mesh, str):
                yield from _mesh(asm, (group, i), obj.name, mesh)


def _mesh(asm: Asm, at: tuple[str, int], name: str, mesh: str) -> Iterator[Diagnostic]:
    from mpc.sim.world.scene import mesh_path  # the resolver `mpc run` uses

    try:
        mesh_path(mesh)
    except DiagnosticError as err:
        d = err.diagnostics[0]
        yield Diagnostic(d.code, f"{at[0][:-1]} '{name}': {d.message}",
                         asm.spans.at(("environment", *at, "mesh")), d.hint)


def _half_height(obj: EnvObject) -> float | None:
    """Half the object's vertical extent (m) at its orientation; None for a mesh (its geometry
    may sit anywhere about its URDF origin) or a malformed size (the schema says so)."""
    size = obj.data.get("size")
    if not isinstance(size, Sequence) or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in size):
        return None
    if any(not 0 < v <= MAX_SIZE for v in size):
        return None  # out of the schema's range (MPC203 says so, in metres): no second error
    roll, pitch = (math.radians(a) for a in obj.orientation[:2])
    # the body's axes' z components (the third row of Rz(yaw) Ry(pitch) Rx(roll))
    zx, zy, zz = -math.sin(pitch), math.cos(pitch) * math.sin(roll), math.cos(pitch) * math.cos(roll)
    if obj.shape == "box" and len(size) == 3:
        return 0.5 * (abs(zx) * size[0] + abs(zy) * size[1] + abs(zz) * size[2])
    if obj.shape == "cylinder" and len(size) == 2:
        return abs(zz) * size[1] / 2 + size[0] * math.sqrt(max(0.0, 1.0 - zz * zz))
    if obj.shape == "sphere" and len(size) == 1:
        return float(size[0])
    return None


@lru_cache(maxsize=64)
def mesh_depth(mesh: str, scale: float, position: tuple[float, ...],
               orientation: tuple[float, ...], surface: tuple[float, ...]) -> float | None:
    """How deep (m) a mesh object placed as the ASM places it starts inside the table, measured
    as `mpc run` measures it before its first tick (mpc/sim/world/overlap.py: the deepest of
    pybullet's closest points, a negative distance, between the body and the table), against
    the table the run builds (mpc/sim/world/world.py: a TABLE_THICKNESS slab of the surface's
    size, its top at the surface's height). `surface` is (x, y, size x, size y, height). A
    mesh's geometry may sit anywhere about its URDF origin, so its size alone cannot say it: the
    model is loaded once in a DIRECT client (cached). None when the model does not load (MPC704
    says why)."""
    from mpc.sim.world.scene import SceneError, mesh_path
    from mpc.sim.world.world import TABLE_THICKNESS, _quiet_stdout, pb, quat_from_degrees

    try:
        path = mesh_path(mesh)
    except SceneError:
        return None
    x, y, sx, sy, height = surface
    client = pb.connect(pb.DIRECT)
    try:
        half = [sx / 2, sy / 2, TABLE_THICKNESS / 2]
        table = pb.createMultiBody(0.0, pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half,
                                                                physicsClientId=client),
                                   -1, [x, y, height - half[2]], physicsClientId=client)
        with _quiet_stdout():  # URDF warnings are printed from C; stdout may carry JSON
            body = pb.loadURDF(path, list(position), quat_from_degrees(list(orientation)),
                               globalScaling=scale, physicsClientId=client)
        points = pb.getClosestPoints(body, table, 0.0, physicsClientId=client) or ()
        return max((-p[8] for p in points), default=0.0)
    except pb.error:
        return None
    finally:
        pb.disconnect(client)


def _surface_box(surface: Any) -> tuple[float, ...]:
    """(x, y, size x, size y, height) of the table the run builds for the ASM's surface (the
    World's defaults where it gives none)."""
    s = surface if isinstance(surface, Mapping) else {}

    def numbers(key: str, default: list[float]) -> list[float]:
        v = s.get(key, default)
        ok = isinstance(v, Sequence) and len(v) >= 2 and all(
            isinstance(c, int | float) and not isinstance(c, bool) for c in v[:2])
        return [float(c) for c in v[:2]] if ok else default

    h = s.get("height", DEFAULT_SURFACE_HEIGHT)
    height = float(h) if isinstance(h, int | float) and not isinstance(h, bool) else 0.0
    return (*numbers("position", [0.3, 0.5]), *numbers("size", [1.0, 1.0]), height)


def _mesh_sunk(asm: Asm, i: int, obj: EnvObject, which: str, level: Severity) -> Diagnostic | None:
    """MPC205 for a mesh object that starts deeper in the table than the run accepts."""
    scale = obj.data.get("scale", 1.0)
    mesh = obj.data.get("mesh")
    if not isinstance(mesh, str) or not isinstance(scale, int | float) or isinstance(scale, bool):
        return None
    depth = mesh_depth(mesh, float(scale), tuple(obj.position), tuple(obj.orientation),
                       _surface_box(asm.environment.surface))
    if depth is None or depth <= SINK_TOLERANCE:
        return None
    z = obj.position[2] + depth
    return Diagnostic(
        BELOW_SURFACE, f"object '{obj.name}' (mesh {mesh}) starts {depth * 1000:.0f} mm inside "
        f"{which}, its URDF origin at z = {obj.position[2]:g} m; the run refuses more than "
        f"{SINK_TOLERANCE * 1000:.1f} mm (MPC705)",
        asm.spans.at(("environment", "objects", i, "position")),
        f"a mesh's position is its URDF origin, and its geometry may sit off it: z = {z:.4f} "
        f"rests '{obj.name}' on the surface (measured from its model as the run measures it)",
        severity=level)


def surface_rules(asm: Asm) -> Iterator[Diagnostic]:
    """MPC205 for an object whose underside starts more than SINK_TOLERANCE below the surface
    (z up from the surface: the task frame); MPC206 for an approach within 45 degrees of
    straight up (the hand moves along `approach`, so it comes up from under the object). Errors
    where the task decides: it describes its surface (the run builds it) and the object stands
    on it (or starts below it); warnings where the scene decides: no surface in the task (the
    table is the default scene's, top at 0, or the `--scene`'s), or an object above the
    surface (what it stands on is the scene's)."""
    surface = asm.environment.surface
    own = isinstance(surface, Mapping)  # the run builds it, at height 0 unless it says
    given = surface.get("height", DEFAULT_SURFACE_HEIGHT) if isinstance(surface, Mapping) else None
    height = float(given) if isinstance(given, int | float) and not isinstance(given, bool) \
        else DEFAULT_SURFACE_HEIGHT
    level = Severity.ERROR if own else Severity.WARNING
    which = f"the surface (its top at z = {height:g} m)" if own else \
        f"the default scene's table (its top at z = {height:g} m)"
    for i, obj in enumerate(asm.environment.objects):
        if obj.shape == "mesh":
            sunk = _mesh_sunk(asm, i, obj, which, level)
            if sunk is not None:
                yield sunk
                continue
        half = _half_height(obj)
        bottom = obj.position[2] - (half or 0.0)
        if half is not None and bottom < height - SINK_TOLERANCE:
            yield Diagnostic(
                BELOW_SURFACE, f"object '{obj.name}' starts {(height - bottom) * 1000:.0f} mm "
                f"below {which}: its centre is at z = {obj.position[2]:g} m",
                asm.spans.at(("environment", "objects", i, "position")),
                f"positions are in the task frame, z up from the surface: z = "
                f"{height + half:g} stands '{obj.name}' on it (its centre, half its height up)",
                severity=level)
            continue
        a = obj.approach
        norm = math.sqrt(sum(c * c for c in a))
        on_surface = half is not None and bottom <= height + ON_SURFACE
        if norm > 0 and a[2] / norm >= UPRIGHT:
            through = f"through {which} it stands on" if on_surface else \
                "through whatever it stands on (an obstacle or object of the scene)"
            yield Diagnostic(
                APPROACH_FROM_BELOW, f"the approach ({', '.join(f'{v:g}' for v in a)}) of "
                f"'{obj.name}' brings the hand up from under it, {through}",
                asm.spans.at(("environment", "objects", i, "approach")),
                "the approach is the direction the hand moves: 0 0 -1 comes down from above, "
                "0 1 0 from the side (from -y)",
                severity=level if on_surface else Severity.WARNING)
