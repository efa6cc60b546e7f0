"""Reading untrusted files, shared by every stage: bounded reads, strict YAML and JSON, spans.

Every file mpc reads (ASMs, embodiment descriptions, scenes, bundles, traces, campaign files) comes
through here, so every reader refuses the same things the same way, as coded diagnostics:
oversized input (checked before the whole file is read, so `/dev/zero` costs `max_bytes`), bytes
that are not UTF-8, YAML tags and aliases (no alias bomb can expand), duplicate keys, nesting
deeper than `MAX_DEPTH` (no RecursionError), integers longer than `MAX_INT_DIGITS` digits, NaN
and infinity. The loaders return plain data (dict, list, str, int, float, bool, None) and a
`SpanTable` (JSON path -> Span, falling back to the nearest recorded ancestor).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import stat
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from mpc.diagnostics import (
    BAD_ENCODING,
    BAD_KEY,
    BAD_NUMBER,
    DUPLICATE_KEY,
    FILE_TOO_LARGE,
    FORBIDDEN,
    JSON_SYNTAX,
    TOO_DEEP,
    UNREADABLE,
    YAML_SYNTAX,
    Diagnostic,
    DiagnosticError,
    Span,
)

Path = tuple[object, ...]  # a JSON path into plain data: ("states", 0, "movement")

MiB = 1 << 20
# Limits, each with its reason. A file over its limit is refused before it is read in full.
MAX_ASM_BYTES = 64 * MiB  # the 100,000-state benchmark ASM is 34 MiB (XML), 28 MiB (YAML)
MAX_DESCRIPTION_BYTES = 1 * MiB  # embodiment descriptions and scenes: the shipped ones are < 20 KiB
MAX_BUNDLE_BYTES = 512 * MiB  # the 100,000-state benchmark bundle is 316 MB (bench/compile.py)
MAX_TRACE_BYTES = 64 * MiB  # a trace lists visits and transitions: a 120 s run writes < 100 KiB
MAX_CAMPAIGN_BYTES = 256 * MiB  # results.jsonl: one ~1 KiB line a trial; 100,000 trials is 100 MiB
MAX_DEPTH = 64  # nesting of lists and mappings: ASMs, bundles and traces need about 10
MAX_INT_DIGITS = 64  # an integer longer than this is not a seed, count or index (2**64 has 20)
# and within the 64-bit range: a seed is < 2**64, and the bundle writer (orjson) writes no
# integer outside it (a description default of 10**30 was an internal error when written)
INT_MIN, INT_MAX = -(2 ** 63), 2 ** 64 - 1
_CHUNK = 1 * MiB  # what a pipe or device is read in


# --- span table ---------------------------------------------------------------------------------
class SpanTable:
    """Spans of plain data, keyed by JSON path; lookups fall back to the nearest parent.

    A reader may store a Span, or (cheaper, resolved only when asked) a byte offset into its
    source, or an (offset, attribute) pair for an XML attribute of the element at that offset.
    """

    def __init__(self, file: str, spans: dict[Path, Any] | None = None, source: Any = None,
                 refine: Any = None) -> None:
        self.file = file
        self.spans: dict[Path, Any] = spans if spans is not None else {}
        self.source = source
        self.refine = refine  # (offset, rest of path) -> offset, for readers that record coarsely
        self.detail: Any = None  # path -> Span | None: finer spans recorded on demand

    def __setitem__(self, path: Path, span: Any) -> None:
        self.spans[path] = span

    def at(self, path: Path) -> Span:
        full = tuple(path)
        if self.detail is not None and full not in self.spans:
            while full:
                found = self.detail(full)
                if found is not None:
                    return found
                full = full[:-1]
            full = tuple(path)
        path = full
        while path:
            if path in self.spans:
                break
            path = path[:-1]
        value = self.spans.get(path, Span(self.file, 1, 1))
        if self.refine is not None and isinstance(value, int) and len(path) < len(full):
            value = self.refine(value, full[len(path):])
        return self._resolve(value)

    def _resolve(self, value: Any) -> Span:
        if isinstance(value, Span):
            return value
        if isinstance(value, int):
            return self.source.span(value)
        return self.source.attribute_span(*value)


@dataclass(frozen=True)
class Loaded:
    """What a loader returns: the plain data and where each part of it was written."""

    data: Any
    spans: SpanTable


# --- bytes --------------------------------------------------------------------------------------
def _refuse(code: Any, message: str, span: Span, hint: str | None = None) -> DiagnosticError:
    return DiagnosticError(Diagnostic(code, message, span, hint))


def too_large(file: str, size: int | None, max_bytes: int, what: str) -> DiagnosticError:
    size_text = f" is {size:,} bytes," if size is not None else " goes on"  # a pipe or device
    return _refuse(FILE_TOO_LARGE, f"the {what}{size_text} over the limit of {max_bytes:,} bytes "
                   f"({_human(max_bytes)})", Span(file),
                   f"{_a(what)} {what} is at most {_human(max_bytes)}; check that this is the right file")


def _a(what: str) -> str:
    return "an" if what[:1].lower() in "aeiou" else "a"


def _human(n: int) -> str:
    return f"{n / MiB:g} MiB" if n >= MiB else f"{n:,} bytes"


def read_bounded(path: str | os.PathLike[str], max_bytes: int, what: str,
                 limit_of: Callable[[bytes], int] | None = None) -> bytes:
    """The bytes of `path`, refused (DiagnosticError) when there are more than `max_bytes`.

    A regular file's size is checked before reading; a pipe or device (`<(cat b.json)`,
    `/dev/zero`) is read in chunks up to `max_bytes + 1`, so it is read once and never beyond
    the limit. `limit_of(first chunk)`, when given, lowers the limit by what the file turns out
    to be. Directories and unreadable files are refused with MPC007.
    """
    file = os.fspath(path)
    file = file if isinstance(file, str) else file.decode("utf-8", "replace")
    try:
        with _open(file, what) as fh:
            info = os.fstat(fh.fileno())
            if stat.S_ISREG(info.st_mode) and info.st_size > max_bytes:
                raise too_large(file, info.st_size, max_bytes, what)
            first = min(info.st_size + 1, max_bytes + 1) if stat.S_ISREG(info.st_mode) else _CHUNK
            chunks, total = [], 0
            while total <= max_bytes:
                chunk = fh.read(min(first if not chunks else _CHUNK, max_bytes + 1 - total))
                if not chunk:
                    break
                if not chunks and limit_of is not None:
                    max_bytes = min(max_bytes, limit_of(chunk))
                    if stat.S_ISREG(info.st_mode) and info.st_size > max_bytes:
                        raise too_large(file, info.st_size, max_bytes, what)
                chunks.append(chunk)
                total += len(chunk)
    except IsADirectoryError:
        raise _refuse(UNREADABLE, f"'{file}' is a directory, not {_a(what)} {what}", Span(file),
                      f"give the path of {_a(what)} {what}") from None
    except OSError as err:
        raise _refuse(UNREADABLE, f"cannot read the {what}: {err.strerror or err}", Span(file),
                      "check the path and its permissions") from None
    if total > max_bytes:
        raise too_large(file, None, max_bytes, what)
    return b"".join(chunks)


PIPE_WAIT_S = 10.0  # s: `<(cat b.json)` delivers its first bytes at once; a FIFO nobody writes never does


def _open(file: str, what: str) -> Any:
    """`file` opened for reading, unbuffered. A FIFO is opened without blocking and given
    PIPE_WAIT_S for its first bytes (or its end): opening a named FIFO that no process writes
    blocked for ever (a stray FIFO in an --embodiments folder hung `mpc targets`)."""
    try:
        fifo = stat.S_ISFIFO(os.stat(file).st_mode)
    except OSError:
        fifo = False  # open() says why
    if not fifo:
        return open(file, "rb", buffering=0)
    import select

    fd = os.open(file, os.O_RDONLY | os.O_NONBLOCK)
    poller = select.poll()
    poller.register(fd, select.POLLIN | select.POLLHUP)
    if not poller.poll(PIPE_WAIT_S * 1000):
        os.close(fd)
        raise _refuse(UNREADABLE, f"nothing came through the pipe '{file}' in {PIPE_WAIT_S:g} s",
                      Span(file), f"give a file, or a pipe a process writes the {what} into")
    os.set_blocking(fd, True)
    return os.fdopen(fd, "rb", buffering=0)


def decode_utf8(raw: bytes, file: str) -> str:
    """`raw` as text; MPC002 at the first byte that is not UTF-8."""
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as err:
        line = raw.count(b"\n", 0, err.start) + 1
        start = raw.rfind(b"\n", 0, err.start) + 1
        col = len(raw[start:err.start].decode("utf-8", "replace")) + 1
        msg = f"invalid UTF-8: byte 0x{raw[err.start]:02x} cannot start or continue a character"
        raise _refuse(BAD_ENCODING, msg, Span(file, line, col), "save the file as UTF-8") from None


# --- YAML ---------------------------------------------------------------------------------------
_CORE = "tag:yaml.org,2002:"
_PLAIN = {_CORE + t for t in ("str", "int", "float", "bool", "null")}
_COLLECTIONS = {_CORE + "map", _CORE + "seq"}


def _yaml() -> Any:
    """PyYAML, imported on first use (a command that reads no YAML does not pay for it)."""
    import yaml

    return yaml


class Refused(Exception):
    """A builder's fatal refusal (tag, alias, depth, number, key): reading stops here."""

    def __init__(self, diagnostic: Diagnostic) -> None:
        super().__init__(diagnostic.message)
        self.diagnostic = diagnostic


