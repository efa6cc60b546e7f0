"""The YAML reader: the same model as the XML, read with a safe loader, with spans from event marks."""

from __future__ import annotations

import math
import sys
from typing import Any

import yaml

from mpc.asm.model import Path, SpanTable
from mpc.asm.source import Source
from mpc.diagnostics import FORBIDDEN, UNKNOWN_ELEMENT, YAML_SYNTAX, Diagnostic, Span

_CORE = "tag:yaml.org,2002:"
_PLAIN = {_CORE + t for t in ("str", "int", "float", "bool", "null")}
_COLLECTIONS = {_CORE + "map", _CORE + "seq"}
_Parser = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Refused(Exception):
    def __init__(self, diagnostic: Diagnostic) -> None:
        self.diagnostic = diagnostic


class _Builder:
    """Builds plain data straight from the parser's events (no node tree), recording spans.

    Tags other than the core scalars, lists and mappings are refused, and so are aliases: with
    no node tree and no aliases, memory follows the data and an alias bomb cannot expand.
    """

    def __init__(self, file: str, depth: int | None = None) -> None:
        self.depth = depth  # record spans of paths up to this length (None: all)
        self.file = file
        self.spans = SpanTable(file)
        self.diags: list[Diagnostic] = []
        self._resolver = yaml.resolver.Resolver()
        self._constructor = yaml.constructor.SafeConstructor()

    def mark(self, event: Any) -> Span:
        m = event.start_mark
        return Span(self.file, m.line + 1, m.column + 1)

    def scalar(self, event: Any) -> Any:
        tag = event.tag
        if tag is None or tag == "!":
            tag = self._resolver.resolve(yaml.ScalarNode, event.value, event.implicit)
        if tag not in _PLAIN:
            raise _Refused(self._tag_refused(tag, event))
        if tag == _CORE + "str":
            value = event.value
            return sys.intern(value) if len(value) <= 64 else value  # names and enum values repeat
        node = yaml.ScalarNode(tag, event.value, event.start_mark, event.end_mark)
        # the tag's constructor directly: construct_object would keep every node (with its marks)
        # in the constructor's cache for the whole read
        value = self._constructor.yaml_constructors[tag](self._constructor, node)
        if isinstance(value, float) and not math.isfinite(value):
            return event.value  # the schema reports a non-number here
        return value

    def _tag_refused(self, tag: str, event: Any) -> Diagnostic:
        msg = f"YAML tag '{tag}' is refused: only plain scalars, lists and mappings"
        return Diagnostic(FORBIDDEN, msg, self.mark(event), "remove the tag")

    def value(self, events: Any, event: Any, path: Path | None) -> Any:
        """The value starting with `event`, its span recorded at `path` unless the key's was (or
        `path` is None: mapping keys, and numbers in a list, which point at their list)."""
        number_in_list = (isinstance(event, yaml.ScalarEvent) and path and isinstance(path[-1], int)
                          and event.implicit[0] and event.value[:1] in "-+.0123456789")
        if path is not None and not number_in_list and (self.depth is None or len(path) <= self.depth):
            self.spans.spans.setdefault(path, self.mark(event))
        if isinstance(event, yaml.AliasEvent):
            hint = "write the value out; anchors and aliases are not supported in ASM files"
            raise _Refused(Diagnostic(FORBIDDEN, "YAML aliases are refused", self.mark(event), hint))
        if isinstance(event, yaml.ScalarEvent):
            return self.scalar(event)
        if event.tag not in (None, "!") and event.tag not in _COLLECTIONS:
            raise _Refused(self._tag_refused(event.tag, event))
        if isinstance(event, yaml.SequenceStartEvent):
            out: list[Any] = []
            for item in iter(lambda: next(events), None):
                if isinstance(item, yaml.SequenceEndEvent):
                    return out
                out.append(self.value(events, item, (*path, len(out))))
        return self.mapping(events, path)  # type: ignore[arg-type]

    def mapping(self, events: Any, path: Path) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key_event in iter(lambda: next(events), None):
            if isinstance(key_event, yaml.MappingEndEvent):
                return out
            key = self.value(events, key_event, None)
            key = sys.intern(key if isinstance(key, str) else str(key))
            value_event = next(events)
            if key in out:
                self.diags.append(Diagnostic(UNKNOWN_ELEMENT, f"duplicate key '{key}'", self.mark(key_event),
                                             "each key may appear once in a mapping"))
                self.value(events, value_event, None)
                continue
            # the ASM under the top-level `statemachine:` key is recorded from the root path ()
            child = () if path == ("<root>",) and key == "statemachine" else (*path, key)
            if self.depth is None or len(child) <= self.depth:
                self.spans[child] = self.mark(key_event)
            out[key] = self.value(events, value_event, child)
        return out

    def document(self, raw: bytes) -> Any:
        events = iter(yaml.parse(raw, Loader=_Parser))
        documents = []
        for event in events:
            if isinstance(event, (yaml.StreamStartEvent, yaml.StreamEndEvent, yaml.DocumentEndEvent)):
                continue
            if isinstance(event, yaml.DocumentStartEvent):
                root = next(events)
                if isinstance(root, yaml.DocumentEndEvent):
                    continue
                documents.append(self.value(events, root, ("<root>",)))
                if len(documents) > 1:
                    raise _Refused(Diagnostic(YAML_SYNTAX, "more than one YAML document", self.mark(event),
                                              "an ASM file holds one document"))
        return documents[0] if documents else None


