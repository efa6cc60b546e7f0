"""Render stage: plain data (canonical ASM dict, bundle dict, run trace) -> a graph description.

Nothing here knows DOT or Mermaid; `dot.py` and `mermaid.py` draw the `Graph` built here, so
both show the same nodes, labels, legend and trace highlighting.
"""

from __future__ import annotations

import colorsys
import hashlib
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import PurePath
from typing import Any

from mpc.asm.vocabulary import PRIMITIVES, STATE_TYPES, TERMINALS
from mpc.diagnostics import BAD_TRACE, NOT_A_BUNDLE, DiagnosticError

AND = " ∧ "
OR = " ∨ "


class RenderError(DiagnosticError):
    """The data cannot be drawn, or the output cannot be produced (its diagnostic says how to fix it)."""


@dataclass(frozen=True)
class Style:
    """How one kind of state looks, the same in DOT, Mermaid and every legend."""

    shape: str  # graphviz shape name
    fill: str
    border: str
    rounded: bool = False


# The drawn styles; a primitive without one gets `fallback_style` (so a new one draws unedited).
DRAWN: dict[str, Style] = {
    "move": Style("box", "#cfe2ff", "#3d6fb6", rounded=True),
    "transport": Style("box3d", "#ffe0b3", "#c07a12"),
    "place": Style("invhouse", "#e2d5f5", "#6f4ca8"),
    "push": Style("cds", "#fff3a6", "#a89200"),
    "grasp": Style("hexagon", "#c4ecec", "#22817f"),
    "release": Style("house", "#f9d3e2", "#b0466f"),
    "slide": Style("parallelogram", "#e8d6bd", "#85653a"),
    "success": Style("doublecircle", "#8fdc8f", "#1e7b1e"),
    "failure": Style("doubleoctagon", "#f4a0a0", "#a31b1b"),
}
UNKNOWN = Style("box", "#ffffff", "#777777")
FALLBACK_SHAPES = ("tab", "folder", "component", "septagon", "trapezium", "invtrapezium", "octagon")


def _hex(h: float, lightness: float) -> str:
    return "#" + "".join(f"{round(c * 255):02x}" for c in colorsys.hls_to_rgb(h, lightness, 0.6))


def fallback_style(kind: str) -> Style:
    """A style for a primitive without a drawn one: shape and hue from a hash of its name."""
    digest = hashlib.sha256(kind.encode("utf-8")).digest()
    hue = digest[1] / 256
    return Style(FALLBACK_SHAPES[digest[0] % len(FALLBACK_SHAPES)], _hex(hue, 0.85), _hex(hue, 0.35))


# One style per state type of the vocabulary, then "unknown" (a type that is not in it).
STYLES: dict[str, Style] = {k: DRAWN.get(k) or fallback_style(k) for k in STATE_TYPES} | {"unknown": UNKNOWN}
LEGEND_KINDS = (*PRIMITIVES, *TERMINALS)

TAKEN = "#1a56b0"  # visited states and taken transitions
DIM_FILL, DIM_BORDER, DIM_TEXT = "#f3f3f3", "#c4c4c4", "#9a9a9a"


@dataclass(frozen=True)
class Node:
    """One state. `visited` is None without a trace; `steps` are 1-based visit positions."""

    id: str
    name: str
    kind: str  # a primitive, "success", "failure" or "unknown"
    lines: tuple[str, ...]  # lines[0] is the name
    initial: bool = False
    defined: bool = True  # False: referenced by a transition but not declared
    visited: bool | None = None
    final: bool = False
    steps: tuple[int, ...] = ()
    copy: bool = False  # an extra drawing of a shared terminal state, next to one origin


