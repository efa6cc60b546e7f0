"""The YAML reader: the same model as the XML, read with a safe loader, with spans from node marks."""

from __future__ import annotations

import math
from typing import Any

import yaml

from mpc.asm.model import Path, SpanTable
from mpc.asm.source import Source
from mpc.diagnostics import FORBIDDEN, UNKNOWN_ELEMENT, YAML_SYNTAX, Diagnostic, Span

_CORE = "tag:yaml.org,2002:"
_ALLOWED_TAGS = {_CORE + t for t in ("str", "int", "float", "bool", "null", "map", "seq")}
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Refused(Exception):
    def __init__(self, diagnostic: Diagnostic) -> None:
        self.diagnostic = diagnostic


class _Walker:
    """Turns composed nodes into plain data, recording spans and refusing tags and aliases."""

    def __init__(self, file: str) -> None:
        self.spans = SpanTable(file)
        self.diags: list[Diagnostic] = []
        self.file = file
        self._seen: set[int] = set()
        self._constructor = yaml.SafeLoader("")

    def mark(self, node: yaml.Node) -> Span:
        m = node.start_mark
        return Span(self.file, m.line + 1, m.column + 1)

    def convert(self, node: yaml.Node, path: Path) -> Any:
        if id(node) in self._seen:
            hint = "write the value out; anchors and aliases are not supported in ASM files"
            raise _Refused(Diagnostic(FORBIDDEN, "YAML aliases are refused", self.mark(node), hint))
        self._seen.add(id(node))
        if node.tag not in _ALLOWED_TAGS:
            msg = f"YAML tag '{node.tag}' is refused: only plain scalars, lists and mappings"
            raise _Refused(Diagnostic(FORBIDDEN, msg, self.mark(node), "remove the tag"))
        self.spans.spans.setdefault(path, self.mark(node))
        if isinstance(node, yaml.MappingNode):
            return self.mapping(node, path)
        if isinstance(node, yaml.SequenceNode):
            return [self.convert(item, (*path, i)) for i, item in enumerate(node.value)]
        value = self._constructor.construct_object(node)
        if isinstance(value, float) and not math.isfinite(value):
            return node.value  # the schema reports a non-number here
        return value

    def mapping(self, node: yaml.MappingNode, path: Path) -> dict[Any, Any]:
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = self.convert(key_node, (*path, "<key>"))
            if not isinstance(key, str):
                key = str(key)
            if key in out:
                self.diags.append(
                    Diagnostic(UNKNOWN_ELEMENT, f"duplicate key '{key}'", self.mark(key_node),
                               "each key may appear once in a mapping")
                )
                continue
            self.spans[(*path, key)] = self.mark(key_node)
            out[key] = self.convert(value_node, (*path, key))
        return out


def _normalise_events(data: Any, spans: SpanTable) -> None:
    """YAML events are `name` or `{name: {attr: value}}`; canonical events are `{type: name, ...}`."""
    transitions = data.get("transitions") if isinstance(data, dict) else None
    for i, tr in enumerate(transitions if isinstance(transitions, list) else ()):
        events = tr.get("events") if isinstance(tr, dict) else None
        for k, ev in enumerate(events if isinstance(events, list) else ()):
            if isinstance(ev, str):
                events[k] = {"type": ev}
            elif isinstance(ev, dict) and len(ev) == 1:
                (name, attrs), = ev.items()
                attrs = attrs if isinstance(attrs, dict) else ({} if attrs is None else {"value": attrs})
                events[k] = {"type": name, **attrs}
                for attr in attrs:
                    spans[("transitions", i, "events", k, attr)] = spans.at(
                        ("transitions", i, "events", k, name, attr)
                    )


def read_yaml(source: Source) -> tuple[dict[str, Any] | None, SpanTable, list[Diagnostic]]:
    """Compose with the safe loader (no Python objects), then convert with spans."""
    walker = _Walker(source.file)
    try:
        node = yaml.compose(source.raw, Loader=_Loader)
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        span = Span(source.file, mark.line + 1, mark.column + 1) if mark else Span(source.file)
        msg = " ".join(filter(None, [err.context, err.problem])) or "malformed YAML"
        return None, walker.spans, [Diagnostic(YAML_SYNTAX, msg, span)]
    except yaml.YAMLError as err:
        return None, walker.spans, [Diagnostic(YAML_SYNTAX, str(err), Span(source.file))]
    if node is None:
        return None, walker.spans, [Diagnostic(YAML_SYNTAX, "the file is empty", Span(source.file))]
    try:
        document = walker.convert(node, ("<root>",))
    except _Refused as refused:
        return None, walker.spans, [refused.diagnostic]
    if not isinstance(document, dict) or "statemachine" not in document:
        hint = "an ASM in YAML is a mapping with one key, `statemachine:`"
        return None, walker.spans, [Diagnostic(UNKNOWN_ELEMENT, "no `statemachine:` at the top",
                                               walker.mark(node), hint)]
    extra = [k for k in document if k != "statemachine"]
    for key in extra:
        walker.diags.append(Diagnostic(UNKNOWN_ELEMENT, f"unknown top-level key '{key}'",
                                       walker.spans.at(("<root>", key))))
    # re-root the span table at the statemachine mapping
    root = ("<root>", "statemachine")
    spans = SpanTable(source.file, {p[2:]: s for p, s in walker.spans.spans.items() if p[:2] == root})
    spans[()] = walker.spans.at(root)
    data = document["statemachine"]
    if not isinstance(data, dict):
        return None, spans, [*walker.diags, Diagnostic(UNKNOWN_ELEMENT, "`statemachine:` must be a mapping",
                                                       spans.at(()))]
    _normalise_events(data, spans)
    return data, spans, walker.diags
