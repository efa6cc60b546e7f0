"""Lowering: the open hand's roll about the approach axis, chosen to clear known obstacles.

A hand that comes down open beside a wall lands a jaw (a finger) on it when its roll about the
approach axis points the opening at the wall. The ASM describes its obstacles and objects, and
the robot model gives the open hand's shape, so the factory scores each roll a grasp allows by
the clearance (m) between the hand's links, swept along the approach from the stand-off to the
grasp pose, and every known solid other than the grasped object; it keeps the default roll when
that clears, else takes the roll that keeps the most clearance (note MPC506), and warns when no
roll clears (MPC505). docs/DESIGN.md, Frames, describes the rule.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

from mpc.asm.model import Environment, EnvObject
from mpc.diagnostics import JAWS_BLOCKED, ROLL_FOR_CLEARANCE, Diagnostic
from mpc.lower import geometry

if TYPE_CHECKING:
    from mpc.lower.params import Build

RESOLUTION = 0.005  # m: spacing of the points sampled in each hand box (the clearance's error)
TOUCH = 0.005  # m: a clearance under the arm's position tolerance (5 mm) may touch: "blocked"
MARGIN = TOUCH + RESOLUTION  # m: a roll whose clearance is at least this clears for certain
TIE = 0.001  # m: clearances this close are equal (a half-turned roll of a symmetric hand)
STEP = 15  # degrees between the candidate rolls of a round object (cylinder, sphere, mesh)
# the closing hand is checked at this many shapes on its way from open to closed: a finger of
# the widest open hand (the BH8-282's pads 19 cm apart, each travelling about 8 cm to a 3 cm
# object) moves 1 cm between two, half the thinnest obstacle the tests describe (a 2 cm wall)
CLOSING_STAGES = 8


@dataclass(frozen=True)
class Solid:
    """A known body the hand must not meet: a box, cylinder (z axis) or sphere in the task frame."""

    name: str
    shape: str
    centre: tuple[float, float, float]
    rotation: tuple[tuple[float, ...], ...]  # rows: task frame -> the solid's frame is R^T
    size: tuple[float, ...]


def solids(env: Environment, skip: str | None, surface: bool) -> list[Solid]:
    """The environment's obstacles and objects except `skip` (the grasped object; meshes are
    left out: no extents), and the supporting surface as a slab when `surface` (side grasps)."""
    out = []
    for o in (*env.obstacles, *env.objects):
        size = tuple(float(v) for v in (o.data.get("size") or ()))
        if o.name == skip or o.shape not in ("box", "cylinder", "sphere") or not size:
            continue
        out.append(Solid(o.name, o.shape, o.position, _matrix(
            geometry.quat_from_euler_deg(o.orientation)), size))
    top = env.surface
    if surface and top is not None:
        (x, y), (sx, sy) = top.get("position", (0.0, 0.0)), top.get("size", (2.0, 2.0))
        h = float(top.get("height", 0.0))
        out.append(Solid("the surface", "box", (float(x), float(y), h - 0.05),
                         ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
                         (float(sx), float(sy), 0.1)))
    return out


def _matrix(q: Sequence[float]) -> tuple[tuple[float, ...], ...]:
    x, y, z, w = q
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
            (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
            (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)))


def _points(boxes: Sequence[tuple[Sequence[float], Sequence[float]]], sweep: float) -> Any:
    """Points (tool frame, N x 3) filling each hand box extended by `sweep` against the
    approach (tool -z: where the hand was on its way down), RESOLUTION apart."""
    import numpy as np

    chunks = []
    for low, high in boxes:
        lo = np.array(low, float) - (0.0, 0.0, max(sweep, 0.0))
        hi = np.array(high, float)
        axes = [np.linspace(a, b, max(2, math.ceil((b - a) / RESOLUTION) + 1))
                for a, b in zip(lo, hi, strict=True)]
        chunks.append(np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3))
    return np.concatenate(chunks) if chunks else np.zeros((0, 3))


def _distance(points: Any, solid: Solid) -> Any:
    """Signed distance (m) from each task-frame point to the solid (negative inside)."""
    import numpy as np

    local = (points - np.array(solid.centre)) @ np.array(solid.rotation)
    if solid.shape == "sphere":
        return np.linalg.norm(local, axis=1) - solid.size[0]
    if solid.shape == "cylinder":
        half = np.array([solid.size[0], 0.5 * solid.size[1]])
        q = np.abs(np.stack([np.hypot(local[:, 0], local[:, 1]), local[:, 2]], 1)) - half
    else:
        q = np.abs(local) - 0.5 * np.array(solid.size[:3])
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
    return outside + np.minimum(q.max(axis=1), 0.0)


def clearance(points: Any, position: Sequence[float], quat: Sequence[float],
              bodies: Sequence[Solid]) -> tuple[float, str | None]:
    """The smallest distance (m) between the hand (tool-frame `points`) at the pose and any of
    `bodies`, and the nearest body's name (inf, None without bodies)."""
    import numpy as np

    if not bodies or len(points) == 0:
        return math.inf, None
    world = points @ np.array(_matrix(quat)).T + np.array(position, float)
    gaps = [(float(_distance(world, s).min()), s.name) for s in bodies]
    return min(gaps)


