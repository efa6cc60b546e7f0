"""Render stage: write a diagram file, the format chosen by the output suffix, atomically."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from mpc.diagnostics import RENDER_FORMAT, RENDER_WRITE
from mpc.fileio import write_atomic
from mpc.render import dot, mermaid
from mpc.render.graph import RenderError, build_graph

BINARY_SUFFIXES = {".svg": "svg", ".png": "png", ".pdf": "pdf"}
TEXT_SUFFIXES = (".dot", ".gv", ".mmd")
SUFFIXES = (*BINARY_SUFFIXES, *TEXT_SUFFIXES)

__all__ = ["SUFFIXES", "RenderError", "render_bytes", "render_to_file"]


def render_to_file(
    data: Mapping[str, Any], out: Path | str, *, trace: Mapping[str, Any] | None = None
) -> None:
    """Draw an ASM or bundle dict (optionally a run trace over it) into `out`.

    .svg/.png/.pdf need the graphviz `dot` program; .dot/.gv and .mmd do not. The file is
    replaced atomically: on any error an existing `out` is left untouched.
    """
    out = Path(out)
    payload = render_bytes(data, out.suffix, trace=trace)
    _write_atomic(out, payload)


def render_bytes(
    data: Mapping[str, Any], suffix: str, *, trace: Mapping[str, Any] | None = None
) -> bytes:
    """The file content for an output suffix (".svg", ".dot", ".mmd", ...)."""
    suffix = suffix.lower()
    if suffix not in SUFFIXES:
        raise RenderError.of(RENDER_FORMAT,
            f"cannot tell the diagram format from suffix '{suffix or '(none)'}'",
            hint=f"use one of {', '.join(SUFFIXES)}",
        )
    graph = build_graph(data, trace)
    if suffix in BINARY_SUFFIXES:
        return dot.pipe(graph, BINARY_SUFFIXES[suffix])
    text = mermaid.flowchart(graph) if suffix == ".mmd" else dot.digraph(graph).source
    return text.encode("utf-8")


def _write_atomic(out: Path, payload: bytes) -> None:
    directory = out.parent if str(out.parent) else Path(".")
    if not directory.is_dir():
        raise RenderError.of(RENDER_WRITE, f"cannot write '{out}': directory '{directory}' does "
                             "not exist")
    try:
        write_atomic(out, payload)
    except OSError as exc:
        raise RenderError.of(RENDER_WRITE, f"cannot write '{out}': {exc.strerror or exc}") from exc
