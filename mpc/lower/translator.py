"""Lowering: the translator (Sec. 3.2), embodiment independent.

It walks the ASM, keeps the book, asks the factory for one state or one event at a time and
builds the FSM, then asserts the translation rules:
  - each ASM state corresponds to exactly one FSM state;
  - each ASM transition corresponds to exactly one FSM transition;
  - each abstract event is represented by one or more concrete conditions (detectors).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from mpc.asm.defaults import environment_or_default
from mpc.asm.model import Asm, Environment, EnvObject, SpanTable, State
from mpc.asm.vocabulary import ARM_MOTIONS, CARRYING
from mpc.diagnostics import MOVED_OBJECT_AMBIGUOUS, Diagnostic
from mpc.lower.factory import Factory, MappedState, StateContext, span_data

Position = tuple[float, float, float]
PASS_THROUGH = ("grasp", "release")  # states that leave the tool about where it entered


class TranslationError(AssertionError):
    """The FSM broke a translation rule: a bug in mpc, not in the input."""


def translate(asm: Asm, factory: Factory) -> tuple[dict[str, Any], list[Diagnostic]]:
    """The embodiment-specific FSM of `asm` and every diagnostic the factory raised."""
    diags: list[Diagnostic] = []
    entries = entry_positions(asm)
    kinematic = bool((asm.data.get("environment") or {}).get("objects"))
    environment = environment_of(asm)
    if kinematic:
        environment = boxed_meshes(environment)
    held = held_objects(asm, environment)
    shapes = held_shapes(asm, environment)
    slid, ambiguous = slid_objects(asm, environment, held, entries)
    diags += ambiguous
    before = preshape_moves(asm)
    by_name = {s.name: s for s in asm.states}
    mapped_states: dict[str, MappedState] = {}
    # the moves before a grasp first: the shapes they choose to clear a solid are the grasp's
    for state in sorted(asm.states, key=lambda s: s.name not in before):
        grasp = by_name.get(before.get(state.name, ""))
        overrides, reason = _overrides(state, asm, mapped_states, before)
        ctx = StateContext(slid.get(state.name, environment), asm.spans, entries.get(state.name),
                           held.get(state.name), kinematic, shapes.get(state.name),
                           grasp_after=grasp, overrides=overrides, override_reason=reason)
        mapped_states[state.name] = factory.map_state(state, ctx)
    states = []
    for state in asm.states:
        mapped = mapped_states[state.name]
        diags += mapped.diagnostics
        states.append(_fsm_state(state, mapped))
    transitions = []
    for t in asm.transitions:
        events = []
        for event in t.events:
            mapped_event, problems = factory.map_event(event, t, environment)
            diags += problems
            events.append(mapped_event or _unmapped_event(event.type, event.span))
        transitions.append({"index": t.index, "origin": t.origin, "destination": t.destination,
                            "span": span_data(t.span), "events": events})
    fsm = {"initial": asm.initial, "states": states, "transitions": transitions}
    check_rules(asm, fsm)
    return fsm, diags


def preshape_moves(asm: Asm) -> dict[str, str]:
    """move -> grasp, for each `move` state whose every `success` transition leads to that one
    grasp state: the hand arrives there in the grasp's preshape (when the move names it), so
    the move's roll and shape are chosen for the grasp's object (jaws.pick)."""
    by_name = {s.name: s for s in asm.states}
    after: dict[str, set[str]] = {}
    for t in asm.transitions:
        if t.origin in by_name and any(e.type == "success" for e in t.events):
            after.setdefault(t.origin, set()).add(t.destination)
    return {name: next(iter(to)) for name, to in after.items()
            if by_name[name].type == "move" and len(to) == 1
            and getattr(by_name.get(next(iter(to))), "type", None) == "grasp"}


def _overrides(state: State, asm: Asm, mapped: dict[str, MappedState],
               before: dict[str, str]) -> tuple[dict[str, str] | None, str | None]:
    """The shapes a grasp takes instead of its own because the preshape moves before it chose
    them (MappedState.chosen): only when every state with a transition into the grasp is such a
    move and all chose the same."""
    if state.type != "grasp":
        return None, None
    origins = {t.origin for t in asm.transitions if t.destination == state.name}
    if not origins or any(before.get(o) != state.name or o not in mapped for o in origins):
        return None, None
    chosen = [(tuple(sorted(mapped[o].chosen.items())), mapped[o].chosen_reason)
              for o in sorted(origins)]
    if not chosen[0][0] or any(c[0] != chosen[0][0] for c in chosen):
        return None, None
    return dict(chosen[0][0]), chosen[0][1]


def boxed_meshes(environment: Environment) -> Environment:
    """The environment the factory plans with: a mesh object or obstacle is known by the
    bounding box of its model where the ASM puts it (`reach.mesh_box`: centre, extents, yaw 0),
    a box to every planning rule (stand-offs, pregrasp size, jaw and reach checks), since its
    geometry need not sit on its URDF's origin (the duck's lies 2.6 cm off it, and the
    parallel grippers closed beside it). The scene a run builds keeps the ASM's own mesh.

    A movable object's box whose bottom the ASM puts below the surface (its URDF's origin
    placed too low: random_urdfs/012's geometry reaches 4.9 cm below it) is planned resting on
    the surface, where the physics puts it at the first ticks (the surface's contact pushes it
    out along its normal, up): planned 1.9 cm into the table, the Melfa's and the Panda's
    guarded descents met it 15 mm above their waypoint and timed out."""
    if not any(o.shape == "mesh" for o in (*environment.objects, *environment.obstacles)):
        return environment
    from dataclasses import replace

    from mpc.lower import reach

    surface = environment.surface
    floor = None if not surface else float(surface.get("height", 0.0))

    def boxed(obj: EnvObject, movable: bool) -> EnvObject:
        if obj.shape != "mesh":
            return obj
        box = reach.mesh_box(str(obj.data.get("mesh")), float(obj.data.get("scale", 1.0)),
                             tuple(obj.position), tuple(obj.orientation))
        if box is None:
            return obj
        centre, size = box
        lift = 0.0
        if movable and floor is not None and _over(surface, centre) and \
                centre[2] - size[2] / 2 < floor:
            lift = round(floor + size[2] / 2, 4) - centre[2]
            centre = [centre[0], centre[1], round(floor + size[2] / 2, 4)]
        # where the model itself stands (raised with its box), for the rules that need its
        # shape, not its box (approach.finger_depth)
        origin = {"position": [*obj.position[:2], round(obj.position[2] + lift, 9)],
                  "orientation": list(obj.orientation)}
        data = {**obj.data, "shape": "box", "size": size, "position": centre,
                "orientation": [0.0, 0.0, 0.0], "mesh_origin": origin}
        return replace(obj, shape="box", data=data)

    return replace(environment, objects=tuple(boxed(o, True) for o in environment.objects),
                   obstacles=tuple(boxed(o, False) for o in environment.obstacles))


def _over(surface: Any, point: list[float]) -> bool:
    """Whether `point` lies over the surface's rectangle (its centre `position`, `size`)."""
    pos, size = surface.get("position"), surface.get("size")
    if not pos or not size:
        return True
    return all(abs(float(point[i]) - float(pos[i])) <= float(size[i]) / 2 for i in range(2))