def rolls(quat: Sequence[float], approach: Sequence[float], obj: EnvObject) -> list[list[float]]:
    """The candidate tool orientations: `quat` turned about the approach axis by the rolls a
    grasp of `obj` allows, `quat` first. A box is grasped across a face: quarter turns (only
    half turns from above when its horizontal extents differ: across the narrower one, as
    geometry.grasp_orientations chose); a round object at any roll (STEP degrees apart)."""
    extents = geometry.horizontal_extents(obj.shape, obj.data.get("size") or (),
                                           obj.orientation)
    # straight down only: a tilted hand turned off its horizontal closing (grasp_orientations)
    # would close along a slope
    top = geometry.vertical(approach)
    if obj.shape == "box":
        square = extents is not None and abs(extents[0] - extents[1]) <= geometry.TIE
        angles = [0, 90, 180, 270] if square or not top else [0, 180]
    elif top:
        angles = list(range(0, 360, STEP))
    else:
        angles = [0, 90, 180, 270]
    return [_turned(quat, approach, a) for a in angles]


def _turned(quat: Sequence[float], axis: Sequence[float], degrees: float) -> list[float]:
    """`quat` rotated by `degrees` about the task-frame `axis`."""
    if degrees == 0:
        return list(quat)
    ux, uy, uz = geometry._norm(axis)
    h = math.radians(degrees) / 2.0
    s = math.sin(h)
    a = (ux * s, uy * s, uz * s, math.cos(h))
    b = quat
    q = (a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
         a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
         a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
         a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2])
    if q[3] < 0:
        q = (-q[0], -q[1], -q[2], -q[3])
    return geometry._round(q)


@dataclass(frozen=True)
class Choice:
    """The roll chosen for one pose: its orientation and clearance (m), and the default's.

    `traps`: the closing fingers come nearer a solid than the open hand does and within
    MARGIN of it: a solid between a finger and the object, which that finger would squeeze
    instead (the BH8-282 opening beyond a wall the object leans on closes F3 on the wall's far
    face, and the wall holds the object against the other fingers until a lift drags it out)."""

    quat: list[float]
    gap: float
    nearest: str | None
    default_gap: float
    worst_gap: float
    traps: bool = False
    default_traps: bool = False

    @property
    def changed(self) -> bool:
        return ((self.gap > self.default_gap and self.default_gap < MARGIN)
                or (self.default_traps and not self.traps))

    @property
    def blocked(self) -> bool:
        return self.gap < TOUCH


def closing_clearance(stages: Sequence[Any], position: Sequence[float], quat: Sequence[float],
                      bodies: Sequence[Solid], target: Solid) -> tuple[float, str | None]:
    """The clearance (m) the closing hand keeps from `bodies`: its shapes on the way from open
    to closed (tool-frame points, in order) up to the first that reaches the grasped `target`
    (the fingers stop on it there), each at the grasp pose."""
    import numpy as np

    best: tuple[float, str | None] = (math.inf, None)
    for points in stages:
        best = min(best, clearance(points, position, quat, bodies))
        world = points @ np.array(_matrix(quat)).T + np.array(position, float)
        if float(_distance(world, target).min()) <= 0.0:
            break
    return best


