"""The XML reader: the paper's Fig. 2 format, parsed safely, into canonical data with spans."""

from __future__ import annotations

import io
import math
import re
import sys
from array import array
from typing import Any

from mpc import schema
from mpc.asm.model import Path, SpanTable
from mpc.asm.source import Source
from mpc.diagnostics import (
    BAD_ENCODING,
    BAD_VALUE,
    FORBIDDEN,
    UNKNOWN_ELEMENT,
    XML_SYNTAX,
    Diagnostic,
    Span,
    did_you_mean,
)

_FORBIDDEN = re.compile(rb"<!(DOCTYPE|ENTITY)", re.IGNORECASE)
# An encoding declaration other than UTF-8 would let lxml decode (UTF-7: `+ADw-!DOCTYPE`) what
# the byte checks above never saw; mpc reads UTF-8 only.
_DECLARED = re.compile(rb"""\A(?:\xef\xbb\xbf)?<\?xml[^>]*?\sencoding\s*=\s*["']([^"']*)["']""")
# xs:decimal / xs:double lexical forms (ASCII digits only: Python's float() also takes `0_3` and
# full-width digits, which the XSD refuses)
_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)
# comments, CDATA and processing instructions: masked before tags are looked for by offset, so a
# `<state>` inside a comment does not shift the spans of the elements after it
_OPAQUE = re.compile(rb"<!--.*?-->|<!\[CDATA\[.*?\]\]>|<\?.*?\?>", re.DOTALL)
_TOP = ("state", "transition", "environment")