def environment_of(asm: Asm) -> Environment:
    """The ASM's environment, or DESIGN.md's default one when it names no object."""
    data = environment_or_default(dict(asm.data))
    if data is asm.data.get("environment"):
        return asm.environment
    return Asm.from_data({"states": [], "environment": data}, SpanTable(asm.file)).environment


def _fsm_state(state: State, mapped: MappedState) -> dict[str, Any]:
    return {
        "name": state.name,
        "asm_state": state.name,
        "primitive": state.type,
        "span": span_data(state.span),
        "terminal": state.type if state.terminal else None,
        "controller": mapped.controller,
        "implementation": mapped.implementation,
        "params": mapped.params,
        "sensors": mapped.sensors,
    }


def _unmapped_event(kind: str, span: Any) -> dict[str, Any]:
    # Stands in for an event the factory could not map (already an error): keeps the FSM 1:1.
    return {"event": kind, "span": span_data(span), "combine": "all", "detectors": []}


def check_rules(asm: Asm, fsm: dict[str, Any]) -> None:
    """Raise TranslationError unless `fsm` keeps the translation rules for `asm`."""
    states, transitions = fsm["states"], fsm["transitions"]
    if [s["asm_state"] for s in states] != [s.name for s in asm.states]:
        raise TranslationError("each ASM state must correspond to exactly one FSM state")
    if [t["index"] for t in transitions] != [t.index for t in asm.transitions]:
        raise TranslationError("each ASM transition must correspond to exactly one FSM transition")
    for fsm_t, asm_t in zip(transitions, asm.transitions, strict=True):
        if (fsm_t["origin"], fsm_t["destination"]) != (asm_t.origin, asm_t.destination):
            raise TranslationError(f"FSM transition {asm_t.index} does not link its ASM origin")
        if [e["event"] for e in fsm_t["events"]] != [e.type for e in asm_t.events]:
            raise TranslationError(f"FSM transition {asm_t.index} lost or reordered an event")