def _score(points: Any, position: Sequence[float], quat: Sequence[float],
           bodies: Sequence[Solid], closing: Sequence[Any],
           target: Solid | None) -> tuple[float, str | None, bool]:
    """(clearance, nearest solid, traps) of one roll: the open hand swept to the pose and,
    with a `target`, the hand closing on it there."""
    gap, near = clearance(points, position, quat, bodies)
    if target is None or not closing:
        return gap, near, False
    shut, shut_near = closing_clearance(closing, position, quat, bodies, target)
    traps = shut < min(gap, MARGIN) - TIE
    return (shut, shut_near, traps) if shut < gap else (gap, near, traps)


def choose(boxes: Sequence[tuple[Sequence[float], Sequence[float]]], sweep: float,
           position: Sequence[float], candidates: Sequence[Sequence[float]],
           bodies: Sequence[Solid],
           comfort: Callable[[list[list[float]]], list[float]] | None = None,
           closing: Sequence[Any] = (), target: Solid | None = None) -> Choice | None:
    """Score each candidate orientation (the first is the default) by the clearance of the
    hand swept by `sweep` m to `position` and, with a `target`, of the hand closing on it there
    (`closing`: its shapes on the way, closing_clearance); the default while it clears by
    MARGIN, else the best: a roll that traps no solid (Choice.traps) before one that does, and
    of those within TIE of the most clearance, the one `comfort` picks (the arm's least motion
    from home), else the first. None with nothing to score (no hand boxes or no solids)."""
    if not boxes or not bodies or not candidates:
        return None
    points = _points(boxes, sweep)
    candidates = [list(q) for q in candidates]
    scored = [_score(points, position, q, bodies, closing, target) for q in candidates]
    gap0, near0, traps0 = scored[0]
    worst = min(g for g, _, _ in scored)
    if gap0 >= MARGIN:
        return Choice(list(candidates[0]), gap0, near0, gap0, worst)
    free = not all(t for _, _, t in scored)
    pool = [k for k, (_, _, t) in enumerate(scored) if not (free and t)]
    top = max(scored[k][0] for k in pool)
    equal = [k for k in pool if scored[k][0] >= top - TIE]
    best = equal[0] if comfort is None else candidates.index(
        comfort([list(candidates[k]) for k in equal]))
    gap, near, traps = scored[best]
    return Choice(list(candidates[best]), gap, near, gap0, worst, traps, traps0)


# --- the factory's use: one state's open hand at one pose ------------------------------------


def open_shape(b: Build) -> str | None:
    """The concrete shape the hand is open in during the state: a grasp's preshape (the hand
    arrives in it), a state's own `hand_shape` when it is `open` or a preshape, `open` for an
    object-relative move that names none (the hand may be open); None for a closed hand."""
    emb = b.embodiment
    name = b.state.params.get("hand_shape") or b.hand_shape_hint or b.defaults.get("hand_shape")
    if b.state.type == "grasp":
        pre = f"{str(name or 'open').removesuffix('_preshape')}_preshape"
        pre = _resolve(emb, pre) or "open"
        return pre if b.shape_overrides.get(pre) not in emb.shapes else b.shape_overrides[pre]
    if name is None:
        return "open" if not b.path else None
    concrete = _resolve(emb, str(name))
    if concrete is not None and b.shape_overrides.get(concrete) in emb.shapes:
        concrete = b.shape_overrides[concrete]   # the shape a lowering hook gives the object
    return concrete if concrete and (concrete == "open" or concrete.endswith("_preshape")) else None


def closing_stages(b: Build, shape: str) -> list[Any]:
    """The moving links of the hand (tool-frame points; the palm and every link that keeps its
    place are the open hand's) on the way from the open `shape` to the grasp shape it closes
    into (`X` for `X_preshape`, `closed` for `open`), at CLOSING_STAGES shapes."""
    from mpc.lower import reach

    grasp = _resolve(b.embodiment, shape.removesuffix("_preshape")) if shape.endswith(
        "_preshape") else "closed"
    if grasp is None or grasp == shape:
        return []
    emb = b.embodiment
    key = (emb.name, emb.file, emb.sha256, shape, grasp)
    if key not in _STAGES:  # the same for every state of every task: once per process
        _STAGES[key] = moving_stages(reach.hand_boxes(emb, shape), [
            reach.hand_boxes(emb, shape, grasp, k / CLOSING_STAGES)
            for k in range(1, CLOSING_STAGES + 1)])
    return _STAGES[key]


_STAGES: dict[tuple[str, ...], list[Any]] = {}