@dataclass(frozen=True)
class Edge:
    """One transition. `taken` is None without a trace; `steps` are the trace's 1-based orders."""

    origin: str  # node id
    destination: str  # node id
    lines: tuple[str, ...]
    events: tuple[str, ...] = ()  # the abstract event names, for matching trace steps
    taken: bool | None = None
    steps: tuple[int, ...] = ()
    times: tuple[float, ...] = ()

    @property
    def label_lines(self) -> tuple[str, ...]:
        """The event lines, prefixed with the step numbers ("1." / "2, 5.") when taken."""
        if not self.steps:
            return self.lines
        prefix = ", ".join(str(s) for s in self.steps) + ". "
        return (prefix + (self.lines[0] if self.lines else ""), *self.lines[1:])


@dataclass(frozen=True)
class Graph:
    """What a diagram shows, independent of the drawing language."""

    kind: str  # "asm" or "bundle"
    title: str
    nodes: tuple[Node, ...]
    edges: tuple[Edge, ...]
    initial: str | None  # node id
    traced: bool = False
    outcome: str | None = None


def data_kind(data: Any) -> str:
    """Return "bundle" (has "fsm") or "asm" (has "states"); raise RenderError otherwise."""
    if isinstance(data, Mapping):
        if isinstance(data.get("fsm"), Mapping):
            return "bundle"
        if isinstance(data.get("states"), list):
            return "asm"
    raise RenderError.of(NOT_A_BUNDLE,
        "cannot draw this data: expected a canonical ASM (a mapping with 'states') "
        "or a bundle (a mapping with 'fsm')",
        hint="give 'mpc render' a task (.xml, .yaml) or a bundle 'mpc compile' wrote",
    )


def build_graph(data: Mapping[str, Any], trace: Mapping[str, Any] | None = None) -> Graph:
    """Build the graph description of an ASM or bundle dict, highlighted by `trace` if given."""
    graph = _bundle_graph(data) if data_kind(data) == "bundle" else _asm_graph(data)
    if trace is None:
        return graph
    from mpc.render import trace_check

    mismatch = trace_check.problems(data, trace)
    if mismatch:
        raise RenderError(mismatch)
    return _apply_trace(graph, trace)


# ---------------------------------------------------------------- ASM


def _asm_graph(asm: Mapping[str, Any]) -> Graph:
    states = [s for s in asm.get("states", []) if isinstance(s, Mapping)]
    transitions = [t for t in asm.get("transitions", []) or [] if isinstance(t, Mapping)]
    title = str(asm.get("name") or "state machine")
    specs = [(str(s.get("name", "")), str(s.get("type", "")), _state_lines(s)) for s in states]
    edges = [(t, _asm_event_lines(t)) for t in transitions]
    initial = asm.get("initial") or (specs[0][0] if specs else None)
    return _assemble("asm", title, specs, edges, initial)


def _state_lines(state: Mapping[str, Any]) -> list[str]:
    """The key parameters of an ASM state, one per line (name excluded)."""
    kind = str(state.get("type", ""))
    head = kind
    movement = state.get("movement")
    if movement:
        head += f" · {movement}"
        if state.get("fixed_axes"):
            head += " (fixed " + ",".join(str(a) for a in state["fixed_axes"]) + ")"
    if kind in TERMINALS:
        return []  # the shape and colour say it; a short label keeps the circle small
    lines = [head]
    if state.get("hand_shape"):
        lines.append(f"hand: {state['hand_shape']}")
    if state.get("object"):
        lines.append(f"object: {state['object']}")
    target = _path_target(state.get("path"))
    if target:
        lines.append(target)
    if state.get("distance") is not None:
        lines.append(f"distance: {_num(state['distance'])} m")
    return lines


def _path_target(path: Any) -> str | None:
    if not isinstance(path, list) or not path:
        return None
    last = path[-1]
    position = last.get("position") if isinstance(last, Mapping) else None
    if position is None:
        return None
    text = "→ " + _vec(position)
    return text if len(path) == 1 else f"{text} ({len(path)} waypoints)"


def _asm_event_lines(transition: Mapping[str, Any]) -> tuple[str, ...]:
    events = [_event_text(e) for e in transition.get("events", []) or []]
    return (AND.join(events),) if events else ()


