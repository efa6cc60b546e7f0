"""Bundles: verify what a bundle means (the FSM's graph, then the schema's types and ranges)
whenever one is read or run (mpc.bundle.verify), so a re-sealed bundle that the compiler never
produced is refused with coded diagnostics instead of failing inside the runner or ending in
success on a negative timeout. Cheap: one pass over states and transitions."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from functools import cache
from typing import Any

from mpc.diagnostics import (
    BUNDLE_BAD_TIMEOUT,
    BUNDLE_DUPLICATE_STATE,
    BUNDLE_NO_DETECTORS,
    BUNDLE_NO_EVENTS,
    BUNDLE_SCHEMA,
    BUNDLE_TARGET,
    BUNDLE_TERMINAL_INITIAL,
    BUNDLE_UNKNOWN_STATE,
    Code,
    Diagnostic,
    Span,
)

MAX_WAYPOINTS = 1000  # the ASM schema's limit on a path, and the bundle schema's on waypoints
RECOMPILE = "recompile the task with `mpc compile` (a bundle is only ever written by the compiler)"


def problems(data: Any, name: str = "<bundle>", raw: bytes | None = None) -> list[Diagnostic]:
    """The FSM's graph problems (all of them); when there are none, the first way the bundle
    differs from schemas/bundle.schema.json. With `raw`, the bytes `data` was read from, each
    is placed at the line:col of the path it names (mpc.strictload.json_span)."""
    from mpc.strictload import json_span

    def span(path: Any) -> Span:
        return json_span(raw, name, path) if raw is not None else Span.of_file(name)

    graph = [_diag(code, span(path), path, msg) for code, path, msg in (*_graph(data), *_target(data))]
    if graph:
        return graph
    from mpc import schema

    long = _too_long(data)
    if long is not None:  # before the schema: jsonschema would check every one of the items
        return [Diagnostic(BUNDLE_SCHEMA, f"does not match schemas/bundle.schema.json at {long}",
                           Span.of_file(name), "recompile the task with this mpc")]
    errors = _schema_errors(data)
    if not errors:
        return []
    where = tuple(errors[0].absolute_path)
    return [Diagnostic(BUNDLE_SCHEMA, f"does not match schemas/bundle.schema.json at "
                       f"{_path(where)}: {schema.message(errors[0])}",
                       span(where) if where else Span.of_file(name), "recompile the task with this mpc")]


@cache
def _validator() -> Any:
    """The bundle schema's validator, its references to the ASM and embodiment schemas resolved."""
    from referencing import Registry, Resource

    from mpc import schema

    resources = [(s["$id"], Resource.from_contents(s))
                 for s in (schema.load(n) for n in ("asm", "embodiment", "bundle"))]
    root = schema.load("bundle")
    cls = schema.validator_class(root)
    return cls(root, registry=Registry().with_resources(resources))


def _schema_errors(data: Any) -> list[Any]:
    """Every way `data` differs from schemas/bundle.schema.json, by path."""
    return sorted(_validator().iter_errors(data),
                  key=lambda e: [(isinstance(p, str), p) for p in e.path])


def _too_long(data: Any) -> str | None:
    """Where a state's waypoint list is longer than the schema allows (the ASM's path limit),
    with what is wrong: found in one pass, so a 200,000-waypoint bundle is refused at once."""
    fsm = data.get("fsm") if isinstance(data, Mapping) else None
    states = fsm.get("states") if isinstance(fsm, Mapping) else None
    for i, state in enumerate(states if isinstance(states, list) else ()):
        params = state.get("params") if isinstance(state, Mapping) else None
        points = params.get("waypoints") if isinstance(params, Mapping) else None
        if isinstance(points, list) and len(points) > MAX_WAYPOINTS:
            return (f"fsm/states/{i}/params/waypoints: {len(points):,} waypoints, but at most "
                    f"{MAX_WAYPOINTS:,} are allowed")
    return None


def _path(parts: Any) -> str:
    return "/".join(str(p) for p in parts) or "the top level"


def _diag(code: Code, span: Span, path: str, message: str) -> Diagnostic:
    return Diagnostic(code, f"bundle at {path}: {message}", span, RECOMPILE)