class Builder:
    """Builds plain data straight from the parser's events (no node tree), recording spans.

    Tags other than the core scalars, lists and mappings are refused, and so are aliases: with
    no node tree and no aliases, memory follows the data and an alias bomb cannot expand.
    Nesting past `max_depth`, integers past `max_int_digits`, NaN, infinity and keys that are
    lists or mappings stop the read; duplicate keys are reported (`diags`) and the first kept.
    Readers that map paths differently (the ASM under `statemachine:`) override `child`.
    """

    def __init__(self, file: str, depth: int | None = None, *, max_depth: int = MAX_DEPTH,
                 max_int_digits: int = MAX_INT_DIGITS) -> None:
        self.depth = depth  # record spans of paths up to this length (None: all)
        self.file = file
        self.max_depth = max_depth
        self.max_int_digits = max_int_digits
        self.spans = SpanTable(file)
        self.diags: list[Diagnostic] = []
        self.yaml = yaml = _yaml()
        self._resolver = yaml.resolver.Resolver()
        self._constructor = yaml.constructor.SafeConstructor()
        self._level = 0

    def mark(self, event: Any) -> Span:
        m = event.start_mark
        return Span(self.file, m.line + 1, m.column + 1)

    def child(self, path: Path, key: str) -> Path:
        """The path of `key` inside the mapping at `path`."""
        return (*path, key)

    def scalar(self, event: Any) -> Any:
        yaml = self.yaml
        tag = event.tag
        if tag is None or tag == "!":
            tag = self._resolver.resolve(yaml.ScalarNode, event.value, event.implicit)
            if tag not in _PLAIN:  # no tag written: YAML 1.1 reads the plain text as one
                raise Refused(self._implicit_refused(tag, event))
        if tag not in _PLAIN:
            raise Refused(self._tag_refused(tag, event))
        if tag == _CORE + "str":
            value = event.value
            return sys.intern(value) if len(value) <= 64 else value  # names and enum values repeat
        if tag == _CORE + "int" and sum(c.isdigit() for c in event.value) > self.max_int_digits:
            raise Refused(_long_int(self.mark(event), len(event.value), self.max_int_digits))
        node = yaml.ScalarNode(tag, event.value, event.start_mark, event.end_mark)
        # the tag's constructor directly: construct_object would keep every node (with its marks)
        # in the constructor's cache for the whole read
        value = self._constructor.yaml_constructors[tag](self._constructor, node)
        if isinstance(value, float) and not math.isfinite(value):
            raise Refused(_not_finite(self.mark(event), event.value))
        if isinstance(value, int) and not isinstance(value, bool) and not INT_MIN <= value <= INT_MAX:
            raise Refused(_out_of_range(self.mark(event), event.value))
        return value

    def _implicit_refused(self, tag: str, event: Any) -> Diagnostic:
        """A plain scalar YAML 1.1 resolves to a type mpc does not read: a merge key `<<`, a
        date or time (`2024-01-01`), the value key `=`. The user wrote no tag, so the
        diagnostic names what they wrote and how to keep it text."""
        if tag == _CORE + "merge":
            return Diagnostic(FORBIDDEN, "YAML merge keys ('<<') are refused", self.mark(event),
                              "write the merged keys out in this mapping; anchors, aliases and "
                              "merge keys are not supported")
        kind = tag[len(_CORE):] if tag.startswith(_CORE) else tag
        return Diagnostic(FORBIDDEN, f"{event.value!r} reads as a YAML {kind}, which mpc does not "
                          "accept: only text, numbers, booleans and null", self.mark(event),
                          f"quote it to make it text: '{event.value}'")

    def _tag_refused(self, tag: str, event: Any) -> Diagnostic:
        msg = f"YAML tag '{tag}' is refused: only plain scalars, lists and mappings"
        return Diagnostic(FORBIDDEN, msg, self.mark(event), "remove the tag")

    def value(self, events: Any, event: Any, path: Path | None) -> Any:
        """The value starting with `event`, its span recorded at `path` unless the key's was (or
        `path` is None: mapping keys, skipped duplicates, and numbers in a list, which point at
        their list)."""
        yaml = self.yaml
        number_in_list = (isinstance(event, yaml.ScalarEvent) and path and isinstance(path[-1], int)
                          and event.implicit[0] and event.value[:1] in "-+.0123456789")
        if path is not None and not number_in_list and (self.depth is None or len(path) <= self.depth):
            self.spans.spans.setdefault(path, self.mark(event))
        if isinstance(event, yaml.AliasEvent):
            raise Refused(Diagnostic(FORBIDDEN, "YAML aliases are refused", self.mark(event),
                                     "write the value out; anchors and aliases are not supported"))
        if isinstance(event, yaml.ScalarEvent):
            return self.scalar(event)
        if event.tag not in (None, "!") and event.tag not in _COLLECTIONS:
            raise Refused(self._tag_refused(event.tag, event))
        self._level += 1
        if self._level > self.max_depth:
            raise Refused(too_deep(self.mark(event), self.max_depth))
        try:
            if isinstance(event, yaml.SequenceStartEvent):
                return self.sequence(events, path)
            return self.mapping(events, path)
        finally:
            self._level -= 1

    def sequence(self, events: Any, path: Path | None) -> list[Any]:
        yaml = self.yaml
        out: list[Any] = []
        for item in iter(lambda: next(events), None):
            if isinstance(item, yaml.SequenceEndEvent):
                return out
            out.append(self.value(events, item, None if path is None else (*path, len(out))))
        return out  # not reached: the parser ends every sequence it starts

    def mapping(self, events: Any, path: Path | None) -> dict[str, Any]:
        yaml = self.yaml
        out: dict[str, Any] = {}
        for key_event in iter(lambda: next(events), None):
            if isinstance(key_event, yaml.MappingEndEvent):
                return out
            if not isinstance(key_event, yaml.ScalarEvent | yaml.AliasEvent):
                kind = "list" if isinstance(key_event, yaml.SequenceStartEvent) else "mapping"
                raise Refused(Diagnostic(BAD_KEY, f"a {kind} used as a mapping key", self.mark(key_event),
                                         "a key is a plain word; write `name: value`"))
            key = self.value(events, key_event, None)
            key = sys.intern(key if isinstance(key, str) else str(key))
            value_event = next(events)
            if key in out:
                self.diags.append(Diagnostic(DUPLICATE_KEY, f"duplicate key '{key}'", self.mark(key_event),
                                             "each key may appear once in a mapping; remove one of them"))
                self.value(events, value_event, None)  # read (and checked), not kept
                continue
            child = None if path is None else self.child(path, key)
            if child is not None and (self.depth is None or len(child) <= self.depth):
                self.spans[child] = self.mark(key_event)
            out[key] = self.value(events, value_event, child)
        return out  # not reached: the parser ends every mapping it starts

    def document(self, raw: bytes, root: Path = ()) -> Any:
        """The one document of `raw` (None when empty); Refused or yaml.YAMLError otherwise."""
        yaml = self.yaml
        events = iter(yaml.parse(raw, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader)))
        documents = []
        for event in events:
            if isinstance(event, yaml.StreamStartEvent | yaml.StreamEndEvent | yaml.DocumentEndEvent):
                continue
            if isinstance(event, yaml.DocumentStartEvent):
                if documents:
                    raise Refused(Diagnostic(YAML_SYNTAX, "more than one YAML document", self.mark(event),
                                             "a file holds one document: remove the `---` and what follows"))
                first = next(events)
                if isinstance(first, yaml.DocumentEndEvent):
                    continue
                documents.append(self.value(events, first, root))
        return documents[0] if documents else None


