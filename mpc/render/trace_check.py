"""Render stage: a trace drawn over a bundle or an ASM must be a run of that bundle (its
`bundle_sha256` is the bundle's `integrity`) and name only states the drawing has."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

from mpc.diagnostics import (
    BAD_TRACE,
    TRACE_OTHER_BUNDLE,
    TRACE_UNKNOWN_STATE,
    Code,
    Diagnostic,
    Span,
)


def problems(data: Mapping[str, Any], trace: Any, where: str = "--trace") -> list[Diagnostic]:
    """Why `trace` cannot be drawn over `data` (a bundle or ASM dict); empty when it can."""
    return [Diagnostic(code, message, Span.of_file(where), hint)
            for code, message, hint in _problems(data, trace)]


Finding = tuple[Code, str, str]


def _problems(data: Mapping[str, Any], trace: Any) -> Iterator[Finding]:
    if not isinstance(trace, Mapping) or not isinstance(trace.get("visited"), list) or \
            not isinstance(trace.get("transitions", []), list):
        yield BAD_TRACE, "not a run trace (no \"visited\" list)", (
            "give the JSON that `mpc run --trace FILE` wrote")
        return
    is_bundle = "fsm" in data
    if is_bundle and trace.get("bundle_sha256") != data.get("integrity"):
        yield TRACE_OTHER_BUNDLE, (
            f"the trace is of the bundle {str(trace.get('bundle_sha256'))[:12]}..., not of this "
            f"one ({str(data.get('integrity'))[:12]}...)"), (
            "draw the trace over the bundle that was run, or run this bundle again")
        return
    states = _state_names(data)
    for name in _named_states(trace):
        if name not in states:
            yield TRACE_UNKNOWN_STATE, f"the trace names the state '{name}', which the "\
                f"{'bundle' if is_bundle else 'ASM'} lacks", (
                "draw the trace over the task or bundle that was run")


def _state_names(data: Mapping[str, Any]) -> set[str]:
    if "fsm" in data:
        states = data["fsm"].get("states") or []
        return {str(s.get(k)) for s in states for k in ("name", "asm_state") if s.get(k)}
    return {str(s.get("name")) for s in data.get("states") or []}


def _named_states(trace: Mapping[str, Any]) -> list[str]:
    """Every state the trace names, first occurrence first."""
    names = [str(v) for v in trace["visited"]]
    for t in trace.get("transitions") or []:
        if isinstance(t, Mapping):
            names += [str(t.get("origin")), str(t.get("destination"))]
    names.append(str(trace.get("final_state", names[-1] if names else "")))
    return [n for n in dict.fromkeys(names) if n]


def shape_problems(trace: Mapping[str, Any]) -> Iterator[tuple[tuple[Any, ...], str]]:
    """(path, message) for each part of a trace the drawing reads that has another form than
    `mpc run --trace` writes: `visited` state names, `transitions` each a mapping with the names
    `origin` and `destination`, a list of `events` and a number `time`, and the names
    `final_state` and `outcome` (a transition whose events were a number was an internal error)."""
    for i, name in enumerate(trace.get("visited") or []):
        if not isinstance(name, str):
            yield ("visited", i), f"visited/{i} is {_kind(name)}, not a state name"
    for key in ("final_state", "outcome"):
        if trace.get(key) is not None and not isinstance(trace.get(key), str):
            yield (key,), f"{key} is {_kind(trace.get(key))}, not a name"
    for i, t in enumerate(trace.get("transitions") or []):
        if not isinstance(t, Mapping):
            yield ("transitions", i), f"transitions/{i} is {_kind(t)}, not a mapping"
            continue
        for key in ("origin", "destination"):
            if not isinstance(t.get(key), str):
                yield ("transitions", i, key), (f"transitions/{i}/{key} is {_kind(t.get(key))}, "
                                                "not a state name")
        if t.get("events") is not None and not isinstance(t.get("events"), list):
            yield ("transitions", i, "events"), (f"transitions/{i}/events is {_kind(t.get('events'))}, "
                                                 "not a list")
        time = t.get("time")
        if time is not None and (isinstance(time, bool) or not isinstance(time, int | float)):
            yield ("transitions", i, "time"), (f"transitions/{i}/time is {_kind(time)}, "
                                               "not a number of seconds")


def _kind(value: Any) -> str:
    return {dict: "a mapping", list: "a list", str: "text", bool: "true or false",
            type(None): "null"}.get(type(value), "a number")