def moving_stages(open_boxes: Sequence[Any], stages: Sequence[Sequence[Any]]) -> list[Any]:
    """Each stage's points of the link boxes that differ from the open hand's."""
    return [_points([box for box, was in zip(boxes, open_boxes, strict=True) if box != was],
                    0.0) for boxes in stages if boxes]


def _resolve(emb: Any, name: str) -> str | None:
    seen: set[str] = set()
    while name not in emb.shapes:
        if name in seen or name not in emb.fallbacks:
            return None
        seen.add(name)
        name = emb.fallbacks[name]
    return name


def pick(b: Build, obj: EnvObject, position: Sequence[float], quat: list[float],
         sweep: float, *, waypoint: bool = False) -> list[float] | None:
    """The orientation for the open hand at `position` (the default `quat`, or the roll that
    clears known solids better), with its note or warning added to the state's diagnostics.
    For a path's waypoint (`waypoint`) None unless some roll would meet a solid (the hand then
    keeps its current orientation, as documented)."""
    from mpc.lower import reach

    shape = open_shape(b)
    if shape is None or not b.kinematic:
        return None if waypoint else quat
    bodies = solids(b.environment, obj.name, surface=not geometry.from_above(obj.approach))
    target = next(iter(solids(Environment(objects=(obj,)), None, surface=False)), None)
    if target is not None:  # the object where the hand grasps it (a push may have moved it)
        target = replace(target, centre=tuple(float(v) for v in position))
    choice = choose(reach.hand_boxes(b.embodiment, shape), sweep, position,
                    fitting(b, shape, obj, rolls(quat, obj.approach, obj)), bodies,
                    lambda qs: reach.comfortable(b.embodiment, position, qs),
                    closing=closing_stages(b, shape), target=target)
    if choice is None or (waypoint and choice.worst_gap >= MARGIN):
        return None if waypoint else quat
    narrower = None
    if choice.blocked:
        # a preshape move before a grasp, whichever way it names where it goes (a path's last
        # waypoint, or `object` with or without `distance`: approach.grasp_pose): the grasp
        # after it descends to this pose in the same preshape, so the hook's clearing shape
        # is chosen here for both
        if waypoint or b.grasp_after is not None:
            other = _clearing(b, shape, position, quat, sweep, choice)
            if other is not None:
                return other
        end = None if waypoint else _stops_short(b, obj, position, sweep)
        if end is not None:   # a move that stops at its stand-off: the hand is open there
            stop = choose(reach.hand_boxes(b.embodiment, shape), end[1], end[0],
                          fitting(b, shape, obj, rolls(quat, obj.approach, obj)), bodies,
                          lambda qs: reach.comfortable(b.embodiment, end[0], qs))
            if stop is None or not stop.blocked:   # the roll as the grasp pose's, no MPC505
                return choice.quat if choice.changed and not choice.traps else quat
            position, choice = end[0], stop
        narrower = narrowing_clears(b, shape, position, rolls(quat, obj.approach, obj), sweep,
                                    bodies, target)
    _report(b, shape, position, choice, waypoint, narrower)
    turn = (choice.changed or waypoint) and (not choice.blocked or not choice.traps)
    return choice.quat if turn else (None if waypoint else quat)


def _stops_short(b: Build, obj: EnvObject, centre: Sequence[float],
                 sweep: float) -> tuple[list[float], float] | None:
    """Where a move to `obj` given a `distance` and followed by no grasp (the hand stays open
    there, not descending to `centre`) stops, and how far (m) along the approach its open
    hand is checked swept: from the free stand-off the grasp pose is checked swept from
    (`sweep`) down to its own stand-off (`b.stops_at`, set where params._stand_off_waypoint
    places it); None for any other state. A move without `distance` stops at the robot's
    stand-off, chosen after the grasp pose (reachable_stand_off): checked at the grasp pose."""
    if b.stops_at is None or b.grasp_after is not None:
        return None
    return (geometry.stand_off(list(centre), obj.approach, b.stops_at),
            max(0.0, sweep - b.stops_at))


