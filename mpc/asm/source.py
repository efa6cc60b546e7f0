"""Raw source handling shared by the readers: size limit, UTF-8, offsets to line and column."""

from __future__ import annotations

import bisect
import re
from array import array
from dataclasses import dataclass, field
from functools import cache
from typing import Any

from mpc.diagnostics import BAD_ENCODING, FILE_TOO_LARGE, Diagnostic, Span
from mpc.strictload import MAX_ASM_BYTES

MAX_BYTES = MAX_ASM_BYTES  # the limit and its reason: mpc/strictload.py


@dataclass
class Source:
    """The bytes of one file with a line index for turning offsets into spans."""

    file: str
    raw: bytes
    _index: Any = field(default=None, repr=False)

    @property
    def _starts(self) -> Any:
        """Offsets of line starts, built on the first diagnostic (a valid file never needs it)."""
        if self._index is None:
            starts, i = array("q", [0]), self.raw.find(b"\n")
            while i != -1:
                starts.append(i + 1)
                i = self.raw.find(b"\n", i + 1)
            self._index = starts
        return self._index

    def span(self, offset: int) -> Span:
        """The span of a byte offset (column counted in characters)."""
        line = bisect.bisect_right(self._starts, offset) - 1
        start = self._starts[line]
        col = len(self.raw[start:offset].decode("utf-8", "replace")) + 1
        return Span(self.file, line + 1, col)

    def attribute_span(self, offset: int, name: str) -> Span:
        """The span of attribute `name` in the start tag at `offset` (the tag's span if absent)."""
        end = self.raw.find(b">", offset)
        found = _attribute(name).search(self.raw, offset, end if end != -1 else len(self.raw))
        return self.span(found.start() + 1 if found else offset)

    def line_text(self, line: int) -> str:
        if not 1 <= line <= len(self._starts):
            return ""
        start = self._starts[line - 1]
        end = self._starts[line] - 1 if line < len(self._starts) else len(self.raw)
        return self.raw[start:end].decode("utf-8", "replace").rstrip("\r")


@cache
def _attribute(name: str) -> re.Pattern[bytes]:
    return re.compile(rb"\s" + re.escape(name.encode()) + rb"\s*=")


def admit(file: str, raw: bytes, max_bytes: int = MAX_BYTES) -> tuple[Source | None, list[Diagnostic]]:
    """Refuse oversized or non-UTF-8 input before any parser sees it."""
    if len(raw) > max_bytes:
        msg = f"file is {len(raw):,} bytes, over the limit of {max_bytes:,} bytes ({max_bytes >> 20} MiB)"
        return None, [Diagnostic(FILE_TOO_LARGE, msg, Span(file, 1, 1), hint="split the task into actions")]
    try:
        raw.decode("utf-8")
    except UnicodeDecodeError as err:
        source = Source(file, raw)
        msg = f"invalid UTF-8: byte 0x{raw[err.start]:02x} cannot start or continue a character"
        return None, [Diagnostic(BAD_ENCODING, msg, source.span(err.start), hint="save the file as UTF-8")]
    return Source(file, raw), []