def conditions_complete(fsm: dict[str, Any]) -> bool:
    """Every abstract event has one or more concrete detectors (true of every compiled FSM)."""
    return all(e["detectors"] for t in fsm["transitions"] for e in t["events"])


# --- book-keeping: which object the hand holds in a state ------------------------------------


def held_objects(asm: Asm, environment: Environment) -> dict[str, str]:
    """The object a transport, place or release carries when every grasp before it names the same one.

    Each grasp labels the states it reaches before the next grasp or release; a state reached
    from grasps of different objects is left unlabelled (the factory then uses its default).
    """
    def label(grasp: State) -> str | None:
        obj = environment.object(grasp.params.get("object"))
        return None if obj is None else obj.name
    return _grasp_labels(asm, label)


def held_shapes(asm: Asm, environment: Environment) -> dict[str, str]:
    """The hand shape (the ASM's `hand_shape`, as written) of the grasp that took the object a
    transport, place or release carries, when every grasp before it (of a known object) asks
    for the same one: a release opens back along that grasp's preshape."""
    def label(grasp: State) -> str | None:
        if environment.object(grasp.params.get("object")) is None:
            return None
        shape = grasp.params.get("hand_shape")
        return shape if isinstance(shape, str) else ""  # "": the grasp controller's default
    return _grasp_labels(asm, label)


def _grasp_labels(asm: Asm, label: Callable[[State], str | None]) -> dict[str, str]:
    """Per carrying state, the one label (`label` of a grasp, None: no label) of every grasp
    that reaches it before the next grasp or release."""
    by_name = {s.name: s for s in asm.states}
    succs: dict[str, set[str]] = {name: set() for name in by_name}
    for t in asm.transitions:
        if t.origin in by_name and t.destination in by_name:
            succs[t.origin].add(t.destination)
    labels: dict[str, set[str]] = {}
    for grasp in (s for s in asm.states if s.type == "grasp"):
        value = label(grasp)
        if value is None:
            continue
        seen, frontier = {grasp.name}, [grasp.name]
        while frontier:
            node = frontier.pop()
            for nxt in succs[node]:
                if nxt not in seen and by_name[nxt].type != "grasp":
                    seen.add(nxt)
                    labels.setdefault(nxt, set()).add(value)
                    if by_name[nxt].type != "release":
                        frontier.append(nxt)
    return {name: next(iter(values)) for name, values in labels.items()
            if len(values) == 1 and by_name[name].type in CARRYING}


# --- book-keeping: where a slide left its object --------------------------------------------


