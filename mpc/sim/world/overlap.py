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

What is checked: every pair of movable bodies (objects, and obstacles with a mass). A movable
body may start inside a static one (the table, a static obstacle):
Bullet never solves static-static pairs and pushes a movable body out of a static one cheaply
(a mesh whose URDF origin is its centre, such as the duck at z = 0, starts 28 mm inside the
table and is out after one tick). Pairs are found from the bodies' AABBs
(`getOverlappingObjects`), their depth from `getClosestPoints` (negative distance).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

PENETRATION_TOLERANCE = 0.001  # m; see the module docstring for how it was chosen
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
