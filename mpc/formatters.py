"""Output of diagnostics: one formatter class per `--format` (like mypy's error_formatter.py).

A formatter turns diagnostics into text and never prints; the CLI picks one per invocation and
routes every diagnostic of every command through it. `text` is for people (rustc style, printed
as the diagnostics come), `json` and `sarif` for tools (one document at the end).
"""

from __future__ import annotations

import json
import os
import stat
from collections.abc import Sequence
from pathlib import Path
from typing import Any, ClassVar
from urllib.parse import quote

from mpc.diagnostics import CODES, Diagnostic, Severity, valid_data, valid_text

SARIF_SCHEMA = "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/sarif-schema-2.1.0.json"
ECHO_WIDTH = 200  # at most this many characters of a source line are echoed, centred on the caret
_COLOURS = {"error": "red", "warning": "yellow", "note": "cyan"}


class ErrorFormatter:
    """Diagnostics to text. `streams`: printed batch by batch (text) or as one document (the rest).

    `shape` is "list" for commands whose output *is* the diagnostics (validate, compile: a JSON
    list) and "result" for commands with a result of their own (targets, explain, run, render,
    experiment: their errors come as `{"diagnostics": [...]}` instead of the result)."""

    name: ClassVar[str]
    streams: ClassVar[bool] = False

    def batch(self, diagnostics: Sequence[Diagnostic]) -> str:
        """The text of some diagnostics, for a streaming formatter; "" for the others."""
        return ""

    def document(self, diagnostics: Sequence[Diagnostic], *, shape: str = "list") -> str | None:
        """The whole output of an invocation, or None when the formatter has printed as it went."""
        return None


class TextFormatter(ErrorFormatter):
    """rustc style: `file:line:col: error[CODE] message`, the source line with a caret, help, notes.

    Each file is read and indexed once per invocation, so printing is linear in the number of
    diagnostics; a line longer than ECHO_WIDTH characters is cut to a window around the caret."""

    name = "text"
    streams = True

    def __init__(self, colour: bool = True) -> None:
        self.colour = colour
        self._sources: dict[str, Any] = {}
        self._last: dict[str, tuple[int, str]] = {}  # per file: the last line decoded

    def batch(self, diagnostics: Sequence[Diagnostic]) -> str:
        return "".join(self.format(d) + "\n\n" for d in diagnostics)

    def format(self, d: Diagnostic) -> str:
        level = d.level.value
        tag = f"{level}[{d.code.code}]"
        if self.colour:
            import click

            tag = click.style(tag, fg=_COLOURS.get(level), bold=True)
        span = d.span
        if not span.file:
            return self._tail(f"mpc: {tag} {d.message}", d, " ")
        if not span.has_position:
            return self._tail(f"{span.file}: {tag} {d.message}", d, " ")
        lines = [f"{span.file}:{span.line}:{span.col}: {tag} {d.message}"]
        gutter = " " * len(str(span.line))
        text, caret = _window(self.line_text(span.file, span.line), span.col)
        if text:
            lines += [f"{gutter} |", f"{span.line} | {text}", f"{gutter} | {caret}^"]
        return self._tail("\n".join(lines), d, gutter)

    @staticmethod
    def _tail(head: str, d: Diagnostic, gutter: str) -> str:
        lines = [head]
        if d.hint:
            lines.append(f"{gutter} = help: {d.hint}")
        lines += [f"{gutter} = note: {n}" for n in d.notes]
        return "\n".join(lines)

    def line_text(self, file: str, line: int) -> str:
        """One line of `file`, from its line index (built once); "" when unavailable."""
        last = self._last.get(file)
        if last is not None and last[0] == line:
            return last[1]
        source = self._source(file)
        text = source.line_text(line) if source is not None else ""
        self._last[file] = (line, text)
        return text

    def _source(self, file: str) -> Any:
        if file not in self._sources:
            from mpc.asm.source import MAX_BYTES, Source

            self._sources[file] = None
            try:  # only a regular file: a pipe cannot be read twice, a FIFO or device must not be opened
                if stat.S_ISREG(os.stat(file).st_mode):
                    with open(file, "rb") as fh:
                        self._sources[file] = Source(file, fh.read(MAX_BYTES))
            except OSError:
                pass
        return self._sources[file]


