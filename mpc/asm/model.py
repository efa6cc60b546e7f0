"""The canonical ASM model: frozen dataclasses built from plain data, every element with its span."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from mpc.asm.vocabulary import TERMINALS
from mpc.diagnostics import Span
from mpc.strictload import Path, SpanTable  # the shared loader's span table, used by both readers


@dataclass(frozen=True)
class Waypoint:
    position: tuple[float, float, float]
    orientation: tuple[float, float, float] | None
    span: Span


class _Located:
    """An element that finds its span in the shared span table only when asked (cheap to build)."""

    __slots__ = ()
    spans: SpanTable
    where: Path

    @property
    def span(self) -> Span:
        return self.spans.at(self.where)


@dataclass(frozen=True, eq=False, slots=True)
class Event(_Located):
    type: str
    duration: float | None
    spans: SpanTable = field(repr=False)
    where: Path = field(repr=False)


@dataclass(frozen=True, eq=False, slots=True)
class State(_Located):
    name: str
    type: str
    index: int
    params: Mapping[str, Any]
    spans: SpanTable = field(repr=False)

    @property
    def where(self) -> Path:  # type: ignore[override]
        return ("states", self.index)

    @property
    def terminal(self) -> bool:
        return self.type in TERMINALS

    @property
    def path(self) -> tuple[Waypoint, ...]:
        return tuple(
            _waypoint(w, self.spans.at(("states", self.index, "path", i)))
            for i, w in enumerate(self.params.get("path") or ())
        )

    def param_span(self, name: str) -> Span:
        return self.spans.at(("states", self.index, name))


@dataclass(frozen=True, eq=False, slots=True)
class Transition(_Located):
    origin: str
    destination: str
    events: tuple[Event, ...]
    index: int
    spans: SpanTable = field(repr=False)
    event_types: frozenset[str] = field(default=frozenset(), repr=False)

    @property
    def where(self) -> Path:  # type: ignore[override]
        return ("transitions", self.index)


@dataclass(frozen=True, eq=False, slots=True)
class EnvObject(_Located):
    name: str
    shape: str
    data: Mapping[str, Any]
    spans: SpanTable = field(repr=False)
    where: Path = field(repr=False)

    @property
    def position(self) -> tuple[float, float, float]:
        return _vec(self.data.get("position"), (0.0, 0.0, 0.0))

    @property
    def orientation(self) -> tuple[float, float, float]:
        return _vec(self.data.get("orientation"), (0.0, 0.0, 0.0))

    @property
    def approach(self) -> tuple[float, float, float]:
        return _vec(self.data.get("approach"), (0.0, 0.0, -1.0))


@dataclass(frozen=True)
class Environment:
    objects: tuple[EnvObject, ...] = ()
    obstacles: tuple[EnvObject, ...] = ()
    surface: Mapping[str, Any] | None = None

    def object(self, name: str | None) -> EnvObject | None:
        """The named object, or the first one when `name` is None."""
        if name is None:
            return self.objects[0] if self.objects else None
        return next((o for o in self.objects if o.name == name), None)


@dataclass(frozen=True)
class Asm:
    """An abstract state machine (paper Sec. 3.1) with the spans of its source."""

    name: str
    initial: str | None
    states: tuple[State, ...]
    transitions: tuple[Transition, ...]
    environment: Environment
    data: Mapping[str, Any]
    spans: SpanTable

    @property
    def file(self) -> str:
        return self.spans.file

    @cached_property
    def _by_name(self) -> dict[str, State]:
        out: dict[str, State] = {}
        for s in self.states:
            out.setdefault(s.name, s)
        return out

    @cached_property
    def _outgoing(self) -> dict[str, list[Transition]]:
        out: dict[str, list[Transition]] = {}
        for t in self.transitions:
            out.setdefault(t.origin, []).append(t)
        return out

    def state(self, name: str) -> State | None:
        """The first state called `name`."""
        return self._by_name.get(name)

    def outgoing(self, name: str) -> list[Transition]:
        """The transitions leaving `name`, in file order."""
        return self._outgoing.get(name, [])

    def to_data(self) -> dict[str, Any]:
        """The canonical plain data (what the schema validates and bundles embed)."""
        return dict(self.data)

    @classmethod
    def from_data(cls, data: Mapping[str, Any], spans: SpanTable) -> Asm:
        """Build the model leniently: malformed entries (already diagnosed by the schema) are skipped."""
        states = tuple(_states(data, spans))
        if "initial" not in data and states:
            data = {**data, "initial": states[0].name}
        initial = data.get("initial") if isinstance(data.get("initial"), str) else None
        return cls(
            name=str(data.get("name") or _stem(spans.file)),
            initial=initial,
            states=states,
            transitions=tuple(_transitions(data, spans)),
            environment=_environment(data.get("environment"), spans),
            data=data,
            spans=spans,
        )


def _stem(file: str) -> str:
    from pathlib import PurePath

    return PurePath(file).stem or "asm"


def _vec(value: object, default: tuple[float, float, float]) -> tuple[float, float, float]:
    if isinstance(value, list | tuple) and len(value) == 3 and all(_is_number(v) for v in value):
        return (float(value[0]), float(value[1]), float(value[2]))
    return default


def _is_number(v: object) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def _waypoint(w: object, span: Span) -> Waypoint:
    w = w if isinstance(w, Mapping) else {}
    orientation = w.get("orientation")
    return Waypoint(
        position=_vec(w.get("position"), (0.0, 0.0, 0.0)),
        orientation=_vec(orientation, (0.0, 0.0, 0.0)) if orientation is not None else None,
        span=span,
    )


def _items(data: Mapping[str, Any], key: str) -> list[tuple[int, Mapping[str, Any]]]:
    value = data.get(key)
    if not isinstance(value, list):
        return []
    return [(i, item) for i, item in enumerate(value) if isinstance(item, Mapping)]


def _states(data: Mapping[str, Any], spans: SpanTable) -> list[State]:
    out = []
    for i, item in _items(data, "states"):
        name, kind = item.get("name"), item.get("type")
        if not isinstance(name, str) or not isinstance(kind, str):
            continue
        params = {k: v for k, v in item.items() if k not in ("name", "type")}
        out.append(State(name, kind, i, params, spans))
    return out


def _transitions(data: Mapping[str, Any], spans: SpanTable) -> list[Transition]:
    out = []
    shared: dict[frozenset[str], frozenset[str]] = {}  # one frozenset per distinct event set
    for i, item in _items(data, "transitions"):
        origin, destination = item.get("origin"), item.get("destination")
        if not isinstance(origin, str) or not isinstance(destination, str):
            continue
        events = []
        for k, ev in _items(item, "events"):
            if isinstance(ev.get("type"), str):
                duration = ev.get("duration")
                duration = float(duration) if _is_number(duration) else None
                events.append(Event(ev["type"], duration, spans, ("transitions", i, "events", k)))
        types = frozenset(e.type for e in events)
        out.append(Transition(origin, destination, tuple(events), i, spans, shared.setdefault(types, types)))
    return out


def _environment(env: object, spans: SpanTable) -> Environment:
    if not isinstance(env, Mapping):
        return Environment()

    def objects(key: str) -> tuple[EnvObject, ...]:
        return tuple(
            EnvObject(o["name"], str(o.get("shape", "box")), o, spans, ("environment", key, i))
            for i, o in _items(env, key)
            if isinstance(o.get("name"), str)
        )

    surface = env.get("surface")
    return Environment(
        objects("objects"), objects("obstacles"), surface if isinstance(surface, Mapping) else None
    )
