"""Simulation stage: the pre-run check that a scene's movable bodies do not start inside each other.

Bodies that start inside each other make one `stepSimulation` slow without bound: the solver
builds one island of every overlapping pair and pushes them apart with large impulses, and
`--max-wall` cannot interrupt a tick (it is read between ticks). Measured on the CI-class
machine, the first tick of a pile of 200 boxes of 5 cm (5 x 5 x 8) takes 0.9 s when they just
touch, 12 s when each overlaps its neighbours by 0.1 mm, 45 s at 1 mm, 42 s at 2 mm, and over a
minute when they share one spot (the issue's 200 interpenetrating boxes). So `mpc run` refuses
a world whose bodies overlap by more than PENETRATION_TOLERANCE after it is built and before
its first tick (MPC705, naming the pairs).

The tolerance, 1 mm, is the resolution a scene is written at: bodies meant to touch (a box's
position is its centre, so stacked boxes sit at multiples of their height) overlap by less
than that when their positions are rounded to the millimetre, so a deeper overlap is a mistake
in the scene, not rounding. It bounds the first tick to what the 1 mm pile costs (about 45 s
at the limits of 200 objects and 200 obstacles the scene schema allows); smaller overlaps are
accepted.

What is checked: every pair of movable bodies (objects, and obstacles with a mass), and every
movable body against the static ones (the table, static obstacles; Bullet never solves
static-static pairs, so static walls may cross). A movable body inside a static one is pushed
out, not slowly, but fast: Bullet's contact solver recovers a penetration d at RECOVERY_RATE x d
(m/s; measured on the table at 240 Hz: 19.2/s for boxes and spheres of 0.15-2 kg at 5-20 mm,
18.1-18.8/s for a cylinder and the duck mesh, i.e. 0.08 of the depth per step), and
the body leaves the surface at that speed. It is accepted while the hop that throws it,
(RECOVERY_RATE d)^2 / 2g, stays within the scene resolution PENETRATION_TOLERANCE, so the body
stands where the scene says: d <= sqrt(2 g PENETRATION_TOLERANCE) / RECOVERY_RATE, 7.3 mm
(STATIC_TOLERANCE). Deeper, the body jumps (the duck at z = 0, 28 mm in, hops 13 mm), and a
body whose centre starts below the static body's middle is pushed through it: a box 20 cm
into the table fell through it; a 4 m box with no position (at the origin: a scene written in
centimetres) starts 1.85 m in and ended the run with "moves faster than 50 m/s". Pairs are
found from the bodies' AABBs (`getOverlappingObjects`), their depth from `getClosestPoints`
(negative distance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

PENETRATION_TOLERANCE = 0.001  # m; see the module docstring for how it was chosen
GRAVITY = 9.81  # m/s^2, the world's (mpc/sim/world/world.py)
RECOVERY_RATE = 0.08 * 240.0  # 1/s: Bullet's push-out speed per metre of penetration, at 240 Hz
# m: the deepest a movable body may start inside a static one (its push-out hop within 1 mm)
STATIC_TOLERANCE = math.sqrt(2.0 * GRAVITY * PENETRATION_TOLERANCE) / RECOVERY_RATE
TABLE = "the table"  # how the table is named in the diagnostic (no scene name has a space)
MAX_REPORTED = 5  # pairs named in one diagnostic


@dataclass(frozen=True)
class Overlap:
    """Two bodies (by scene name) that start `depth` metres inside each other."""

    first: str
    second: str
    depth: float


def interpenetrations(world: Any, tolerance: float = PENETRATION_TOLERANCE) -> list[Overlap]:
    """The pairs of movable bodies in `world` that overlap by more than `tolerance` metres,
    deepest first (then by name, so the order is deterministic)."""
    c = world.client
    names = {body: name for name, body in {**world.obstacles, **world.objects}.items()}
    movable = {b for b in names if c.getDynamicsInfo(b, -1)[0] > 0}
    found: list[Overlap] = []
    for body in sorted(movable):
        lo, hi = c.getAABB(body)
        for other, _link in c.getOverlappingObjects(lo, hi) or ():
            if other not in movable or other <= body:
                continue  # each movable pair once; static bodies and robot links are not checked
            depth = _depth(c, body, other)
            if depth > tolerance:
                first, second = sorted((names[body], names[other]))
                found.append(Overlap(first, second, depth))
    unique = {(o.first, o.second): o for o in found}
    return sorted(unique.values(), key=lambda o: (-o.depth, o.first, o.second))


def inside_static(world: Any, tolerance: float = STATIC_TOLERANCE) -> list[Overlap]:
    """The movable bodies in `world` that start more than `tolerance` metres inside a static
    one (the table, a static obstacle): Overlap(movable name, static name or TABLE, depth),
    deepest first, then by name."""
    c = world.client
    names = {body: name for name, body in {**world.obstacles, **world.objects}.items()}
    movable = {b for b in names if c.getDynamicsInfo(b, -1)[0] > 0}
    static = {b: n for b, n in names.items() if b not in movable}
    if world.table_id is not None:
        static[world.table_id] = TABLE
    found: list[Overlap] = []
    for body in sorted(movable):
        lo, hi = c.getAABB(body)
        for other in sorted({o for o, _link in c.getOverlappingObjects(lo, hi) or ()}):
            if other in static:
                depth = _depth(c, body, other)
                if depth > tolerance:
                    found.append(Overlap(names[body], static[other], depth))
    return sorted(found, key=lambda o: (-o.depth, o.first, o.second))


def describe_static(found: list[Overlap],
                    tolerance: float = STATIC_TOLERANCE) -> tuple[str, tuple[str, ...]]:
    """The message and notes of the diagnostic for movable bodies inside static ones."""
    worst = found[0]
    other = worst.second if worst.second == TABLE else f"'{worst.second}'"
    more = f" (and {len(found) - 1} more)" if len(found) > 1 else ""
    message = (f"'{worst.first}' starts {worst.depth * 1000:.0f} mm inside {other}{more}; a "
               f"movable body may start at most {tolerance * 1000:.1f} mm inside a static one "
               "(deeper, the push-out throws it)")
    notes = tuple(f"'{o.first}' in {o.second if o.second == TABLE else repr(o.second)}: "
                  f"{o.depth * 1000:.1f} mm" for o in found[:MAX_REPORTED])
    if len(found) > MAX_REPORTED:
        notes += (f"... {len(found) - MAX_REPORTED} more",)
    return message, notes


def _depth(c: Any, body: int, other: int) -> float:
    """How deep `body` and `other` are inside each other (0 when they are apart)."""
    return max((-p[8] for p in c.getClosestPoints(body, other, 0.0) or ()), default=0.0)


def describe(overlaps: list[Overlap],
             tolerance: float = PENETRATION_TOLERANCE) -> tuple[str, tuple[str, ...]]:
    """The message and notes of the diagnostic for `overlaps` (at least one)."""
    worst = overlaps[0]
    more = f" (and {len(overlaps) - 1} more pair{'s' if len(overlaps) > 2 else ''})" \
        if len(overlaps) > 1 else ""
    message = (f"'{worst.first}' and '{worst.second}' start {worst.depth * 1000:.0f} mm inside "
               f"each other{more}; bodies may overlap by at most {tolerance * 1000:.0f} mm")
    notes = tuple(f"'{o.first}' and '{o.second}': {o.depth * 1000:.1f} mm"
                  for o in overlaps[:MAX_REPORTED])
    if len(overlaps) > MAX_REPORTED:
        notes += (f"... {len(overlaps) - MAX_REPORTED} more",)
    return message, notes