def too_deep(span: Span, max_depth: int) -> Diagnostic:
    return Diagnostic(TOO_DEEP, f"lists and mappings nested more than {max_depth} deep", span,
                      f"flatten the structure; mpc reads at most {max_depth} levels")


def _long_int(span: Span, digits: int, max_digits: int) -> Diagnostic:
    return Diagnostic(BAD_NUMBER, f"an integer of {digits:,} digits (the limit is {max_digits})", span,
                      "write a number of ordinary size")


def _out_of_range(span: Span, text: str) -> Diagnostic:
    shown = text if len(text) <= 24 else text[:21] + "..."
    return Diagnostic(BAD_NUMBER, f"the integer {shown} is outside the 64-bit range "
                      f"({INT_MIN:,} to {INT_MAX:,})", span, "write a number of ordinary size")


def _checked_int(text: str) -> int:
    value = int(text)
    if not INT_MIN <= value <= INT_MAX:
        raise ValueError(f"mpc-int-range:{text}")
    return value


def _not_finite(span: Span, text: str) -> Diagnostic:
    shown = text if len(text) <= 20 else text[:17] + "..."
    return Diagnostic(BAD_NUMBER, f"'{shown}' is not a finite number: NaN and infinity are refused",
                      span, "write a finite number")


def yaml_error(err: Any, file: str) -> Diagnostic:
    """A parser error (a yaml.YAMLError) as MPC004 at its mark."""
    yaml = _yaml()
    if isinstance(err, yaml.MarkedYAMLError):
        mark = err.problem_mark or err.context_mark
        span = Span(file, mark.line + 1, mark.column + 1) if mark else Span(file)
        if "maximum nesting depth" in str(err.problem):  # libyaml's own limit (1,000 levels)
            return too_deep(span, MAX_DEPTH)
        msg = " ".join(filter(None, [err.context, err.problem])) or "malformed YAML"
        return Diagnostic(YAML_SYNTAX, msg, span, "fix the YAML syntax at this position")
    return Diagnostic(YAML_SYNTAX, str(err), Span(file), "save the file as UTF-8 YAML")


