"""Checks: a straight-line motion (a `guarded` or `constrained` move, transport or push) whose
tool point, between two of its waypoints, runs through a known obstacle of the environment.

The tool point is the grasp centre between the fingertips (docs/DESIGN.md, Frames), inside the
hand: where the line it moves along enters an obstacle's solid, the hand (and whatever it holds)
meets the obstacle, whatever its shape, so the check needs no robot and warns of nothing the run
could get past (measured: the box of tests/golden/validate/path_through_obstacle.yaml, carried
at z = 0.12 m across a 15 cm wall, stopped 17 cm short on the Panda, "waypoint 0 not reached
... blocked by contact"). The hand's
own extent and the held object's are not added: a line that clears an obstacle by less may
still touch it, and this check says nothing of it. A state with `force_threshold` is skipped:
a force stop is success, so a path into a wall may be meant (README, "a push with
force_threshold whose path runs through a wall succeeds"). A `free` movement goes in joint
space, not along the line, and is skipped too.

A segment starts at the state's previous waypoint, or, for its first, at the last waypoint of
the one state a `success` transition leads from (when exactly one does and it has a path);
otherwise the start is not known here (a stand-off relative to an object, the home pose) and
only the state's own segments are checked."""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from typing import Any

from mpc.asm.model import Asm, EnvObject, State
from mpc.diagnostics import PATH_THROUGH_OBSTACLE, Diagnostic
from mpc.frames import object_axes

STRAIGHT = ("guarded", "constrained")
MOVING = ("move", "transport", "push")
SAMPLE = 0.001  # m: the step along a segment at which a cylinder is tested (a scene's resolution)
INSIDE = 1e-6  # m: a line that only grazes a face is not through the solid


def _point(w: Any) -> tuple[float, float, float] | None:
    p = w.get("position") if isinstance(w, dict) else None
    if (isinstance(p, Sequence) and len(p) == 3
            and all(isinstance(v, int | float) and not isinstance(v, bool) for v in p)):
        return (float(p[0]), float(p[1]), float(p[2]))
    return None


def _waypoints(state: State) -> list[tuple[float, float, float] | None]:
    path = state.params.get("path")
    return [_point(w) for w in path] if isinstance(path, list) else []


def _local(obj: EnvObject, q: Sequence[float]) -> tuple[float, float, float]:
    """A task-frame point in the obstacle's own frame (its centre, its axes)."""
    d = [q[i] - obj.position[i] for i in range(3)]
    ax, ay, az = object_axes(obj.orientation)
    return (sum(ax[k] * d[k] for k in range(3)), sum(ay[k] * d[k] for k in range(3)),
            sum(az[k] * d[k] for k in range(3)))


def _size(obj: EnvObject) -> list[float] | None:
    size = obj.data.get("size")
    if isinstance(size, Sequence) and all(
            isinstance(v, int | float) and not isinstance(v, bool) and v > 0 for v in size):
        return [float(v) for v in size]
    return None


def _box_hit(a: Sequence[float], b: Sequence[float], half: Sequence[float]) -> bool:
    """Whether segment a-b (box frame) enters the box of half extents `half` (slab method)."""
    t0, t1 = 0.0, 1.0
    for i in range(3):
        d = b[i] - a[i]
        lo, hi = -half[i] + INSIDE, half[i] - INSIDE
        if abs(d) < 1e-12:
            if not lo < a[i] < hi:
                return False
            continue
        u, v = (lo - a[i]) / d, (hi - a[i]) / d
        t0, t1 = max(t0, min(u, v)), min(t1, max(u, v))
        if t0 >= t1:
            return False
    return True


def through(obj: EnvObject, a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether the segment a-b (task frame) passes through the obstacle's solid."""
    size = _size(obj)
    if size is None:
        return False  # a mesh (no size here) or a malformed one (the schema says so)
    la, lb = _local(obj, a), _local(obj, b)
    if obj.shape == "box" and len(size) == 3:
        return _box_hit(la, lb, [s / 2 for s in size])
    if obj.shape == "sphere" and len(size) == 1:
        d = [lb[i] - la[i] for i in range(3)]
        dd = sum(c * c for c in d) or 1e-12
        t = max(0.0, min(1.0, -sum(la[i] * d[i] for i in range(3)) / dd))
        return math.dist([la[i] + t * d[i] for i in range(3)], (0, 0, 0)) < size[0] - INSIDE
    if obj.shape == "cylinder" and len(size) == 2:
        radius, half = size[0] - INSIDE, size[1] / 2 - INSIDE
        steps = max(1, math.ceil(math.dist(la, lb) / SAMPLE))
        for k in range(steps + 1):
            q = [la[i] + (lb[i] - la[i]) * k / steps for i in range(3)]
            if abs(q[2]) < half and math.hypot(q[0], q[1]) < radius:
                return True
    return False


def _start(state: State, origins: dict[str, set[str]],
           by_name: dict[str, State]) -> tuple[float, float, float] | None:
    """The last waypoint of the one state a success leads here from, if it has one."""
    found = origins.get(state.name, set())
    if len(found) != 1:
        return None
    before = by_name.get(next(iter(found)))
    points = _waypoints(before) if before is not None else []
    return points[-1] if points else None


def _fmt(p: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:g}" for v in p) + ")"


def path_rules(asm: Asm) -> Iterator[Diagnostic]:
    """MPC508 (warning) per straight segment that runs through a known obstacle."""
    obstacles = asm.environment.obstacles
    if not obstacles:
        return
    origins: dict[str, set[str]] = {}
    for t in asm.transitions:
        if "success" in t.event_types:
            origins.setdefault(t.destination, set()).add(t.origin)
    by_name = {s.name: s for s in asm.states}
    for state in asm.states:
        if (state.type not in MOVING or state.params.get("movement") not in STRAIGHT
                or "force_threshold" in state.params):
            continue
        points = _waypoints(state)
        if not points or any(p is None for p in points):
            continue
        start = _start(state, origins, by_name)
        segments = [(start, points[0], 0)] if start is not None else []
        segments += [(points[k - 1], points[k], k) for k in range(1, len(points))]
        for a, b, k in segments:
            hit = next((o for o in obstacles if through(o, a, b)), None)
            if hit is None:
                continue
            top = hit.position[2] + (_size(hit) or [0, 0, 0])[-1] / (1 if hit.shape == "sphere" else 2)
            yield Diagnostic(
                PATH_THROUGH_OBSTACLE,
                f"{state.type} state '{state.name}' ({state.params.get('movement')}) moves the "
                f"tool in a straight line from {_fmt(a)} to {_fmt(b)}, through obstacle "
                f"'{hit.name}' (its top at z = {top:.3g} m): the hand would meet it",
                state.spans.at(("states", state.index, "path", k, "position")),
                f"raise the waypoints above '{hit.name}' by more than the hand and what it holds "
                "reach below the tool point, add a waypoint over or around it, or give the state "
                "a force_threshold if the contact is meant (a force stop is success)")
            break  # one diagnostic per state: its first blocked segment