def _window(text: str, col: int) -> tuple[str, str]:
    """The part of `text` to echo and the padding that puts a caret under column `col`."""
    before = max(col - 1, 0)
    start = 0
    if len(text) > ECHO_WIDTH:
        start = min(max(before - ECHO_WIDTH // 2, 0), len(text) - ECHO_WIDTH)
        end = start + ECHO_WIDTH
        shown = ("..." if start else "") + text[start:end] + ("..." if end < len(text) else "")
    else:
        shown = text
    lead = "   " if start else ""
    pad = lead + "".join("\t" if ch == "\t" else " " for ch in text[start:before])
    return shown, pad


class JsonFormatter(ErrorFormatter):
    """A list of diagnostic objects (`Diagnostic.to_data`), or `{"diagnostics": [...]}` in place
    of a command's result."""

    name = "json"

    def document(self, diagnostics: Sequence[Diagnostic], *, shape: str = "list") -> str | None:
        items = [d.to_data() for d in diagnostics]
        return json.dumps(items if shape == "list" else {"diagnostics": items}, indent=2)


class SarifFormatter(ErrorFormatter):
    """SARIF 2.1.0: one run per invocation, the code table as the driver's rules, one result per
    diagnostic with its physical location (URI relative to the working directory)."""

    name = "sarif"

    def __init__(self, cwd: str | os.PathLike[str] | None = None) -> None:
        self.cwd = Path(cwd or os.getcwd()).resolve()

    def document(self, diagnostics: Sequence[Diagnostic], *, shape: str = "list") -> str | None:
        return json.dumps(self.log(diagnostics), indent=2)

    def log(self, diagnostics: Sequence[Diagnostic]) -> dict[str, Any]:
        from mpc import __version__

        index = {code: i for i, code in enumerate(CODES)}
        driver = {"name": "mpc", "version": __version__, "semanticVersion": __version__,
                  "rules": [_rule(c) for c in CODES.values()]}
        run = {"tool": {"driver": driver},
               "originalUriBaseIds": {"SRCROOT": {"uri": self.cwd.as_uri() + "/"}},
               "results": [self.result(d, index[d.code.code]) for d in diagnostics]}
        return {"$schema": SARIF_SCHEMA, "version": "2.1.0", "runs": [run]}

    def result(self, d: Diagnostic, rule_index: int) -> dict[str, Any]:
        out: dict[str, Any] = {"ruleId": d.code.code, "ruleIndex": rule_index,
                               "level": _LEVELS[d.level], "message": {"text": valid_text(d.message)}}
        if d.span.file:
            physical: dict[str, Any] = {"artifactLocation": self.artifact(d.span.file)}
            if d.span.has_position:
                physical["region"] = {"startLine": d.span.line, "startColumn": d.span.col}
            out["locations"] = [{"physicalLocation": physical}]
        extra = {k: valid_data(v) for k, v in (("hint", d.hint), ("notes", list(d.notes))) if v}
        if extra:
            out["properties"] = extra
        return out

    def artifact(self, file: str) -> dict[str, str]:
        path = Path(file).resolve()
        try:
            relative = path.relative_to(self.cwd)
        except ValueError:
            return {"uri": path.as_uri()}
        # quote() the bytes: a name that is not UTF-8 (surrogateescape) is percent-encoded as
        # they are, as Path.as_uri() does for an absolute one
        return {"uri": quote(os.fsencode(relative.as_posix())), "uriBaseId": "SRCROOT"}


_LEVELS = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.NOTE: "note"}


def _rule(code: Any) -> dict[str, Any]:
    return {"id": code.code, "name": code.name, "shortDescription": {"text": code.summary},
            "defaultConfiguration": {"level": _LEVELS[code.severity]}}


FORMATTERS: dict[str, type[ErrorFormatter]] = {
    cls.name: cls for cls in (TextFormatter, JsonFormatter, SarifFormatter)
}