def load_yaml(raw: bytes, file: str, *, max_depth: int = MAX_DEPTH,
              max_int_digits: int = MAX_INT_DIGITS) -> Loaded:
    """Strict YAML: plain data and a span for every key and item; DiagnosticError listing what
    is refused (bad UTF-8, syntax, tags, aliases, duplicate keys, depth, huge integers, NaN)."""
    decode_utf8(raw, file)
    builder = Builder(file, max_depth=max_depth, max_int_digits=max_int_digits)
    try:
        data = builder.document(raw)
    except Refused as refused:
        raise DiagnosticError([*builder.diags, refused.diagnostic]) from None
    except builder.yaml.YAMLError as err:
        raise DiagnosticError([*builder.diags, yaml_error(err, file)]) from None
    if builder.diags:
        raise DiagnosticError(builder.diags)
    return Loaded(data, builder.spans)


# --- JSON ---------------------------------------------------------------------------------------
_STRING = re.compile(rb'"[^"\\]*(?:\\.[^"\\]*)*"', re.DOTALL)
_NOT_BRACKET = bytes(b for b in range(256) if b not in b"[]{}")
_OPEN_CLOSE = bytes.maketrans(b"{}", b"[]")
_RISKY_FLOAT = re.compile(rb"[eE]\+?[0-9]{3,}|[0-9]{300,}")  # could overflow to infinity
# a \uD800-\uDFFF escape: only an escape can make a surrogate (UTF-8 bytes cannot), and a lone one
# is no character: writing it back (the bundle hash, an output) was a UnicodeEncodeError
_SURROGATE_ESCAPE = re.compile(rb"\\u[dD][89a-fA-F][0-9a-fA-F]{2}")