def _normalise_events(data: Any, spans: SpanTable) -> None:
    """YAML events are `name` or `{name: {attr: value}}`; canonical events are `{type: name, ...}`."""
    transitions = data.get("transitions") if isinstance(data, dict) else None
    for i, tr in enumerate(transitions if isinstance(transitions, list) else ()):
        events = tr.get("events") if isinstance(tr, dict) else None
        for k, ev in enumerate(events if isinstance(events, list) else ()):
            if isinstance(ev, str):
                events[k] = {"type": ev}
            elif isinstance(ev, dict) and len(ev) == 1:
                ((name, attrs),) = ev.items()
                attrs = attrs if isinstance(attrs, dict) else ({} if attrs is None else {"value": attrs})
                events[k] = {"type": name, **attrs}
                for attr in attrs:
                    written = ("transitions", i, "events", k, name, attr)
                    if written in spans.spans:  # recorded at full depth only
                        spans[("transitions", i, "events", k, attr)] = spans.spans[written]


def read_yaml(source: Source) -> tuple[dict[str, Any] | None, SpanTable, list[Diagnostic]]:
    """Parse with the safe parser (nothing is constructed but plain scalars).

    Spans are recorded down to the states and transitions only; the first diagnostic that needs
    a finer one (a parameter, a waypoint, an event) parses the file again recording all of them,
    so a valid file costs memory for its data, not for a span per node."""
    data, spans, diags = _read(source, depth=2)
    if data is not None:
        spans.detail = _details(source)
    return data, spans, diags


def _details(source: Source) -> Any:
    table: list[SpanTable] = []

    def detail(path: Any) -> Span | None:
        if not table:
            table.append(_read(source, depth=None)[1])
        return table[0].spans.get(tuple(path))

    return detail


def _read(source: Source, depth: int | None) -> tuple[dict[str, Any] | None, SpanTable, list[Diagnostic]]:
    builder = _Builder(source.file, depth)
    try:
        document = builder.document(source.raw)
    except _Refused as refused:
        return None, builder.spans, [refused.diagnostic]
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        span = Span(source.file, mark.line + 1, mark.column + 1) if mark else Span(source.file)
        msg = " ".join(filter(None, [err.context, err.problem])) or "malformed YAML"
        return None, builder.spans, [Diagnostic(YAML_SYNTAX, msg, span)]
    except yaml.YAMLError as err:
        return None, builder.spans, [Diagnostic(YAML_SYNTAX, str(err), Span(source.file))]
    if document is None:
        return None, builder.spans, [Diagnostic(YAML_SYNTAX, "the file is empty", Span(source.file))]
    top = builder.spans.at(("<root>",))
    if not isinstance(document, dict) or "statemachine" not in document:
        hint = "an ASM in YAML is a mapping with one key, `statemachine:`"
        return None, builder.spans, [Diagnostic(UNKNOWN_ELEMENT, "no `statemachine:` at the top", top, hint)]
    for key in document:
        if key != "statemachine":
            builder.diags.append(Diagnostic(UNKNOWN_ELEMENT, f"unknown top-level key '{key}'",
                                            builder.spans.at(("<root>", key))))
    spans = builder.spans
    data = document["statemachine"]
    if not isinstance(data, dict):
        diag = Diagnostic(UNKNOWN_ELEMENT, "`statemachine:` must be a mapping", spans.at(()))
        return None, spans, [*builder.diags, diag]
    _normalise_events(data, spans)
    return data, spans, builder.diags