def slid_objects(asm: Asm, environment: Environment, held: dict[str, str],
                 entries: dict[str, Position] | None = None
                 ) -> tuple[dict[str, Environment], list[Diagnostic]]:
    """Per state that names an object (`object`, or the one a grasp before it took) which a
    slide or a push before it moved, the environment with that object where it left it, at its
    own height. A slide's target is where its object should end (Eq. 6 drags it there along
    the surface), so it is planned at the target's x and y. A push whose end is known
    (`_pushed_to`: no `force_threshold`, a straight path from a known entry) moves it by the
    hand's travel less the gap between the hand and the object's near face. Every way from
    the initial state to the state must agree: where one way passes a slide or push of the
    object and another does not (or two of them leave it at different places), the object is
    planned where the ASM put it and MPC509 warns. A failed slide's or push's `failure` exit
    leaves the object somewhere between: it counts as moved."""
    by_name = {s.name: s for s in asm.states}
    moved = {s.name: environment.object(s.params.get("object")) for s in asm.states
             if s.type in ("slide", "push") and s.path}
    moved = {name: obj for name, obj in moved.items() if obj is not None}
    if not moved or asm.initial not in by_name:
        return {}, []
    succs: dict[str, set[str]] = {name: set() for name in by_name}
    for t in asm.transitions:
        if t.origin in by_name and t.destination in by_name:
            succs[t.origin].add(t.destination)
    places: dict[str, dict[str, tuple[float, float, float] | None]] = {}
    diags = []
    for obj in {o.name: o for o in moved.values()}.values():
        here = _slid_positions(asm.initial, by_name, succs, moved, obj, entries or {})
        for name, found in here.items():
            state = by_name[name]
            named = state.params.get("object") or held.get(name)
            if named is None or environment.object(named) is not obj or found == {None}:
                continue  # a state that names no object keeps the default one where it was
            if len(found) == 1:
                places.setdefault(name, {})[obj.name] = next(iter(found))
                continue
            where = " or ".join("where the ASM put it" if p is None else
                                f"at ({p[0]:g}, {p[1]:g})" for p in sorted(
                                    found, key=lambda p: (p is not None, p or ())))
            diags.append(Diagnostic(
                MOVED_OBJECT_AMBIGUOUS,
                f"state '{name}': '{obj.name}' may be {where} (the ways here pass different "
                "slides or pushes of it, or none): it is planned where the ASM put it",
                state.span,
                f"let every way to '{name}' pass the same slide or push of '{obj.name}' (or "
                "none): give each way its own states"))
    out = {}
    for name, objects in places.items():
        out[name] = replace(environment, objects=tuple(
            o if o.name not in objects else replace(o, data={
                **o.data, "position": [*objects[o.name][:2], o.position[2]]})
            for o in environment.objects))
    return out, diags


def _slid_positions(initial: str, by_name: dict[str, State], succs: dict[str, set[str]],
                    moved: dict[str, EnvObject], obj: EnvObject, entries: dict[str, Position]
                    ) -> dict[str, set[tuple[float, float, float] | None]]:
    """Per state, where `obj` can be on entry along the ways from `initial`: None (where the ASM
    put it), a slide's target or where a push left it. A work list to the fixed point of the
    sets."""
    found: dict[str, set[tuple[float, float, float] | None]] = {initial: {None}}
    work = [initial]
    while work:
        name = work.pop()
        state = by_name[name]
        leaves = found[name]
        if moved.get(name) is obj and state.type == "slide":
            leaves = {state.path[-1].position}
        elif moved.get(name) is obj:
            leaves = {_pushed_to(state, obj, p, entries.get(name)) for p in found[name]}
        for nxt in succs[name]:
            have = found.setdefault(nxt, set())
            if not leaves <= have:
                have |= leaves
                work.append(nxt)
    return found