class _Duplicate(Exception):
    def __init__(self, key: str) -> None:
        self.key = key


def _pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out = dict(pairs)
    if len(out) != len(pairs):
        seen: set[str] = set()
        raise _Duplicate(next(k for k, _ in pairs if k in seen or seen.add(k)))  # type: ignore[func-returns-value]
    return out


def _constant(name: str) -> Any:
    raise ValueError(f"mpc-not-finite:{name}")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"mpc-not-finite:{text}")
    return value


def _chars(raw: bytes, pos: int) -> int:
    """The character offset of byte offset `pos` in the UTF-8 `raw`."""
    return len(raw[:pos].decode("utf-8", "replace"))


def _span_of(text: str, file: str, pos: int) -> Span:
    line = text.count("\n", 0, pos) + 1
    return Span(file, line, pos - (text.rfind("\n", 0, pos) + 1) + 1)


def json_depth(raw: bytes, limit: int) -> int:
    """The nesting depth of the JSON `raw`, counted up to `limit + 1` without recursion.

    Strings are cut out, the rest reduced to its brackets; each pass of removing the innermost
    `[]` pairs takes one level off, so a bomb 100,000 deep costs `limit` passes over its brackets.
    """
    brackets = _STRING.sub(b"", raw).translate(_OPEN_CLOSE, _NOT_BRACKET)
    depth = 0
    while brackets and depth <= limit:
        shorter = brackets.replace(b"[]", b"")
        if len(shorter) == len(brackets):
            break  # unbalanced: json.loads reports where
        brackets, depth = shorter, depth + 1
    return depth