def keep_roll(b: Build, obj: EnvObject, position: Sequence[float], quat: list[float],
              sweep: float) -> None:
    """A preshape move's last waypoint given an orientation: the roll is the user's, and the
    move and the grasp after it take the hook's clearing shape (`_clearing`) when the grasp's
    preshape at that roll meets a known solid (as `pick` scores it: swept, then closing) and
    the clearing shape at that same roll clears it by MARGIN; else nothing changes (the grasp
    warns MPC505 where its preshape meets it)."""
    from mpc.lower import reach

    shape = open_shape(b)
    if b.grasp_after is None or b.grasp_obj is None or shape is None or not b.kinematic:
        return
    bodies = solids(b.environment, obj.name, surface=not geometry.from_above(obj.approach))
    target = next(iter(solids(Environment(objects=(obj,)), None, surface=False)), None)
    if target is not None:
        target = replace(target, centre=tuple(float(v) for v in position))
    choice = choose(reach.hand_boxes(b.embodiment, shape), sweep, position, [quat], bodies,
                    closing=closing_stages(b, shape), target=target)
    if choice is not None and choice.blocked:
        _clearing(b, shape, position, quat, sweep, choice, fixed=True)


def _clearing(b: Build, shape: str, position: Sequence[float], quat: list[float],
              sweep: float, blocked: Choice, *, fixed: bool = False) -> list[float] | None:
    """A move before a grasp (`b.grasp_after`) whose open hand in `shape`, the grasp's
    preshape, meets a known solid at every roll (`blocked`): the roll at which the lowering
    hook's alternative preshape (`b.clearing`, uji: the two-finger pinch) clears every solid
    by MARGIN, the open hand swept and closing as `choose` scores it, about the grasp object's
    approach. The move then takes that preshape and the grasp after it the alternative's grasp
    shape (`b.chosen`, passed on by the translator), so the hand never changes shape beside the
    solid; None (MPC505 then) when the alternative does not clear either. `fixed`: only at
    the roll `quat` (a waypoint's own orientation, keep_roll)."""
    from mpc.lower import reach

    obj, alt = b.grasp_obj, b.clearing.get(shape)
    if obj is None or alt is None or alt not in b.embodiment.shapes:
        return None
    bodies = solids(b.environment, obj.name, surface=not geometry.from_above(obj.approach))
    target = next(iter(solids(Environment(objects=(obj,)), None, surface=False)), None)
    if target is not None:
        target = replace(target, centre=tuple(float(v) for v in position))
    choice = choose(reach.hand_boxes(b.embodiment, alt), sweep, position,
                    [quat] if fixed else rolls(quat, obj.approach, obj), bodies,
                    lambda qs: reach.comfortable(b.embodiment, position, qs),
                    closing=closing_stages(b, alt), target=target)
    if choice is None or choice.gap < MARGIN:
        return None
    closes = [k for k, v in b.clearing.items() if not k.endswith("_preshape")]
    b.chosen = {shape: alt, **{k: b.clearing[k] for k in closes}}
    b.chosen_reason = (
        f"in '{shape}' the open hand {_gap_text(blocked.gap)} '{blocked.nearest}' "
        + ("at the waypoint's orientation" if fixed else "at every roll about the approach")
        + f"; in '{alt}' it clears it by {choice.gap * 1000:.0f} mm")
    b.shape_overrides = {**b.shape_overrides, shape: alt}
    b.shape_reasons = {**b.shape_reasons, shape: b.chosen_reason}
    return choice.quat


def narrowing_clears(b: Build, shape: str, position: Sequence[float],
                     candidates: Sequence[Sequence[float]], sweep: float,
                     bodies: Sequence[Solid], target: Solid | None) -> bool:
    """Whether a smaller pregrasp opening would clear every solid: at some candidate roll, the
    hand part way from the open `shape` to its grasp shape (one of the CLOSING_STAGES shapes of
    `closing_stages`: the narrowed preshapes a `pregrasp_size` gives) whose fingers do not yet
    reach the grasped `target` (a narrower opening than the object is no pregrasp), swept along
    the approach as the open hand is and then closing on to the target, clears them by MARGIN.
    False for a hand whose overlap with the solid does not shrink as it closes: uji's F1 and F2
    knuckles, 5 cm apart across the closing axis, beside a wall the box leans on."""
    import numpy as np

    from mpc.lower import reach

    grasp = _resolve(b.embodiment, shape.removesuffix("_preshape")) if shape.endswith(
        "_preshape") else "closed"
    if grasp is None or grasp == shape:
        return False
    stages = [reach.hand_boxes(b.embodiment, shape, grasp, k / CLOSING_STAGES)
              for k in range(1, CLOSING_STAGES + 1)]
    if not all(stages):
        return False
    still = [_points(boxes, 0.0) for boxes in stages]
    moving = moving_stages(reach.hand_boxes(b.embodiment, shape), stages)   # the fingers
    for q in candidates:
        rot, at = np.array(_matrix(q)).T, np.array(position, float)
        gaps = []   # each stage's clearance at the grasp pose, up to the first on the target
        for points, fingers in zip(still, moving, strict=True):
            if target is not None and len(fingers) and \
                    float(_distance(fingers @ rot + at, target).min()) <= 0.0:
                break
            gaps.append(clearance(points, position, q, bodies)[0])
        for k in range(len(gaps)):
            if min(gaps[k:]) >= MARGIN and \
                    clearance(_points(stages[k], sweep), position, q, bodies)[0] >= MARGIN:
                return True
    return False