def _event_text(event: Any) -> str:
    """Event text: "success", "timeout(5 s)"; accepts {"type": ...}, {"event": ...} or a bare name."""
    if not isinstance(event, Mapping):
        return str(event)
    name = str(event.get("type") or event.get("event") or "?")
    duration = event.get("duration")
    if duration is None and name == "timeout":
        duration = _timer_duration(event.get("detectors"))
    return f"{name}({_num(duration)} s)" if duration is not None else name


def _timer_duration(detectors: Any) -> Any:
    for det in detectors or []:
        params = det.get("params") if isinstance(det, Mapping) else None
        if isinstance(params, Mapping) and params.get("duration") is not None:
            return params["duration"]
    return None


# ---------------------------------------------------------------- bundle


def _bundle_graph(bundle: Mapping[str, Any]) -> Graph:
    fsm = bundle["fsm"]
    asm = bundle.get("asm") if isinstance(bundle.get("asm"), Mapping) else {}
    asm_states = {
        str(s.get("name")): s for s in asm.get("states", []) or [] if isinstance(s, Mapping)
    }
    specs = []
    for state in fsm.get("states", []) or []:
        if not isinstance(state, Mapping):
            continue
        name = str(state.get("name", ""))
        kind = str(state.get("terminal") or state.get("primitive") or "")
        source = asm_states.get(str(state.get("asm_state", name)))
        lines = _state_lines(source) if source else _concrete_lines(kind, state)
        lines.extend(_controller_lines(state))
        specs.append((name, kind, lines))
    edges = [
        (t, _bundle_event_lines(t))
        for t in fsm.get("transitions", []) or []
        if isinstance(t, Mapping)
    ]
    initial = fsm.get("initial") or (specs[0][0] if specs else None)
    return _assemble("bundle", _bundle_title(bundle, asm), specs, edges, initial)


def _bundle_title(bundle: Mapping[str, Any], asm: Mapping[str, Any]) -> str:
    task = asm.get("name")
    source = bundle.get("source")
    if not task and isinstance(source, Mapping) and source.get("file"):
        task = PurePath(str(source["file"])).stem
    return f"{task or 'task'} on {bundle.get('target') or 'unknown target'}"


def _concrete_lines(kind: str, state: Mapping[str, Any]) -> list[str]:
    """Key parameters from a bundle state's concrete params (used when its ASM is absent)."""
    params = state.get("params") if isinstance(state.get("params"), Mapping) else {}
    if kind in TERMINALS:
        return []
    mode = params.get("mode")
    lines = [f"{kind} · {mode}" if mode else kind]
    if params.get("hand_shape"):
        lines.append(f"hand: {params['hand_shape']}")
    if params.get("object"):
        lines.append(f"object: {params['object']}")
    waypoints = params.get("waypoints")
    target = _path_target(waypoints) if waypoints else None
    if target is None and params.get("target") is not None:
        target = "→ " + _vec(params["target"])
    if target:
        lines.append(target)
    return lines


def _controller_lines(state: Mapping[str, Any]) -> list[str]:
    controller, impl = state.get("controller"), state.get("implementation")
    if not controller:
        return []
    if impl and impl != controller:
        return [f"controller: {controller} [{impl}]"]
    return [f"controller: {controller}"]


def _bundle_event_lines(transition: Mapping[str, Any]) -> tuple[str, ...]:
    """One line per abstract event with its detectors: "grasp_stable: tactile_contact"."""
    parts = []
    for event in transition.get("events", []) or []:
        text = _event_text(event)
        detectors = event.get("detectors") if isinstance(event, Mapping) else None
        names = [
            ("¬" if d.get("negate") else "") + str(d.get("implementation", "?"))
            for d in detectors or [] if isinstance(d, Mapping)
        ]
        if names:
            joiner = OR if event.get("combine") == "any" else AND
            text += ": " + joiner.join(names)
        parts.append(text)
    return tuple(p if i == 0 else AND.lstrip() + p for i, p in enumerate(parts))


# ---------------------------------------------------------------- shared assembly