def load_json(raw: bytes, file: str, *, max_depth: int = MAX_DEPTH,
              max_int_digits: int = MAX_INT_DIGITS) -> Loaded:
    """Strict JSON: plain data; DiagnosticError for bad UTF-8, syntax (at its line:col), duplicate
    keys, nesting past `max_depth`, integers past `max_int_digits` digits, NaN and infinity.

    The span table records the document only (bundles and traces are written by machines)."""
    text = decode_utf8(raw, file)
    spans = SpanTable(file, {(): Span(file)})
    stripped = _STRING.sub(b"", raw)
    if json_depth(raw, max_depth) > max_depth:
        first = re.search(rb"[\[{]", raw)
        span = _span_of(text, file, _chars(raw, first.start() if first else 0))
        raise DiagnosticError(too_deep(span, max_depth))
    long_int = re.compile(rb"(?<![.0-9])[0-9]{%d,}(?![.eE0-9])" % (max_int_digits + 1))
    found = long_int.search(stripped)
    if found:
        where = long_int.search(raw)
        span = _span_of(text, file, _chars(raw, where.start() if where else 0))
        raise DiagnosticError(_long_int(span, len(found.group()), max_int_digits))
    risky = _RISKY_FLOAT.search(stripped) is not None
    wide = re.search(rb"[0-9]{19,}", stripped) is not None  # 2**63 has 19 digits
    try:
        data = json.loads(text, object_pairs_hook=_pairs, parse_constant=_constant,
                          parse_float=_finite_float if risky else None,
                          parse_int=_checked_int if wide else None)
    except _Duplicate as dup:
        found = list(re.finditer(re.escape(json.dumps(dup.key)) + r"\s*:", text))
        pos = found[1].start() if len(found) > 1 else 0
        raise _refuse(DUPLICATE_KEY, f"duplicate key '{dup.key}'", _span_of(text, file, pos),
                      "each key may appear once in an object; remove one of them") from None
    except json.JSONDecodeError as err:
        raise _refuse(JSON_SYNTAX, f"not valid JSON: {err.msg}",
                      Span(file, err.lineno, err.colno),
                      "the file is truncated or corrupted; write it again") from None
    except ValueError as err:
        message = str(err)
        if message.startswith("mpc-int-range:"):
            shown = message.removeprefix("mpc-int-range:")
            pos = text.find(shown)
            raise DiagnosticError(_out_of_range(_span_of(text, file, max(pos, 0)), shown)) from None
        if not message.startswith("mpc-not-finite:"):
            raise
        shown = message.removeprefix("mpc-not-finite:")
        pos = text.find(shown)
        raise DiagnosticError(_not_finite(_span_of(text, file, max(pos, 0)), shown)) from None
    escape = _SURROGATE_ESCAPE.search(raw)
    if escape is not None:
        _check_surrogates(data, raw, text, file, escape.start())
    return Loaded(data, spans)


