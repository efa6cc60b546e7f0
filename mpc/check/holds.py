"""Checks: a state that ends a grasp's hold on its object where nothing supports the object.

While the hand holds an object (the states a grasp's `success` or `grasp_stable` leads to,
along transitions on those events, up to the next grasp or release), two states end the hold:
a release (Eq. 5 opens the hand), and a move, push or slide whose `hand_shape` opens the hand
(`open`, `hook` or a preshape: wider than any grasp), which the motion commands as it starts,
so the hand lets go where the state is entered (a transport or place carries: it keeps the
grasp's shape whatever its `hand_shape`, the lowering's `hold`). MPC512 warns of
the second always (letting go is the release's: Eq. 5 opens the hand and backs off along the
approach, where a move drags the opening fingers over the object) and of either when the object
is known to be in the air there: the state the hold comes from (on every way in) is not a place
and has no `force_threshold` (those stop on contact with what is below the object) and its last
waypoint is higher above the support than the object is tall, by more than HOLD_TOLERANCE. The
tool point (the grasp centre, docs/DESIGN.md "Frames") is within the object wherever a top or
side grasp holds it, so its bottom is at least the tool's height less its full height above the
support: a warning is never for an object resting on something. The support under the tool is
the highest known object or obstacle top whose footprint holds it (its extents at its
orientation), else the surface where the tool is over it, else nothing (the object falls off
the surface's edge); the default table, top at z = 0, without a `surface`."""

from __future__ import annotations

from collections.abc import Iterator

from mpc.asm.model import Asm, EnvObject, State
from mpc.check.paths import _point, _size, _waypoints
from mpc.diagnostics import HOLD_ENDS_UNSUPPORTED, Diagnostic
from mpc.lower.geometry import extent_turned

# m: a waypoint counts as reached within the arms' `position_tolerance` (5 mm on every shipped
# robot): a tool that high above where the object would rest may still be resting it
HOLD_TOLERANCE = 0.005
KEEPS = ("success", "grasp_stable")   # events after which the hand still holds its object
MOTIONS = ("move", "push", "slide")   # the arm motions that do not hold (their hand_shape acts)


def opens(shape: object) -> bool:
    """Whether a hand shape is wider than any grasp: open, hook or a preshape."""
    return isinstance(shape, str) and (shape in ("open", "hook") or shape.endswith("_preshape"))


def _extent(obj: EnvObject, direction: tuple[float, float, float]) -> float | None:
    size = _size(obj)
    if size is None:
        return None
    try:
        return extent_turned(obj.shape, size, obj.orientation, direction)
    except (IndexError, TypeError, ValueError, ZeroDivisionError):
        return None


def _top_under(obj: EnvObject, x: float, y: float) -> float | None:
    """The top (m) of `obj` when its footprint holds (x, y), else None."""
    ex, ey, ez = (_extent(obj, d) for d in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))
    if ex is None or ey is None or ez is None or _point({"position": list(obj.position)}) is None:
        return None
    c = obj.position
    if abs(x - c[0]) <= ex / 2 and abs(y - c[1]) <= ey / 2:
        return float(c[2]) + ez / 2
    return None


def _support(asm: Asm, held: EnvObject, x: float, y: float) -> float | None:
    """The height (m) that would hold the object under (x, y); None: nothing known does."""
    env = asm.environment
    tops = [t for o in (*env.objects, *env.obstacles) if o is not held
            for t in [_top_under(o, x, y)] if t is not None]
    surface = env.surface
    if surface is None:
        tops.append(0.0)   # the default table (docs/DESIGN.md): top at z = 0, large
    else:
        pos, size = surface.get("position"), surface.get("size")
        try:
            height = float(surface.get("height", 0.0))
            inside = not pos or not size or all(
                abs(v - float(pos[i])) <= float(size[i]) / 2 for i, v in enumerate((x, y)))
        except (TypeError, ValueError, IndexError):
            height, inside = 0.0, True
        if inside:
            tops.append(height)
    return max(tops) if tops else None


def _holding(asm: Asm) -> dict[str, dict[str, tuple[State, set[str]]]]:
    """Per state entered while a grasp holds its object: the grasp's name to (the grasp, the
    states it is entered from while holding)."""
    by_name = {s.name: s for s in asm.states}
    out: dict[str, dict[str, tuple[State, set[str]]]] = {}
    for grasp in (s for s in asm.states if s.type == "grasp"):
        frontier, seen = [grasp.name], {grasp.name}
        while frontier:
            node = frontier.pop()
            for t in asm.transitions:
                if t.origin != node or t.destination not in by_name or not t.event_types or \
                        not set(t.event_types) <= set(KEEPS):
                    continue
                nxt = by_name[t.destination]
                if nxt.type == "grasp" or nxt.terminal:
                    continue
                out.setdefault(nxt.name, {}).setdefault(grasp.name, (grasp, set()))[1].add(node)
                ends = nxt.type == "release" or (nxt.type in MOTIONS and opens(
                    nxt.params.get("hand_shape")))
                if nxt.name not in seen and not ends:
                    seen.add(nxt.name)
                    frontier.append(nxt.name)
    return out


def _in_the_air(asm: Asm, held: EnvObject, before: State) -> str | None:
    """How high above its support the object is when `before` ends, when that is known."""
    if before.type in ("place", "grasp") or before.params.get("force_threshold") is not None:
        return None
    points = _waypoints(before)
    last = points[-1] if points else None
    height = _extent(held, (0.0, 0.0, 1.0))
    if last is None or height is None:
        return None
    support = _support(asm, held, last[0], last[1])
    if support is None:
        return (f"'{before.name}' leaves it at ({last[0]:g}, {last[1]:g}), where nothing known "
                "is under it")
    gap = last[2] - height - support
    if gap <= HOLD_TOLERANCE:
        return None
    return (f"'{before.name}' leaves the tool at z = {last[2]:g}, so its bottom is at least "
            f"{gap * 100:.3g} cm above what is under it (z = {support:g})")


def hold_rules(asm: Asm) -> Iterator[Diagnostic]:
    """MPC512 (warning) per state that ends a hold on a known object where it falls, or
    opens the hand in an arm motion."""
    by_name = {s.name: s for s in asm.states}
    for name, grasps in _holding(asm).items():
        state = by_name[name]
        opening = state.type in MOTIONS and opens(state.params.get("hand_shape"))
        if not opening and state.type != "release":
            continue
        for grasp, froms in grasps.values():
            held = asm.environment.object(grasp.params.get("object"))
            if held is None:
                continue
            airs = [_in_the_air(asm, held, by_name[f]) for f in sorted(froms)]
            air = airs[0] if airs and all(a is not None for a in airs) else None
            if air is None and not opening:
                continue
            how = (f"{state.type} '{name}' opens the hand (hand_shape "
                   f"'{state.params.get('hand_shape')}') on '{held.name}', which grasp "
                   f"'{grasp.name}' holds" if opening else
                   f"release '{name}' lets go of '{held.name}', which grasp '{grasp.name}' holds")
            where = (f": {air}, so it falls" if air is not None else
                     ": a move lets go of it while the arm moves on")
            fix = (f"put '{held.name}' down first (a place, or a transport down to its support "
                   "with `force_threshold`)" if air is not None else "")
            hint = ("; ".join(p for p in (
                fix, "let go with a release state (it opens the hand and backs off)"
                if opening else "", "drop the `hand_shape` from the motion (it keeps the grasp's)"
                if opening else "") if p) or fix)
            yield Diagnostic(HOLD_ENDS_UNSUPPORTED, how + where, state.span, hint)
            break