class _Reader:
    """Turns elements into canonical data; spans are stored as byte offsets, resolved on demand."""

    def __init__(self, source: Source) -> None:
        self.source = source
        self.spans = SpanTable(source.file, source=source, refine=self.refine)
        self.diags: list[Diagnostic] = []
        self._cursors: dict[str, Any] = {}
        raw = source.raw
        opaque = b"<!" in raw or b"<?" in raw
        self._tags = _OPAQUE.sub(lambda m: b" " * len(m.group()), raw) if opaque else raw
        self.data: dict[str, Any] = {"states": [], "transitions": []}
        # where each state and transition starts: 8 bytes an item, instead of a span-table entry
        self.items: dict[str, array[int]] = {"states": array("q"), "transitions": array("q")}

    # --- spans ------------------------------------------------------------------------------
    def offset(self, el: Any) -> int:
        """The byte offset of an element's start tag (elements are visited in document order)."""
        tag = el.tag
        it = self._cursors.get(tag)
        if it is None:
            pattern = re.compile(rb"<" + re.escape(tag.encode()) + rb"(?=[\s/>])")
            it = self._cursors[tag] = pattern.finditer(self._tags)
        match = next(it, None)
        return match.start() if match else 0

    def error(self, code: Any, message: str, at: int, hint: str | None = None) -> None:
        self.diags.append(Diagnostic(code, message, self.source.span(at), hint))

    # --- values -----------------------------------------------------------------------------
    def value(self, section: str, key: str, el: Any) -> Any:
        text = (el.text or "").strip()
        kind = schema.form(section, key)
        try:
            if kind == "number":
                return _number(text)
            if kind == "numbers":
                return [_number(t) for t in text.split()]
        except ValueError:
            return text  # the schema reports the wrong form at this span
        if kind == "words":
            return [sys.intern(w) for w in text.split()]
        return sys.intern(text) if len(text) <= 64 else text  # names and enum values repeat a lot

    def check_attrs(self, el: Any, at: int, allowed: tuple[str, ...]) -> None:
        for name in el.attrib:
            if name not in allowed:
                hint = did_you_mean(name, allowed) or (
                    f"<{el.tag}> takes {', '.join(allowed)}" if allowed else f"<{el.tag}> takes none"
                )
                self.error(UNKNOWN_ELEMENT, f"unknown attribute '{name}' on <{el.tag}>", at, hint)

    def attributes(self, el: Any, at: int, names: tuple[str, ...]) -> dict[str, Any]:
        self.check_attrs(el, at, names)
        return {k: sys.intern(el.attrib[k]) for k in names if k in el.attrib}

    def refine(self, offset: int, rest: Path) -> Any:
        """The span of `rest` (attribute, parameter, waypoint, event) inside the element at `offset`.

        Only items (states, transitions) are recorded while reading, which keeps memory
        proportional to the model; finer spans are found in the text when a diagnostic asks.
        """
        raw = self._tags  # comments masked
        if rest[:1] in (("states",), ("transitions",)) and len(rest) > 1 and isinstance(rest[1], int):
            offsets = self.items[rest[0]]
            if not 0 <= rest[1] < len(offsets):
                return offset
            offset, rest = offsets[rest[1]], rest[2:]
        end = raw.find(b">", offset)
        for i, part in enumerate(rest):
            if part == "events" or (part == "position" and i > 0 and isinstance(rest[i - 1], int)):
                continue  # events are the transition's children; a waypoint's span is its <position>
            if isinstance(part, str):
                found = re.compile(rb"\s" + re.escape(part.encode()) + rb"\s*=").search(raw, offset, end)
                if found:
                    return (offset, part)
                child = re.compile(rb"<" + re.escape(part.encode()) + rb"(?=[\s/>])").search(raw, offset + 1)
                if child is None:
                    return offset
                offset, end = child.start(), raw.find(b">", child.start())
            elif i > 0 and rest[i - 1] == "events":
                tags = re.compile(rb"<(?![/!?])").finditer(raw, offset + 1)
                match = next((m for k, m in enumerate(tags) if k == part), None)
                if match is None:
                    return offset
                offset, end = match.start(), raw.find(b">", match.start())
            elif i > 0 and rest[i - 1] == "path":
                positions = re.compile(rb"<position(?=[\s/>])").finditer(raw, offset)
                match = next((m for k, m in enumerate(positions) if k == part), None)
                if match is None:
                    return offset
                offset, end = match.start(), raw.find(b">", match.start())
        return offset

    # --- document ---------------------------------------------------------------------------
    def root(self, el: Any) -> bool:
        at = self.offset(el)
        if el.tag.startswith("{"):  # in a namespace: the tag is {URI}NAME, no cursor matches it
            first = re.compile(rb"<(?![?!/])").search(self._tags)  # the root's start tag
            at = first.start() if first else 0
        self.spans[()] = at
        if el.tag.startswith("{"):
            uri, _, local = el.tag[1:].partition("}")
            self.error(UNKNOWN_ELEMENT, f"the root element <{local}> is in the XML namespace "
                       f"'{uri}': the ASM format has none", at,
                       "delete the xmlns attribute (and any prefix on the element names): the "
                       "root is a plain <statemachine> (README, The ASM format)")
            return False
        if el.tag != "statemachine":
            hint = ("an ASM is one <statemachine> element (no namespace) holding <state> and "
                    "<transition> elements")
            self.error(UNKNOWN_ELEMENT, f"the root element is <{el.tag}>, not <statemachine>", at, hint)
            return False
        self.data.update(self.attributes(el, at, ("name", "initial")))
        return True

    def top(self, el: Any) -> None:
        """One child of <statemachine>, complete."""
        if el.tag == "state":
            self.state(el)
        elif el.tag == "transition":
            self.transition(el)
        elif el.tag == "environment" and "environment" not in self.data:
            self.environment(el)
        elif el.tag == "environment":
            self.error(UNKNOWN_ELEMENT, "a second <environment>: describe everything in one", self.offset(el),
                       "move its <surface>, <object> and <obstacle> elements into the first <environment>")
        else:
            self.error(UNKNOWN_ELEMENT, f"unknown element <{el.tag}> in <statemachine>", self.offset(el),
                       did_you_mean(el.tag, _TOP) or "<statemachine> holds <state>, <transition> and one "
                       "<environment>")

    def state(self, el: Any) -> None:
        at = self.offset(el)
        self.items["states"].append(at)
        state = self.attributes(el, at, ("name", "type"))
        for child in _children(el):
            c_at = self.offset(child)
            key = sys.intern(child.tag)
            if key in state:
                self.error(BAD_VALUE, f"parameter '{key}' is given twice in state", c_at,
                           f"keep one <{key}> in this state")
                continue
            if key == "path":
                state[key] = self.path(child)
            else:
                state[key] = self.value("parameters", key, child)
        self.data["states"].append(state)

    def path(self, el: Any) -> list[dict[str, Any]]:
        waypoints: list[dict[str, Any]] = []
        for child in _children(el):
            c_at = self.offset(child)
            if child.tag == "position":
                waypoints.append({"position": self.value("object", "position", child)})
            elif child.tag == "orientation" and waypoints and "orientation" not in waypoints[-1]:
                waypoints[-1]["orientation"] = self.value("object", "orientation", child)
            else:
                hint = "a <path> holds <position> elements, each optionally followed by <orientation>"
                self.error(UNKNOWN_ELEMENT, f"unexpected <{child.tag}> in <path>", c_at, hint)
        return waypoints

    def transition(self, el: Any) -> None:
        at = self.offset(el)
        self.items["transitions"].append(at)
        tr = self.attributes(el, at, ("origin", "destination"))
        events = []
        for child in _children(el):
            self.offset(child)  # keeps the per-tag cursors in document order
            event: dict[str, Any] = {"type": sys.intern(child.tag)}
            for name, text in child.attrib.items():
                try:
                    event[name] = _number(text) if name == "duration" else text
                except ValueError:
                    event[name] = text
            events.append(event)
        tr["events"] = events
        self.data["transitions"].append(tr)

    def environment(self, el: Any) -> None:
        self.spans[("environment",)] = self.offset(el)
        env: dict[str, Any] = {}
        for child in _children(el):
            c_at = self.offset(child)
            if child.tag == "surface":
                self.spans[("environment", "surface")] = c_at
                env["surface"] = self.fields(child, "surface", ("environment", "surface"))
            elif child.tag in ("object", "obstacle"):
                items = env.setdefault(child.tag + "s", [])
                at = ("environment", child.tag + "s", len(items))
                self.spans[at] = c_at
                item = self.attributes(child, c_at, ("name",))
                item.update(self.fields(child, "object", at))
                items.append(item)
            else:
                self.error(UNKNOWN_ELEMENT, f"unknown element <{child.tag}> in <environment>", c_at,
                           did_you_mean(child.tag, ("surface", "object", "obstacle"))
                           or "<environment> holds one <surface>, <object>s and <obstacle>s")
        self.data["environment"] = env

    def fields(self, el: Any, section: str, at: Path) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for child in _children(el):
            self.spans[(*at, child.tag)] = self.offset(child)
            out[child.tag] = self.value(section, child.tag, child)
        return out