def _check_surrogates(data: Any, raw: bytes, text: str, file: str, first: int) -> None:
    """MPC002 when a string of `data` holds a lone surrogate (a \\uD800 escape without its pair),
    placed at the first surrogate escape of `raw` (`first`); a pair (an emoji) passes."""
    try:
        json.dumps(data, ensure_ascii=False).encode("utf-8")
    except UnicodeEncodeError:
        raise _refuse(BAD_ENCODING, "a \\u escape of a lone surrogate (D800-DFFF) is not a character",
                      _span_of(text, file, _chars(raw, first)),
                      "write the character itself, or both halves of its surrogate pair") from None


_TOKEN = re.compile(rb'"(?:[^"\\]|\\.)*"|[{}\[\],:]', re.DOTALL)
MAX_LOCATE_BYTES = 16 * MiB  # a path is found by one pass over the tokens: about 1 s for 16 MiB


def json_span(raw: bytes, file: str, path: str | Path) -> Span:
    """Where the member or item at `path` ("fsm/transitions/0", or a tuple) begins in the JSON
    `raw`: the key of an object member, the first character of a list item; the file as a
    whole (line 0) when it is not there or `raw` is over MAX_LOCATE_BYTES. Used for bundles,
    whose loader records no spans (they are written by machines, and big)."""
    parts = [int(p) if isinstance(p, str) and p.isdigit() else p
             for p in (path.split("/") if isinstance(path, str) else path)]
    if len(raw) > MAX_LOCATE_BYTES or not parts:
        return Span.of_file(file)
    found = _locate(raw, parts)
    if found is None:
        return Span.of_file(file)
    text = raw[:found]
    line = text.count(b"\n") + 1
    col = len(text[text.rfind(b"\n") + 1:].decode("utf-8", "replace")) + 1
    return Span(file, line, col)