def _assemble(
    kind: str,
    title: str,
    specs: Sequence[tuple[str, str, list[str]]],
    transitions: Sequence[tuple[Mapping[str, Any], tuple[str, ...]]],
    initial: Any,
) -> Graph:
    edge_specs = [
        (str(t.get("origin", "")), str(t.get("destination", "")), lines, _event_names(t))
        for t, lines in transitions
    ]
    ids = _node_ids([name for name, _, _ in specs])
    nodes = [
        Node(ids[name], name, _style_kind(k), (name, *lines), initial=name == initial)
        for name, k, lines in specs
    ]
    for name in _undeclared(specs, edge_specs):
        ids.update(_node_ids([name], taken=set(ids.values())))
        nodes.append(Node(ids[name], name, "unknown", (name, "(not declared)"), defined=False))
    edges = [Edge(ids[o], ids[d], lines, names) for o, d, lines, names in edge_specs]
    nodes, edges = _split_terminals(nodes, edges)
    initial_id = ids.get(str(initial)) if initial is not None else None
    return Graph(kind, title, tuple(nodes), tuple(edges), initial_id)


MAX_TERMINAL_ORIGINS = 3  # a terminal reached from more states is drawn once per origin


def _split_terminals(nodes: list[Node], edges: list[Edge]) -> tuple[list[Node], list[Edge]]:
    """Draw a widely shared terminal (fail_end) once per origin state.

    Long edges from every state into one failure node make dot stack them into a staircase
    (and make layout time explode); a copy beside each origin keeps big diagrams readable.
    The first origin keeps the real node; copies get ids "mpc_copy_<n>_<id>".
    """
    out_nodes = list(nodes)
    for node in nodes:
        origins = list(dict.fromkeys(e.origin for e in edges if e.destination == node.id))
        if node.kind not in TERMINALS or len(origins) <= MAX_TERMINAL_ORIGINS:
            continue
        copies = {o: f"mpc_copy_{k}_{node.id}" for k, o in enumerate(origins[1:], start=1)}
        out_nodes += [replace(node, id=cid, initial=False, copy=True) for cid in copies.values()]
        edges = [
            replace(e, destination=copies[e.origin])
            if e.destination == node.id and e.origin in copies
            else e
            for e in edges
        ]
    return out_nodes, edges


def _event_names(transition: Mapping[str, Any]) -> tuple[str, ...]:
    return tuple(_event_name(e) for e in transition.get("events", []) or [])


def _undeclared(
    specs: Sequence[tuple[str, str, list[str]]], edges: Iterable[tuple[str, str, Any, Any]]
) -> list[str]:
    declared = {name for name, _, _ in specs}
    missing: list[str] = []
    for origin, destination, _, _ in edges:
        for name in (origin, destination):
            if name not in declared and name not in missing:
                missing.append(name)
    return missing


def _style_kind(kind: str) -> str:
    return kind if kind in STYLES and kind != "unknown" else "unknown"


_PLAIN_ID = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_DOT_KEYWORDS = {"node", "edge", "graph", "digraph", "subgraph", "strict"}


def _node_ids(names: Iterable[str], taken: set[str] | None = None) -> dict[str, str]:
    """Stable node ids: the state name when it is a plain identifier, else "state_<n>"."""
    taken = set(taken or ())
    result: dict[str, str] = {}
    fallback = len(taken)
    for name in names:
        if name in result:
            continue
        plain = _PLAIN_ID.match(name) and name.lower() not in _DOT_KEYWORDS
        candidate = name if plain and not name.startswith("mpc_") else f"mpc_state_{fallback}"
        while candidate in taken:
            fallback += 1
            candidate = f"mpc_state_{fallback}"
        fallback += 1
        taken.add(candidate)
        result[name] = candidate
    return result


# ---------------------------------------------------------------- trace