def fitting(b: Build, shape: str, obj: EnvObject,
            candidates: list[list[float]]) -> list[list[float]]:
    """The candidate rolls at which `obj` passes between the open hand's pads (its extent
    across the closing direction under the opening: opening.py), the default (the first)
    always kept: a roll turned for clearance that closed the Melfa's 68 mm jaws along a 15 cm
    bottle's height would land them on it (MPC350 then)."""
    from mpc.lower import opening

    span = opening.opening(b.embodiment, shape)
    if span is None:
        return candidates
    axis = geometry._unit(b.embodiment.data["hand"].get("closing_axis") or (0.0, 1.0, 0.0))

    def fits(q: list[float]) -> bool:
        width = opening.extent_across(obj, geometry._closing_of(q, axis))
        return width is None or width < span

    return candidates[:1] + [q for q in candidates[1:] if fits(q)]


def _blocked_hint(b: Build, choice: Choice, narrower: bool | None) -> str:
    """MPC505's help: a smaller pregrasp_size only where a narrower opening clears the solid
    (narrowing_clears), else what can: the object farther from it, another hand shape."""
    grasp = "the grasp" if b.state.type != "grasp" else "the state"
    solid = f"'{choice.nearest}'"
    if narrower:
        return (f"give {grasp} a smaller pregrasp_size (a narrower opening clears {solid}), "
                f"move the object farther from {solid}, or push it away from it first")
    return (f"a smaller pregrasp_size does not clear {solid} (opened no wider than the object "
            f"the hand still meets it; it needs {max(MARGIN - choice.gap, 0.0) * 1000:.0f} mm "
            f"more room there): move the object farther from {solid} or push it away first, or "
            f"give {grasp} a hand_shape whose open fingers keep clear of it")


def _gap_text(gap: float) -> str:
    mm = round(abs(gap) * 1000)
    return f"reaches {mm} mm into" if gap < 0 else f"comes within {mm} mm of"


def _report(b: Build, shape: str, position: Sequence[float], choice: Choice,
            waypoint: bool, narrower: bool | None = None) -> None:
    at = ", ".join(f"{v:g}" for v in position)
    if choice.blocked:
        then = (": a finger would close on it instead of the object" if choice.traps else
                ": it would land on it" + ("; it takes the roll at which no finger closes on "
                                           "it" if choice.default_traps else ""))
        b.diagnostics.append(Diagnostic(
            JAWS_BLOCKED, f"in {b.where} the hand, open in '{shape}' at ({at}), "
            f"{_gap_text(choice.gap)} '{choice.nearest}' at every roll about the approach"
            f"{then}", b.state.span,
            _blocked_hint(b, choice, narrower)))
    elif waypoint:
        b.diagnostics.append(Diagnostic(
            ROLL_FOR_CLEARANCE, f"{b.where}: its waypoint at ({at}) has no orientation and the "
            f"hand, open in '{shape}', could meet '{choice.nearest}' there: it takes the roll "
            f"about the approach that clears it by {choice.gap * 1000:.0f} mm", b.state.span,
            "give the waypoint an orientation to choose the roll yourself"))
    elif choice.changed:
        b.diagnostics.append(Diagnostic(
            ROLL_FOR_CLEARANCE, f"{b.where}: the hand, open in '{shape}' at ({at}), is turned "
            f"about the approach so that it clears '{choice.nearest}' by "
            f"{choice.gap * 1000:.0f} mm (the default roll: {choice.default_gap * 1000:.0f} mm)",
            b.state.span, "give the object an orientation (yaw) to choose the roll yourself"))