def _locate(raw: bytes, parts: list[Any]) -> int | None:
    # stack of [kind, index or key, start of the current item]; `depth` counts matched levels
    stack: list[list[Any]] = []
    expect_key = False
    for token in _TOKEN.finditer(raw):
        t = token.group()
        if t in (b"{", b"["):
            stack.append([t, 0 if t == b"[" else None, _skip_space(raw, token.end())])
            expect_key = t == b"{"
        elif t in (b"}", b"]"):
            stack.pop() if stack else None
            expect_key = False
        elif t == b",":
            if stack and stack[-1][0] == b"[":
                stack[-1][1] += 1
                stack[-1][2] = _skip_space(raw, token.end())
            expect_key = bool(stack) and stack[-1][0] == b"{"
        elif t == b":":
            expect_key = False
        elif expect_key and stack:
            stack[-1][1] = json.loads(t) if b"\\" in t else t[1:-1].decode("utf-8", "replace")
            stack[-1][2] = token.start()
        else:
            continue
        if len(stack) >= len(parts) and all(lv[1] == part for lv, part in zip(stack, parts, strict=False)):
            level = stack[len(parts) - 1]
            if level[0] == b"[" and raw[level[2]:level[2] + 1] in (b"]", b""):
                return None
            return int(level[2])
    return None


def _skip_space(raw: bytes, pos: int) -> int:
    while pos < len(raw) and raw[pos] in b" \t\r\n":
        pos += 1
    return pos


# --- data given in memory (the Python API) ------------------------------------------------------
def plain_problems(data: Any, span: Callable[[Path], Span], *, max_depth: int = MAX_DEPTH,
                   max_int_digits: int = MAX_INT_DIGITS) -> list[Diagnostic]:
    """What the file readers would have refused in plain data that came from no file (a scene or
    bundle mapping passed to the library): NaN and infinity, integers past `max_int_digits`
    digits, nesting past `max_depth` (a mapping that contains itself), non-string keys.
    `span(path)` places each finding; iterative, so no depth raises RecursionError."""
    found: list[Diagnostic] = []
    stack: list[tuple[Path, Any]] = [((), data)]
    while stack and len(found) < 100:
        path, value = stack.pop()
        if len(path) > max_depth:
            found.append(at_path(too_deep(span(path), max_depth), path))
        elif isinstance(value, float) and not math.isfinite(value):
            found.append(at_path(_not_finite(span(path), repr(value)), path))
        elif isinstance(value, int) and not isinstance(value, bool) and \
                value.bit_length() > 3.33 * max_int_digits:
            found.append(at_path(_long_int(span(path), len(str(value)), max_int_digits), path))
        elif isinstance(value, int) and not isinstance(value, bool) and not INT_MIN <= value <= INT_MAX:
            found.append(at_path(_out_of_range(span(path), str(value)), path))
        elif isinstance(value, dict):
            bad = [k for k in value if not isinstance(k, str)]
            found.extend(at_path(Diagnostic(BAD_KEY, f"the key {k!r} is not a string", span(path),
                                            "keys are names"), path) for k in bad[:1])
            stack.extend(((*path, k), v) for k, v in value.items())
        elif isinstance(value, list | tuple):
            stack.extend(((*path, i), v) for i, v in enumerate(value))
    return sorted(found, key=lambda d: d.sort_key())


def at_path(diagnostic: Diagnostic, path: Path) -> Diagnostic:
    """`diagnostic` with its message prefixed by the key path it concerns (data with no spans)."""
    where = "/".join(str(p) for p in path) or "top level"
    return dataclasses.replace(diagnostic, message=f"{where}: {diagnostic.message}")