Finding = tuple[Code, str, str]


def _target(data: Any) -> Iterator[Finding]:
    """The target a bundle names (traces report it) is the embodiment it carries."""
    emb = data.get("embodiment") if isinstance(data, Mapping) else None
    desc = emb.get("description") if isinstance(emb, Mapping) else None
    names = {"embodiment/name": emb.get("name") if isinstance(emb, Mapping) else None,
             "embodiment/description/name": desc.get("name") if isinstance(desc, Mapping) else None}
    for at, name in names.items():
        if isinstance(name, str) and isinstance(data.get("target"), str) and name != data["target"]:
            yield BUNDLE_TARGET, at, (f"the bundle names the target '{data['target']}' but "
                                      f"carries the embodiment '{name}'")


def _graph(data: Any) -> Iterator[Finding]:
    fsm = data.get("fsm") if isinstance(data, Mapping) else None
    states = fsm.get("states") if isinstance(fsm, Mapping) else None
    transitions = fsm.get("transitions") if isinstance(fsm, Mapping) else None
    if not (isinstance(states, list) and isinstance(transitions, list)
            and all(isinstance(s, Mapping) for s in states)
            and all(isinstance(t, Mapping) for t in transitions)):
        return  # not the shape of an FSM: the schema says where
    names = yield from _states(states)
    yield from _initial(fsm.get("initial"), names)
    for i, tr in enumerate(transitions):
        yield from _transition(f"fsm/transitions/{i}", tr, names)


def _states(states: list[Mapping[str, Any]]) -> Iterator[Finding]:
    """Duplicate names; returns name -> terminal kind (None for a controller state)."""
    names: dict[str, Any] = {}
    for i, state in enumerate(states):
        name = state.get("name")
        if isinstance(name, str) and name in names:  # a list is unhashable: the schema reports it
            yield BUNDLE_DUPLICATE_STATE, f"fsm/states/{i}/name", f"a second state '{name}'"
        elif isinstance(name, str):
            names[name] = state.get("terminal")
    return names


def _initial(initial: Any, names: Mapping[str, Any]) -> Iterator[Finding]:
    if not isinstance(initial, str) or initial not in names:
        yield BUNDLE_UNKNOWN_STATE, "fsm/initial", f"the initial state '{initial}' does not exist"
    elif names[initial]:
        yield BUNDLE_TERMINAL_INITIAL, "fsm/initial", (
            f"the initial state '{initial}' is a {names[initial]} state: the run would end "
            "before any controller ran")


def _transition(at: str, tr: Mapping[str, Any], names: Mapping[str, Any]) -> Iterator[Finding]:
    for end in ("origin", "destination"):
        if not isinstance(tr.get(end), str) or tr.get(end) not in names:
            yield BUNDLE_UNKNOWN_STATE, f"{at}/{end}", (
                f"the transition's {end} '{tr.get(end)}' is not a state of the FSM")
    events = tr.get("events")
    if not isinstance(events, list) or not events:
        yield BUNDLE_NO_EVENTS, f"{at}/events", "a transition without events would fire at once"
        return
    for k, event in enumerate(events):
        yield from _event(f"{at}/events/{k}", event)


def _event(at: str, event: Any) -> Iterator[Finding]:
    detectors = event.get("detectors") if isinstance(event, Mapping) else None
    if not isinstance(detectors, list) or not detectors:
        what = event.get("event") if isinstance(event, Mapping) else event
        yield BUNDLE_NO_DETECTORS, f"{at}/detectors", f"the event '{what}' has no detectors"
        return
    for j, det in enumerate(detectors):
        if isinstance(det, Mapping) and det.get("implementation") == "timer":
            yield from _timer(f"{at}/detectors/{j}/params/duration", det.get("params"))


def _timer(at: str, params: Any) -> Iterator[Finding]:
    duration = params.get("duration") if isinstance(params, Mapping) else None
    ok = isinstance(duration, int | float) and not isinstance(duration, bool) and \
        math.isfinite(duration) and duration > 0
    if not ok:
        yield BUNDLE_BAD_TIMEOUT, at, (
            f"the timeout's duration {duration!r} is not a positive number of seconds")

