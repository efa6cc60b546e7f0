"""The YAML reader: the same model as the XML, built by the shared strict loader, spans from event marks."""

from __future__ import annotations

from typing import Any

from mpc.asm.model import Path, SpanTable
from mpc.asm.source import Source
from mpc.diagnostics import UNKNOWN_ELEMENT, YAML_SYNTAX, Diagnostic, Span
from mpc.strictload import Builder, Refused, yaml_error


class _AsmBuilder(Builder):
    """The shared builder, with the ASM under the top-level `statemachine:` key at path ()."""

    def child(self, path: Path, key: str) -> Path:
        return () if path == ("<root>",) and key == "statemachine" else (*path, key)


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
    builder = _AsmBuilder(source.file, depth)
    try:
        document = builder.document(source.raw, ("<root>",))
    except Refused as refused:
        return None, builder.spans, [*builder.diags, refused.diagnostic]
    except builder.yaml.YAMLError as err:
        return None, builder.spans, [*builder.diags, yaml_error(err, source.file)]
    if document is None:
        return None, builder.spans, [Diagnostic(YAML_SYNTAX, "the file is empty", Span(source.file, 1, 1),
                                                "an ASM in YAML is a mapping with one key, `statemachine:` "
                                                "(tasks/grasp_and_lift.yaml)")]
    top = builder.spans.at(("<root>",))
    if not isinstance(document, dict) or "statemachine" not in document:
        hint = "an ASM in YAML is a mapping with one key, `statemachine:`"
        return None, builder.spans, [Diagnostic(UNKNOWN_ELEMENT, "no `statemachine:` at the top", top, hint)]
    for key in document:
        if key != "statemachine":
            builder.diags.append(Diagnostic(UNKNOWN_ELEMENT, f"unknown top-level key '{key}'",
                                            builder.spans.at(("<root>", key)),
                                            "an ASM in YAML has one top-level key, `statemachine:`; "
                                            "put everything under it"))
    spans = builder.spans
    data = document["statemachine"]
    if not isinstance(data, dict):
        diag = Diagnostic(UNKNOWN_ELEMENT, "`statemachine:` must be a mapping", spans.at(()),
                          "write `states:` and `transitions:` under it (tasks/grasp_and_lift.yaml)")
        return None, spans, [*builder.diags, diag]
    _normalise_events(data, spans)
    return data, spans, builder.diags