def _children(el: Any) -> list[Any]:
    return [c for c in el if isinstance(c.tag, str)]  # skip comments and processing instructions


def _number(text: str) -> float:
    """A finite number in XSD's lexical form; ValueError otherwise (the schema then reports it)."""
    if not _NUMBER.fullmatch(text):
        raise ValueError(f"not a number: {text!r}")
    x = float(text)
    if not math.isfinite(x):
        raise ValueError("not finite")
    return x


def read_xml(source: Source) -> tuple[dict[str, Any] | None, SpanTable, list[Diagnostic]]:
    """Parse XML with entities, DTDs and network access off; DOCTYPE and ENTITY are refused.

    The document is read incrementally: each child of <statemachine> is converted when it ends and
    then freed, so memory follows the canonical data, not the element tree.
    """
    from lxml import etree

    reader = _Reader(source)
    declared = _DECLARED.match(source.raw)
    if declared and declared.group(1).lower() not in (b"utf-8", b"utf8"):
        name = declared.group(1).decode("ascii", "replace")
        msg = f"the file declares encoding '{name}': mpc reads UTF-8 only"
        hint = 'save the file as UTF-8 and declare encoding="UTF-8" (or no encoding)'
        return None, reader.spans, [Diagnostic(BAD_ENCODING, msg, source.span(declared.start(1)), hint)]
    forbidden = _FORBIDDEN.search(source.raw)
    if forbidden:
        msg = f"<!{forbidden.group(1).decode().upper()}> is not allowed: DTDs and entities are refused"
        hint = "remove the DOCTYPE; an ASM needs no entities or DTD"
        return None, reader.spans, [Diagnostic(FORBIDDEN, msg, source.span(forbidden.start()), hint)]
    etree.clear_error_log()  # the log is per thread and keeps earlier parses' errors: _syntax_error reads it
    events = etree.iterparse(
        io.BytesIO(source.raw), events=("start", "end"), resolve_entities=False, no_network=True,
        load_dtd=False, dtd_validation=False, huge_tree=False, remove_comments=True, remove_pis=True,
        encoding="utf-8",
    )
    depth, ok = 0, True
    try:
        for event, el in events:
            if event == "start":
                depth += 1
                if depth == 1:
                    ok = reader.root(el)
                continue
            depth -= 1
            if depth == 1 and ok:
                reader.top(el)
                el.clear()
                parent = el.getparent()
                while parent is not None and el.getprevious() is not None:
                    del parent[0]
    except etree.XMLSyntaxError as err:
        return None, reader.spans, [_syntax_error(err, source)]
    if not ok:
        return None, reader.spans, reader.diags
    return reader.data, reader.spans, reader.diags


_SYNTAX_HINT = ("fix the XML at this position: an ASM is one <statemachine> element holding <state> "
                "and <transition> elements")
_ENTITY_HINT = ("write & as &amp; and < as &lt;: only the five XML entities (&amp; &lt; &gt; &quot; "
                "&apos;) and character references are defined, since DTDs are refused")


def _syntax_error(err: Any, source: Source) -> Diagnostic:
    """MPC003 at the parser's first fatal error, with a hint. lxml's iterparse reports some errors
    (an undefined entity) only in its error log, with "no element found" at 0:0 as the message."""
    if not source.raw.strip():
        return Diagnostic(XML_SYNTAX, "the file is empty", Span(source.file, 1, 1),
                          "an ASM in XML is one <statemachine> element holding <state> and <transition> "
                          "elements (tasks/grasp_and_lift.xml)")
    line, col = err.position if err.position else (0, 0)
    message = str(err.msg or err).split(", line ")[0]
    logged = [e for e in getattr(err, "error_log", ()) if e.line > 0]
    if logged and (not line or message == "no element found"):
        line, col, message = logged[0].line, max(logged[0].column, 1), logged[0].message
    if not line:
        line, col = 1, 1
    hint = _ENTITY_HINT if "Entity" in message or "entity" in message else _SYNTAX_HINT
    return Diagnostic(XML_SYNTAX, message.strip(), Span(source.file, line, max(col, 1)), hint)
