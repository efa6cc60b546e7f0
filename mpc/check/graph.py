"""Graph checks (networkx): names, reachability, terminals, dead ends, overlapping transitions."""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator
from typing import Any

import networkx as nx

from mpc.asm.model import Asm, Transition
from mpc.asm.vocabulary import (
    CARRYING,
    EVENTS,
    EXCLUSIVE,
    FAILURE_EXITS,
    STATE_TYPES,
    exclusive,
    priority,
)
from mpc.diagnostics import (
    DEAD_END,
    DUPLICATE_STATE,
    IMPOSSIBLE,
    NO_FAILURE_EXIT,
    NO_INITIAL,
    NO_TERMINAL_PATH,
    OVERLAP,
    TERMINAL_EXIT,
    UNGRASPED,
    UNKNOWN_STATE,
    UNREACHABLE,
    Diagnostic,
    did_you_mean,
)


def state_graph(asm: Asm) -> Any:
    """The directed graph of states (nodes) and transitions (edges) with known endpoints."""
    graph = nx.DiGraph()
    graph.add_nodes_from(s.name for s in asm.states)
    names = set(graph)
    for t in asm.transitions:
        if t.origin in names and t.destination in names:
            graph.add_edge(t.origin, t.destination)
    return graph


def reach(graph: Any, sources: Any, *, backwards: bool = False, avoid: set[str] | None = None) -> set[str]:
    """The states reachable from any of `sources` (against the edges when `backwards`), not
    entering `avoid`: one breadth-first search over networkx's adjacency, whatever the sources."""
    adjacency = graph.pred if backwards else graph.succ
    avoid = avoid or set()
    seen = set(sources)
    frontier = list(seen)
    while frontier:
        nxt = []
        for node in frontier:
            for other in adjacency[node]:
                if other not in seen and other not in avoid:
                    seen.add(other)
                    nxt.append(other)
        frontier = nxt
    return seen


def duplicate_states(asm: Asm, graph: Any) -> Iterator[Diagnostic]:
    counts = Counter(s.name for s in asm.states)
    first: dict[str, Any] = {}
    for s in asm.states:
        if counts[s.name] > 1 and s.name in first:
            note = f"first defined at line {first[s.name].line}"
            yield Diagnostic(DUPLICATE_STATE, f"duplicate state name '{s.name}'", s.span,
                             hint="give each state its own name", notes=(note,))
        first.setdefault(s.name, s.span)


def _listed(names: list[str], most: int = 10) -> str:
    """Up to `most` names for a hint, with how many more there are (a task may have 100,000)."""
    shown = ", ".join(names[:most])
    return shown + (f" and {len(names) - most} more" if len(names) > most else "")


def unknown_endpoints(asm: Asm, graph: Any) -> Iterator[Diagnostic]:
    names = [s.name for s in asm.states]
    for t in asm.transitions:
        for role in ("origin", "destination"):
            name = getattr(t, role)
            if name not in graph:
                span = asm.spans.at(("transitions", t.index, role))
                yield Diagnostic(UNKNOWN_STATE, f"transition {role} '{name}' is not a state", span,
                                 hint=did_you_mean(name, names)
                                 or f"name one of the states ({_listed(names)}), or add a state "
                                    f"'{name}'")


def initial_state(asm: Asm, graph: Any) -> Iterator[Diagnostic]:
    if asm.states and asm.initial not in graph:
        span = asm.spans.at(("initial",))
        yield Diagnostic(NO_INITIAL, f"initial state '{asm.initial}' does not exist", span,
                         hint=did_you_mean(str(asm.initial), [s.name for s in asm.states])
                         or f"name one of the states ({_listed([s.name for s in asm.states])}), "
                            "or leave initial out to start at the first state")


def unreachable(asm: Asm, graph: Any) -> Iterator[Diagnostic]:
    if asm.initial not in graph:
        return
    reached = reach(graph, [asm.initial])
    for s in asm.states:
        if s.name not in reached:
            yield Diagnostic(UNREACHABLE, f"state '{s.name}' is unreachable from '{asm.initial}'", s.span,
                             hint=f"add a transition into '{s.name}' or remove it")


def terminal_structure(asm: Asm, graph: Any) -> Iterator[Diagnostic]:
    terminals = {s.name for s in asm.states if s.terminal}
    can_finish = reach(graph, terminals, backwards=True)
    for s in asm.states:
        out = asm.outgoing(s.name)
        if s.terminal and out:
            span = asm.spans.at(("transitions", out[0].index))
            msg = f"terminal state '{s.name}' ({s.type}) has an outgoing transition"
            yield Diagnostic(TERMINAL_EXIT, msg, span, hint="a success or failure state ends the action")
        elif not s.terminal and not out and s.type in STATE_TYPES:
            yield Diagnostic(DEAD_END, f"state '{s.name}' has no outgoing transition", s.span,
                             hint="add a transition, e.g. on success, to the next state")
        elif not s.terminal and s.name not in can_finish and s.type in STATE_TYPES:
            yield Diagnostic(NO_TERMINAL_PATH, f"no success or failure state is reachable from '{s.name}'",
                             s.span, hint="every path should end in a success or failure state")


