"""Render stage: ASM and bundle plain data (optionally a run trace) to DOT, SVG/PNG/PDF, Mermaid.

Diagrams are drawn from plain data only (`Asm.to_data()`, a bundle dict, a trace dict), never
from live objects; graphviz is imported lazily, only by `mpc.render.dot`, only when drawing.
"""

from mpc.render.dot import to_dot
from mpc.render.graph import RenderError, build_graph, data_kind
from mpc.render.mermaid import to_mermaid
from mpc.render.output import SUFFIXES, render_bytes, render_to_file

__all__ = [
    "SUFFIXES",
    "RenderError",
    "build_graph",
    "data_kind",
    "render_bytes",
    "render_to_file",
    "to_dot",
    "to_mermaid",
]
