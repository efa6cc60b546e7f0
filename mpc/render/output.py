"""Render stage: write a diagram file, the format chosen by the output suffix, atomically."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from mpc.diagnostics import OUTPUT_SUFFIX, OUTPUT_UNWRITABLE, Span
from mpc.fileio import WriteError, check_output, write_atomic
from mpc.render import dot, mermaid
from mpc.render.graph import Graph, RenderError, build_graph

BINARY_SUFFIXES = {".svg": "svg", ".png": "png", ".pdf": "pdf"}  # through graphviz's dot
# The text back ends: suffix -> the function that writes a graph in that language.
TEXT_FORMATS: dict[str, Callable[[Graph], str]] = {
    ".dot": lambda graph: dot.digraph(graph).source,
    ".gv": lambda graph: dot.digraph(graph).source,
    ".mmd": mermaid.flowchart,
}
TEXT_SUFFIXES = tuple(TEXT_FORMATS)
SUFFIXES = (*BINARY_SUFFIXES, *TEXT_SUFFIXES)

__all__ = ["SUFFIXES", "RenderError", "render_bytes", "render_to_file"]


def render_to_file(
    data: Mapping[str, Any], out: Path | str, *, trace: Mapping[str, Any] | None = None
) -> None:
    """Draw an ASM or bundle dict (optionally a run trace over it) into `out`.

    .svg/.png/.pdf need the graphviz `dot` program; .dot/.gv and .mmd do not. The file is
    written by the output rule of mpc.fileio: on any error an existing `out` is left untouched.
    Raises DiagnosticError (before drawing) for an output path that cannot be written or has a
    suffix that is not a diagram format, RenderError for data that cannot be drawn.
    """
    out = check_output(out, suffixes=SUFFIXES, what="diagram")
    payload = render_bytes(data, out.suffix, trace=trace)
    try:
        write_atomic(out, payload)
    except WriteError as exc:
        raise RenderError(exc.diagnostics) from exc
    except OSError as exc:
        raise RenderError.of(OUTPUT_UNWRITABLE, f"cannot write '{out}': {exc.strerror or exc}",
                             Span.of_file(out), "check the disk space and the path; an existing "
                             "file there is unchanged") from exc


def render_bytes(
    data: Mapping[str, Any], suffix: str, *, trace: Mapping[str, Any] | None = None
) -> bytes:
    """The file content for an output suffix (".svg", ".dot", ".mmd", ...)."""
    suffix = suffix.lower()
    if suffix not in SUFFIXES:
        raise RenderError.of(OUTPUT_SUFFIX,
            f"cannot tell the diagram format from suffix '{suffix or '(none)'}'",
            hint=f"use one of {', '.join(SUFFIXES)}",
        )
    graph = build_graph(data, trace)
    if suffix in BINARY_SUFFIXES:
        return dot.pipe(graph, BINARY_SUFFIXES[suffix])
    return TEXT_FORMATS[suffix](graph).encode("utf-8")