def _pushed_to(push: State, obj: EnvObject, at: Position | None, entry: Position | None
               ) -> Position | None:
    """Where `push` leaves `obj` that starts it at `at` (None: where the ASM put it; returned
    as None when it does not move it or where it ends is not known). The tool's work point
    (the ASM's path) moves in a straight line from `entry` to the last waypoint; the object,
    at its ASM orientation, is met when the work point reaches its near face along that line
    and then goes with the hand (it is pushed, not thrown: the push's speed is low and the
    table's friction stops it within the controller's tolerance): it moves by the travel less
    that gap. Not known, and so left where it was: a push with `force_threshold` (it stops
    where the object meets resistance, wherever that is), an unknown entry, a path that bends,
    a mesh (no extents), a hand that starts inside its extent along the line. Not moved: a
    line that passes beside it (farther from its centre than its half width across the line;
    the hand's own width is not known here) or above its top, or that ends short of it."""
    if entry is None or not push.path or push.params.get("force_threshold") is not None:
        return at
    from mpc.lower.opening import extent_across

    centre = obj.position if at is None else at
    end = push.path[-1].position
    span = (end[0] - entry[0], end[1] - entry[1])
    travel = (span[0] ** 2 + span[1] ** 2) ** 0.5
    if travel < 1e-6:
        return at
    u = (span[0] / travel, span[1] / travel)
    n = (-u[1], u[0])
    for w in push.path[:-1]:   # a straight push only: every waypoint on the line (1 mm)
        if abs((w.position[0] - entry[0]) * n[0] + (w.position[1] - entry[1]) * n[1]) > 1e-3:
            return at
    length = extent_across(obj, (u[0], u[1], 0.0))
    width = extent_across(obj, (n[0], n[1], 0.0))
    height = extent_across(obj, (0.0, 0.0, 1.0))
    if length is None or width is None or height is None:
        return at
    rel = (centre[0] - entry[0], centre[1] - entry[1])
    if abs(rel[0] * n[0] + rel[1] * n[1]) > width / 2 or min(entry[2], end[2]) > \
            centre[2] + height / 2:
        return at   # beside it or over it
    gap = rel[0] * u[0] + rel[1] * u[1] - length / 2
    if gap < 0:
        return at   # the hand starts within its length: not known how it meets it
    if gap >= travel:
        return at   # ends short of it
    moved = travel - gap
    return (round(centre[0] + moved * u[0], 6), round(centre[1] + moved * u[1], 6),
            float(centre[2]))


# --- book-keeping: where the tool is when a state starts ---------------------------------------


def _exit_of(state: State) -> Position | None:
    if state.type in ARM_MOTIONS and state.path:
        return state.path[-1].position
    return None


def entry_positions(asm: Asm) -> dict[str, Position]:
    """Tool positions on entry, where every way into a state ends at the same known point.

    A state's exit is the last waypoint of its path; grasp and release keep their entry. A
    state's entry is known when all its predecessors' exits are known and equal. Computed as a
    fixed point by a work list, so the result does not depend on the order of the transitions.
    """
    by_name = {s.name: s for s in asm.states}
    preds: dict[str, set[str]] = {name: set() for name in by_name}
    succs: dict[str, set[str]] = {name: set() for name in by_name}
    for t in asm.transitions:
        if t.origin in by_name and t.destination in by_name:
            preds[t.destination].add(t.origin)
            succs[t.origin].add(t.destination)
    pending = {name: len(p) for name, p in preds.items()}
    exits: dict[str, Position | None] = {}
    entries: dict[str, Position | None] = {}
    queue = deque(name for name in by_name if by_name[name].type not in PASS_THROUGH)
    queue.extend(n for n in by_name if by_name[n].type in PASS_THROUGH and not pending[n])
    while queue:
        name = queue.popleft()
        if name in exits:
            continue
        state = by_name[name]
        if state.type in PASS_THROUGH:
            exits[name] = _entry(name, preds, exits)
        else:
            exits[name] = _exit_of(state)
        for succ in succs[name]:
            pending[succ] -= 1
            if pending[succ] == 0:
                entries[succ] = _entry(succ, preds, exits)
                if by_name[succ].type in PASS_THROUGH:
                    queue.append(succ)
    return {name: pos for name, pos in entries.items() if pos is not None}


def _entry(
    name: str, preds: dict[str, set[str]], exits: dict[str, Position | None]
) -> Position | None:
    found = {exits.get(p) for p in preds[name]}
    if len(found) == 1:
        return found.pop()
    return None
