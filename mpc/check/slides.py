"""Checks: a slide (Eq. 6) that cannot start on its object, or whose drag would tip it over.

A slide comes straight down from where the hand is until it feels the object (Sec. 4.5, Fig.
9(a): "from the starting position with a hook preshape, the arm moves down until it touches the
object"): started anywhere else it comes down `max_press` (25 cm) onto nothing and fails,
"nothing under the hand" (user10's t03_slide_then_grasp, the slide as the first state: 12.6 s
on uji, the Panda and the iiwa). MPC510 warns where the start is known not to be over the
object: the slide is the initial state (the hand starts at its home), or the one state a
`success` leads here from ends beside the object's top (its last waypoint outside the top's
footprint, or below the top) or goes to another object.

Dragged by the hand's friction on its top, the object tips over its leading bottom edge when
that friction's moment beats the one of the load on its base (Coulomb, moments about that
edge): sliding, the surface's friction on the base is mu (W + N) (W its weight, N the press),
the hand's drag on the top, at the object's height h, is the same, and the base's normal force
W + N must then act at mu h + e N / (W + N) ahead of the centre (e: how far ahead of the centre
the hand presses), which must lie within the base, at most `a` (half the object's extent along
the slide) ahead. N / (W + N) < 1, so mu h + e <= a keeps it upright. The hand is put over the
object by a move whose end is within the arm's position tolerance (PRESS_OFFSET) of its centre:
MPC511 warns when mu h + PRESS_OFFSET > a (user10's t03b tile, 5 x 5 x 4 cm on the default
frictions, mu h = 0.64 x 4 cm = 2.56 cm against a = 2.5 cm: the Panda's press 2.8 mm ahead of
the centre tipped it 43 degrees and the hand slid off it). mu is the product of the object's
and the surface's `friction` (each 0.8 unless given), as the simulated contact's."""

from __future__ import annotations

import math
from collections.abc import Iterator

from mpc.asm.defaults import DEFAULT_FRICTION
from mpc.asm.model import Asm, EnvObject, State
from mpc.check.paths import _point, _size, _waypoints
from mpc.diagnostics import SLIDE_NOT_OVER_OBJECT, SLIDE_TIPS_OBJECT, Diagnostic
from mpc.lower.geometry import extent_along

# m: the stand-off move that puts the hand over the object ends within the arm's position
# tolerance of its centre (`position_tolerance` of transport: 5 mm on every shipped robot)
PRESS_OFFSET = 0.005


def _number(value: object, default: float) -> float:
    ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
    return float(value) if ok else default


def _half(obj: EnvObject, direction: tuple[float, float, float]) -> float | None:
    size = _size(obj)
    if size is None:
        return None
    try:
        return extent_along(obj.shape, size, obj.orientation[2], direction, obj.orientation)
    except (IndexError, TypeError, ValueError, ZeroDivisionError):
        return None


def _over(obj: EnvObject, point: tuple[float, float, float]) -> bool | None:
    """Whether `point` lies above the object's top, within its footprint (None: unknown)."""
    hx, hy, hz = (_half(obj, d) for d in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))
    if hx is None or hy is None or hz is None:
        return None
    c = obj.position
    return abs(point[0] - c[0]) <= hx and abs(point[1] - c[1]) <= hy and point[2] > c[2] + hz


def _start_problem(asm: Asm, state: State, obj: EnvObject,
                   origins: dict[str, set[str]], by_name: dict[str, State]) -> str | None:
    """Why the slide's hand is known not to start over `obj`, or None."""
    if state.name == asm.initial:
        return "it is the initial state (the hand starts at the robot's home)"
    found = origins.get(state.name, set())
    before = by_name.get(next(iter(found))) if len(found) == 1 else None
    if before is None:
        return None
    points = _waypoints(before)
    if points:
        last = points[-1]
        if last is None or _over(obj, last) is not False:
            return None
        return (f"'{before.name}' leaves the hand at ({last[0]:g}, {last[1]:g}, {last[2]:g}), "
                f"not over '{obj.name}''s top")
    named = before.params.get("object")
    if before.type in ("move", "transport") and isinstance(named, str) and named != obj.name:
        return f"'{before.name}' goes to '{named}', not to '{obj.name}'"
    return None


def slide_rules(asm: Asm) -> Iterator[Diagnostic]:
    """MPC510 and MPC511 (warnings) per slide of a known object."""
    origins: dict[str, set[str]] = {}
    for t in asm.transitions:
        if "success" in t.event_types:
            origins.setdefault(t.destination, set()).add(t.origin)
    by_name = {s.name: s for s in asm.states}
    surface = asm.environment.surface or {}
    for state in asm.states:
        if state.type != "slide":
            continue
        obj = asm.environment.object(state.params.get("object"))
        if obj is None:
            continue
        problem = _start_problem(asm, state, obj, origins, by_name)
        if problem is not None:
            yield Diagnostic(
                SLIDE_NOT_OVER_OBJECT,
                f"slide '{state.name}' comes straight down onto '{obj.name}' from where the "
                f"hand is, but {problem}: it would press on nothing", state.span,
                f"move the hand over '{obj.name}' first: a move with `object: {obj.name}` and "
                "a `distance` (its stand-off above it) whose success leads to the slide")
        points = _waypoints(state)
        target = points[-1] if points else None
        if target is None or _point({"position": list(obj.position)}) is None:
            continue
        dx, dy = target[0] - obj.position[0], target[1] - obj.position[1]
        if math.hypot(dx, dy) < 1e-9:
            continue
        n = math.hypot(dx, dy)
        a = _half(obj, (dx / n, dy / n, 0.0))
        hz = _half(obj, (0.0, 0.0, 1.0))
        if a is None or hz is None:
            continue
        mu = (_number(obj.data.get("friction"), DEFAULT_FRICTION)
              * _number(surface.get("friction"), DEFAULT_FRICTION))
        if mu * 2.0 * hz + PRESS_OFFSET <= a:
            continue
        yield Diagnostic(
            SLIDE_TIPS_OBJECT,
            f"slide '{state.name}' may tip '{obj.name}' over: dragged from its top with the "
            f"surface's friction {mu:.2f}, an object {2 * hz * 100:.3g} cm high stays upright "
            f"only with more than friction x height + {PRESS_OFFSET * 1000:.0f} mm (the press's "
            f"offset) = {(mu * 2 * hz + PRESS_OFFSET) * 100:.3g} cm of base ahead of its centre "
            f"along the slide; it has {a * 100:.3g} cm", state.span,
            f"slide '{obj.name}' along a longer side, give it or the surface a lower "
            "`friction` if they are slipperier than that, or push it at its base instead")
