"""The XML reader: the paper's Fig. 2 format, parsed safely, into canonical data with spans."""

from __future__ import annotations

import math
import re
from typing import Any

from mpc import schema
from mpc.asm.model import Path, SpanTable
from mpc.asm.source import Source
from mpc.diagnostics import (
    BAD_VALUE,
    FORBIDDEN,
    UNKNOWN_ELEMENT,
    XML_SYNTAX,
    Diagnostic,
    Span,
    did_you_mean,
)

_FORBIDDEN = re.compile(rb"<!(DOCTYPE|ENTITY)", re.IGNORECASE)


class _Reader:
    def __init__(self, source: Source) -> None:
        self.source = source
        self.spans = SpanTable(source.file)
        self.diags: list[Diagnostic] = []
        self._cursors: dict[str, Any] = {}
        self._offset = -1

    # --- spans ------------------------------------------------------------------------------
    def span(self, el: Any) -> Span:
        """The span of an element's start tag: lxml gives the line, the text gives the column."""
        tag = el.tag
        it = self._cursors.get(tag)
        if it is None:
            pattern = re.compile(rb"<" + re.escape(tag.encode()) + rb"(?=[\s/>])")
            it = self._cursors[tag] = pattern.finditer(self.source.raw)
        match = next(it, None)
        if match is None:
            self._offset = -1
            return Span(self.source.file, el.sourceline or 1, 1)
        self._offset = match.start()
        return self.source.span(match.start())

    def attr_span(self, name: str, fallback: Span) -> Span:
        """The span of attribute `name` of the element whose span was taken last."""
        if self._offset < 0:
            return fallback
        end = self.source.raw.find(b">", self._offset)
        found = re.compile(rb"\s" + name.encode() + rb"\s*=").search(self.source.raw, self._offset, end)
        return self.source.span(found.start() + 1) if found else fallback

    def record(self, path: Path, span: Span) -> None:
        self.spans[path] = span

    def error(self, code: Any, message: str, span: Span, hint: str | None = None) -> None:
        self.diags.append(Diagnostic(code, message, span, hint))

    # --- values -----------------------------------------------------------------------------
    def value(self, section: str, key: str, el: Any, span: Span) -> Any:
        text = (el.text or "").strip()
        kind = schema.form(section, key)
        try:
            if kind == "number":
                return _finite(float(text))
            if kind == "numbers":
                return [_finite(float(t)) for t in text.split()]
        except ValueError:
            return text  # the schema reports the wrong form at this span
        if kind == "words":
            return text.split()
        return text

    def children(self, el: Any) -> list[Any]:
        out = []
        for child in el:
            if not isinstance(child.tag, str):
                continue  # comments and processing instructions
            out.append(child)
        return out

    def check_attrs(self, el: Any, span: Span, allowed: tuple[str, ...]) -> None:
        for name in el.attrib:
            if name not in allowed:
                hint = did_you_mean(name, allowed) or (
                    f"<{el.tag}> takes {', '.join(allowed)}" if allowed else f"<{el.tag}> takes none"
                )
                self.error(UNKNOWN_ELEMENT, f"unknown attribute '{name}' on <{el.tag}>", span, hint)

    # --- document ---------------------------------------------------------------------------
    def document(self, root: Any) -> dict[str, Any] | None:
        span = self.span(root)
        self.record((), span)
        if root.tag != "statemachine":
            self.error(UNKNOWN_ELEMENT, f"the root element is <{root.tag}>, not <statemachine>", span)
            return None
        self.check_attrs(root, span, ("name", "initial"))
        data: dict[str, Any] = {"states": [], "transitions": []}
        for key in ("name", "initial"):
            if key in root.attrib:
                data[key] = root.attrib[key]
                self.record((key,), self.attr_span(key, span))
        for child in self.children(root):
            handler = {"state": self.state, "transition": self.transition}.get(child.tag)
            if handler is not None:
                handler(child, data)
            elif child.tag == "environment" and "environment" not in data:
                self.environment(child, data)
            elif child.tag == "environment":
                self.error(UNKNOWN_ELEMENT, "a second <environment>: describe everything in one",
                           self.span(child))
            else:
                hint = did_you_mean(child.tag, ("state", "transition", "environment"))
                self.error(UNKNOWN_ELEMENT, f"unknown element <{child.tag}> in <statemachine>",
                           self.span(child), hint)
        return data

    def state(self, el: Any, data: dict[str, Any]) -> None:
        i = len(data["states"])
        span = self.span(el)
        self.record(("states", i), span)
        self.check_attrs(el, span, ("name", "type"))
        state: dict[str, Any] = {k: el.attrib[k] for k in ("name", "type") if k in el.attrib}
        for key in state:
            self.record(("states", i, key), self.attr_span(key, span))
        for child in self.children(el):
            cspan = self.span(child)
            key = child.tag
            if key in state:
                self.error(BAD_VALUE, f"parameter '{key}' is given twice in state", cspan)
                continue
            self.record(("states", i, key), cspan)
            if key == "path":
                state[key] = self.path(child, ("states", i, key))
            else:
                state[key] = self.value("parameters", key, child, cspan)
        data["states"].append(state)

    def path(self, el: Any, at: Path) -> list[dict[str, Any]]:
        waypoints: list[dict[str, Any]] = []
        for child in self.children(el):
            cspan = self.span(child)
            if child.tag == "position":
                self.record((*at, len(waypoints)), cspan)
                self.record((*at, len(waypoints), "position"), cspan)
                waypoints.append({"position": self.value("object", "position", child, cspan)})
            elif child.tag == "orientation" and waypoints and "orientation" not in waypoints[-1]:
                self.record((*at, len(waypoints) - 1, "orientation"), cspan)
                waypoints[-1]["orientation"] = self.value("object", "orientation", child, cspan)
            else:
                hint = "a <path> holds <position> elements, each optionally followed by <orientation>"
                self.error(UNKNOWN_ELEMENT, f"unexpected <{child.tag}> in <path>", cspan, hint)
        return waypoints

    def transition(self, el: Any, data: dict[str, Any]) -> None:
        i = len(data["transitions"])
        span = self.span(el)
        self.record(("transitions", i), span)
        self.check_attrs(el, span, ("origin", "destination"))
        tr: dict[str, Any] = {k: el.attrib[k] for k in ("origin", "destination") if k in el.attrib}
        for key in tr:
            self.record(("transitions", i, key), self.attr_span(key, span))
        events = []
        for child in self.children(el):
            espan = self.span(child)
            self.record(("transitions", i, "events", len(events)), espan)
            event: dict[str, Any] = {"type": child.tag}
            for name, text in child.attrib.items():
                self.record(("transitions", i, "events", len(events), name), self.attr_span(name, espan))
                try:
                    event[name] = _finite(float(text)) if name == "duration" else text
                except ValueError:
                    event[name] = text
            events.append(event)
        tr["events"] = events
        data["transitions"].append(tr)

    def environment(self, el: Any, data: dict[str, Any]) -> None:
        span = self.span(el)
        self.record(("environment",), span)
        env: dict[str, Any] = {}
        for child in self.children(el):
            cspan = self.span(child)
            if child.tag == "surface":
                self.record(("environment", "surface"), cspan)
                env["surface"] = self.fields(child, "surface", ("environment", "surface"))
            elif child.tag in ("object", "obstacle"):
                key = child.tag + "s"
                items = env.setdefault(key, [])
                at = ("environment", key, len(items))
                self.record(at, cspan)
                self.check_attrs(child, cspan, ("name",))
                item = {"name": child.attrib["name"]} if "name" in child.attrib else {}
                item.update(self.fields(child, "object", at))
                items.append(item)
            else:
                hint = did_you_mean(child.tag, ("surface", "object", "obstacle"))
                self.error(UNKNOWN_ELEMENT, f"unknown element <{child.tag}> in <environment>", cspan, hint)
        data["environment"] = env

    def fields(self, el: Any, section: str, at: Path) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for child in self.children(el):
            cspan = self.span(child)
            self.record((*at, child.tag), cspan)
            out[child.tag] = self.value(section, child.tag, child, cspan)
        return out


def _finite(x: float) -> float:
    if not math.isfinite(x):
        raise ValueError("not finite")
    return x


def read_xml(source: Source) -> tuple[dict[str, Any] | None, SpanTable, list[Diagnostic]]:
    """Parse XML with entities, DTDs and network access off; DOCTYPE and ENTITY are refused."""
    from lxml import etree

    reader = _Reader(source)
    forbidden = _FORBIDDEN.search(source.raw)
    if forbidden:
        msg = f"<!{forbidden.group(1).decode().upper()}> is not allowed: DTDs and entities are refused"
        hint = "remove the DOCTYPE; an ASM needs no entities or DTD"
        return None, reader.spans, [Diagnostic(FORBIDDEN, msg, source.span(forbidden.start()), hint)]
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
    )
    try:
        root = etree.fromstring(source.raw, parser)
    except etree.XMLSyntaxError as err:
        line, col = err.position if err.position else (1, 1)
        message = str(err.msg or err).split(", line ")[0]
        return None, reader.spans, [Diagnostic(XML_SYNTAX, message, Span(source.file, line, col))]
    data = reader.document(root)
    return data, reader.spans, reader.diags