def _apply_trace(graph: Graph, trace: Mapping[str, Any]) -> Graph:
    if not isinstance(trace, Mapping):
        raise RenderError.of(BAD_TRACE, "cannot draw the trace: expected a mapping with 'visited'",
                             hint="give --trace the JSON file 'mpc run BUNDLE --trace FILE' wrote")
    names = {n.id: n.name for n in graph.nodes}
    visits = _visit_steps(trace)
    final = trace.get("final_state") or (list(trace.get("visited") or [])[-1:] or [None])[0]
    nodes = tuple(
        _trace_node(n, visits.get(n.name, ()), n.name == final, n.name in visits)
        for n in graph.nodes
    )
    edges = _trace_edges(graph, trace, names)
    nodes = _trace_copies(nodes, edges)
    outcome = trace.get("outcome")
    title = graph.title + (f" — run: {outcome}" if outcome else " — run")
    if final:
        title += f" at {final}"
    return Graph(graph.kind, title, nodes, edges, graph.initial, True, outcome)


def _trace_copies(nodes: tuple[Node, ...], edges: tuple[Edge, ...]) -> tuple[Node, ...]:
    """A shared terminal counts as visited (and final) only where a taken edge enters it."""
    entered = {e.destination for e in edges if e.taken}
    shared = {n.name for n in nodes if n.copy}
    shared &= {n.name for n in nodes if n.id in entered}  # else the original keeps its flags
    result = []
    for node in nodes:
        hit = node.id in entered
        shown = replace(node, visited=hit, final=node.final and hit, steps=())
        result.append(shown if node.name in shared else node)
    return tuple(result)


def _visit_steps(trace: Mapping[str, Any]) -> dict[str, tuple[int, ...]]:
    steps: dict[str, list[int]] = {}
    for i, name in enumerate(trace.get("visited") or [], start=1):
        steps.setdefault(str(name), []).append(i)
    for t in trace.get("transitions") or []:
        if isinstance(t, Mapping):
            for key in ("origin", "destination"):
                steps.setdefault(str(t.get(key)), [])
    return {k: tuple(v) for k, v in steps.items()}


def _trace_node(node: Node, steps: tuple[int, ...], final: bool, visited: bool) -> Node:
    return replace(node, visited=visited, final=final, steps=steps)


def _trace_edges(
    graph: Graph, trace: Mapping[str, Any], names: Mapping[str, str]
) -> tuple[Edge, ...]:
    steps: dict[int, list[tuple[int, float]]] = {}
    for order, t in enumerate(trace.get("transitions") or [], start=1):
        if not isinstance(t, Mapping):
            continue
        index = _match_edge(graph.edges, t, names)
        if index is not None:
            steps.setdefault(index, []).append((order, _float(t.get("time"))))
    return tuple(
        replace(
            e, taken=i in steps,
            steps=tuple(s for s, _ in steps.get(i, [])),
            times=tuple(t for _, t in steps.get(i, [])),
        )
        for i, e in enumerate(graph.edges)
    )  # fmt: skip


def _match_edge(
    edges: Sequence[Edge], step: Mapping[str, Any], names: Mapping[str, str]
) -> int | None:
    """The edge a trace step took: same endpoints, and same events when several edges match."""
    origin, destination = str(step.get("origin")), str(step.get("destination"))
    candidates = [
        i
        for i, e in enumerate(edges)
        if names[e.origin] == origin and names[e.destination] == destination
    ]
    held = {_event_name(e) for e in step.get("events") or []}
    exact = [i for i in candidates if set(edges[i].events) == held]
    fired = [i for i in candidates if set(edges[i].events) <= held]
    for group in (exact, fired, candidates):
        if group:
            return group[0]
    return None


def _event_name(event: Any) -> str:
    if isinstance(event, Mapping):
        return str(event.get("type") or event.get("event") or "")
    return str(event)


# ---------------------------------------------------------------- numbers


def _num(value: Any) -> str:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return str(value)
    return f"{value:g}"


def _vec(values: Any) -> str:
    if not isinstance(values, list | tuple):
        return str(values)
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _float(value: Any) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return float("nan")