def overlapping(asm: Asm, graph: Any) -> Iterator[Diagnostic]:
    by_origin: dict[str, list[Transition]] = {}
    for t in asm.transitions:
        by_origin.setdefault(t.origin, []).append(t)
    for transitions in by_origin.values():
        for i, a in enumerate(transitions):
            for b in transitions[i + 1 :]:
                if a.destination == b.destination or not (_known(a) and _known(b)):
                    continue
                if priority(a.event_types) != priority(b.event_types):
                    continue  # the runner fires the one of higher priority (vocabulary.PRIORITY)
                if not exclusive(a.event_types, b.event_types):
                    yield _overlap(asm, a, b)


def _known(t: Transition) -> bool:
    return bool(t.events) and t.event_types <= set(EVENTS)


def impossible(asm: Asm, graph: Any) -> Iterator[Diagnostic]:
    for t in asm.transitions:
        if _known(t) and exclusive(t.event_types, frozenset()):
            pair = next(sorted(p) for p in EXCLUSIVE if p <= t.event_types)
            yield Diagnostic(IMPOSSIBLE, f"transition from '{t.origin}' to '{t.destination}' can never fire: "
                             f"{pair[0]} and {pair[1]} exclude each other", t.span,
                             hint="a transition fires when all its events hold; split it into two")


def _overlap(asm: Asm, a: Transition, b: Transition) -> Diagnostic:
    def show(t: Transition) -> str:
        return "{" + ", ".join(sorted(t.event_types)) + "}"

    first, second = sorted((a, b), key=lambda t: (t.destination, show(t)))
    msg = (f"transitions from '{a.origin}' to '{first.destination}' on {show(first)} and to "
           f"'{second.destination}' on {show(second)} can be enabled at once")
    note = f"the other transition is at line {a.span.line}"
    return Diagnostic(OVERLAP, msg, b.span, hint=_split_hint(first, second), notes=(note,))


# Exclusive pairs in the order a hint tries them: the grasp pair first (it splits any two
# transitions), then success against the events that exclude it.
_SPLITS = sorted((tuple(sorted(p)) for p in EXCLUSIVE), key=lambda p: ("success" in p, p))


def _split_hint(a: Transition, b: Transition) -> str:
    """How to make `a` and `b` exclusive with the fewest added events, by a pair of exclusive
    events one of which they already use, or how else to resolve them."""
    ea, eb = set(a.event_types), set(b.event_types)
    options = []
    for x, y in (pair for pair in _SPLITS if set(pair) & (ea | eb)):
        for (t, et), (u, eu), (p, q) in (((a, ea), (b, eb), (x, y)), ((a, ea), (b, eb), (y, x))):
            adds = [(t, p)] * (p not in et) + [(u, q)] * (q not in eu)
            if not exclusive(et | {p}, frozenset()) and not exclusive(eu | {q}, frozenset()):
                options.append(adds)
    if not options:
        return ("send them to the same state, or merge them: a transition fires when all its "
                "events hold")
    adds = min(options, key=len)
    said = " and ".join(f"{e} to the transition to '{t.destination}'" for t, e in adds)
    return f"make them exclusive: add {said}"


def failure_exits(asm: Asm, graph: Any) -> Iterator[Diagnostic]:
    for s in asm.states:
        if s.terminal or s.type not in STATE_TYPES:
            continue
        events = {e.type for t in asm.outgoing(s.name) for e in t.events}
        if not events & set(FAILURE_EXITS):
            yield Diagnostic(NO_FAILURE_EXIT, f"state '{s.name}' has no timeout or hardware_failure way out",
                             s.span, hint="add a transition on a timeout (with a duration) or "
                             "hardware_failure to a failure state; one on failure also reacts "
                             "at once when the primitive ends without success")


def ungrasped(asm: Asm, graph: Any) -> Iterator[Diagnostic]:
    if asm.initial not in graph:
        return
    # a state of unknown type (already an error) might be meant as a grasp: don't warn past it
    grasps = {s.name for s in asm.states if s.type == "grasp" or s.type not in STATE_TYPES}
    if asm.initial in grasps:
        return
    reached = reach(graph, [asm.initial], avoid=grasps)
    for s in asm.states:
        if s.type in CARRYING and s.name in reached:
            yield Diagnostic(UNGRASPED, f"{s.type} state '{s.name}' is reachable without a grasp before it",
                             s.span, hint="a transport carries an object: grasp it first, or use move")


RULES = (
    duplicate_states,
    unknown_endpoints,
    initial_state,
    unreachable,
    terminal_structure,
    overlapping,
    impossible,
    failure_exits,
    ungrasped,
)
