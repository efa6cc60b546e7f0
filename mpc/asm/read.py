"""Reading an ASM file: admit the bytes, parse XML or YAML into plain data and spans, build the model.

Reading does not check: the schema, graph and parameter checks are the check stage's
(`mpc.check.validate_file`, `check_bytes`).
"""

from __future__ import annotations

from pathlib import Path as FsPath
from typing import Any

from mpc.asm.model import Asm, SpanTable
from mpc.asm.source import MAX_BYTES, Source, admit
from mpc.diagnostics import UNKNOWN_FORMAT, Diagnostic, Span

XML_SUFFIXES = (".xml", ".asm")
YAML_SUFFIXES = (".yaml", ".yml")


def kind_of(file: str, raw: bytes) -> str | None:
    suffix = FsPath(file).suffix.lower()
    if suffix in XML_SUFFIXES:
        return "xml"
    if suffix in YAML_SUFFIXES:
        return "yaml"
    head = raw.lstrip()[:1]
    if head == b"<":
        return "xml"
    return "yaml" if head else None


def parse(source: Source) -> tuple[dict[str, Any] | None, SpanTable, list[Diagnostic]]:
    """Canonical data and spans of `source`, without schema validation."""
    kind = kind_of(source.file, source.raw)
    if kind == "xml":
        from mpc.asm.read_xml import read_xml

        return read_xml(source)
    if kind == "yaml":
        from mpc.asm.read_yaml import read_yaml

        return read_yaml(source)
    hint = "name the file .xml or .yaml"
    return None, SpanTable(source.file), [Diagnostic(UNKNOWN_FORMAT, "empty or unknown format",
                                                      Span.of_file(source.file), hint)]


def parse_bytes(raw: bytes, file: str,
                max_bytes: int = MAX_BYTES) -> tuple[dict[str, Any] | None, SpanTable, list[Diagnostic]]:
    """Admit and parse bytes: the canonical data (None when unreadable), its spans, the
    reading diagnostics."""
    source, diags = admit(file, raw, max_bytes)
    if source is None:
        return None, SpanTable(file), diags
    return parse(source)


def read_bytes(raw: bytes, file: str, max_bytes: int = MAX_BYTES) -> tuple[Asm | None, list[Diagnostic]]:
    """Read an ASM from bytes, unchecked: the model (None when unreadable) and the reading
    diagnostics. The model of schema-invalid data keeps what it can (mpc.check reports why)."""
    data, spans, diags = parse_bytes(raw, file, max_bytes)
    if data is None:
        return None, diags
    return Asm.from_data(data, spans), diags


def read_file(path: str | FsPath, max_bytes: int = MAX_BYTES) -> tuple[bytes | None, list[Diagnostic]]:
    """The bytes of an ASM file (mpc.strictload's bounded read), or the diagnostics why not."""
    from mpc.diagnostics import DiagnosticError
    from mpc.strictload import read_bounded

    try:
        return read_bounded(path, max_bytes, "task file"), []
    except DiagnosticError as err:
        return None, list(err.diagnostics)


def load(path: str | FsPath, max_bytes: int = MAX_BYTES) -> tuple[Asm | None, list[Diagnostic]]:
    """Read an ASM file, unchecked; see `read_bytes`."""
    raw, diags = read_file(path, max_bytes)
    if raw is None:
        return None, diags
    return read_bytes(raw, str(path), max_bytes)

