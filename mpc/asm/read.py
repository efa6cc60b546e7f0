"""Reading an ASM file: admit the bytes, parse XML or YAML, validate against the schema, build the model."""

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


def read_bytes(raw: bytes, file: str, max_bytes: int = MAX_BYTES) -> tuple[Asm | None, list[Diagnostic]]:
    """Read an ASM from bytes: the model (None when unreadable) and every diagnostic found."""
    from mpc.check.schema import schema_diagnostics

    source, diags = admit(file, raw, max_bytes)
    if source is None:
        return None, diags
    data, spans, diags = parse(source)
    if data is None:
        return None, diags
    diags = diags + list(schema_diagnostics(data, spans))
    return Asm.from_data(data, spans), diags


def load(path: str | FsPath, max_bytes: int = MAX_BYTES) -> tuple[Asm | None, list[Diagnostic]]:
    """Read an ASM file; see `read_bytes`."""
    from mpc.diagnostics import DiagnosticError
    from mpc.strictload import read_bounded

    try:
        raw = read_bounded(path, max_bytes, "task file")
    except DiagnosticError as err:
        return None, list(err.diagnostics)
    return read_bytes(raw, str(path), max_bytes)

