"""Simulation stage: the pre-run check that a scene's movable bodies do not start inside each other.

Bodies that start deeply inside each other make one `stepSimulation` unboundedly slow: the
solver builds one island of every overlapping pair and pushes them apart with large impulses
(50 coincident 5 cm boxes: 4 physics ticks took 22.6 s on the CI-class machine; 200 made one
tick take over a minute, which `--max-wall` cannot interrupt, since it is read between ticks).
So `mpc run` refuses such a scene after the world is built and before its first tick.

What is checked: every pair of bodies of which at least one is movable (objects and obstacles
with a mass); static bodies (the table, static obstacles) may overlap each other and movable
bodies, since Bullet never solves static-static pairs and pushes a movable body out of a static
one cheaply (a mesh whose URDF origin is its centre, such as the duck at z = 0, starts 28 mm
inside the table and pops out in one tick). Pairs are found from the bodies' AABBs
(`getOverlappingObjects`), and their depth from `getClosestPoints` (negative distance).

The tolerance, PENETRATION_TOLERANCE = 1 cm: measured on 50 boxes of 5 cm, the cost of the
first ticks does not change with overlaps from 1 mm to 20 mm (0.30-0.38 s for 4 ticks) and
explodes only when bodies nearly coincide (50 mm: 22.6 s); 1 cm stays well below that, and
well above what a hand-written scene produces by rounding its positions to the millimetre or
what resting contact leaves (under 1 mm).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

PENETRATION_TOLERANCE = 0.01  # m; see the module docstring for how it was chosen
MAX_REPORTED = 5  # pairs named in one diagnostic


@dataclass(frozen=True)
class Overlap:
    """Two bodies (by scene name) that start `depth` metres inside each other."""

    first: str
    second: str
    depth: float


def interpenetrations(world: Any, tolerance: float = PENETRATION_TOLERANCE) -> list[Overlap]:
    """The pairs of bodies in `world`, at least one movable, that overlap by more than
    `tolerance` metres, deepest first (then by name, so the order is deterministic)."""
    c = world.client
    names = _bodies(world)
    movable = {b for b in names if c.getDynamicsInfo(b, -1)[0] > 0}
    found: list[Overlap] = []
    for body in sorted(movable):
        lo, hi = c.getAABB(body)
        for other, _link in c.getOverlappingObjects(lo, hi) or ():
            if other == body or other not in names or (other in movable and other < body):
                continue  # each movable pair once; robot links are not scene bodies
            depth = _depth(c, body, other)
            if depth > tolerance:
                first, second = sorted((names[body], names[other]))
                found.append(Overlap(first, second, depth))
    unique = {(o.first, o.second): o for o in found}
    return sorted(unique.values(), key=lambda o: (-o.depth, o.first, o.second))


def _bodies(world: Any) -> dict[int, str]:
    names = {body: name for name, body in {**world.obstacles, **world.objects}.items()}
    if world.table_id is not None:
        names[world.table_id] = "the table"
    return names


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
