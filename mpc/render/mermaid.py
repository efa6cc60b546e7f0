"""Render stage: graph description -> Mermaid `flowchart LR` text (no graphviz needed).

Node ids are positional (`s0`, `s1`, ...) so state names that are Mermaid keywords (`end`)
cannot break the diagram; labels are quoted and entity-escaped (`#quot;`, `#lt;`, ...).
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any

from mpc.render.graph import (
    DIM_BORDER,
    DIM_FILL,
    DIM_TEXT,
    LEGEND_KINDS,
    STYLES,
    TAKEN,
    Graph,
    Node,
    build_graph,
)

# (open, close) brackets per kind; the shapes follow the DOT ones as closely as Mermaid allows
SHAPES: dict[str, tuple[str, str]] = {
    "move": ("(", ")"),
    "transport": ("[[", "]]"),
    "place": ("[\\", "/]"),
    "push": (">", "]"),
    "grasp": ("{{", "}}"),
    "release": ("[/", "\\]"),
    "slide": ("[/", "/]"),
    "success": ("(((", ")))"),
    "failure": ("((", "))"),
    "unknown": ("[", "]"),
}
_ENTITIES = (("#", "#35;"), ("&", "#amp;"), ('"', "#quot;"), ("<", "#lt;"), (">", "#gt;"))


def to_mermaid(data: Mapping[str, Any], trace: Mapping[str, Any] | None = None) -> str:
    """Mermaid flowchart text of an ASM or bundle dict (optionally highlighted by a trace)."""
    return flowchart(build_graph(data, trace))


def flowchart(graph: Graph) -> str:
    """Mermaid `flowchart LR` text drawing `graph`, legend included; ends with a newline."""
    ids = {node.id: f"s{i}" for i, node in enumerate(graph.nodes)}
    lines = ["---", f"title: {json.dumps(graph.title, ensure_ascii=False)}", "---"]
    lines += ["flowchart LR", *_class_defs()]
    lines += [f"    {ids[n.id]}{_shape(n.kind, _node_label(n))}:::{n.kind}" for n in graph.nodes]
    links, styles = _links(graph, ids)
    lines += links
    lines += _legend(graph.traced)  # after the real links: its ~~~ links come last in numbering
    lines += [f"    style {ids[n.id]} {_node_style(n)}" for n in graph.nodes if _node_style(n)]
    lines += styles
    return "\n".join(lines) + "\n"


def escape(text: str) -> str:
    """Escape text for a quoted Mermaid label; newlines become <br/>."""
    for char, entity in _ENTITIES:
        text = text.replace(char, entity)
    return text.replace("\r\n", "\n").replace("\n", "<br/>")


def _class_defs() -> list[str]:
    lines = []
    for kind, style in STYLES.items():
        width = "3px" if kind in ("success", "failure") else "1px"
        lines.append(
            f"    classDef {kind} fill:{style.fill},stroke:{style.border},"
            f"stroke-width:{width},color:#000"
        )
    lines.append("    classDef entry fill:#000,stroke:#000,color:#fff")
    return lines


def _legend(traced: bool) -> list[str]:
    names = [f"legend_{k}" for k in LEGEND_KINDS]
    lines = ['    subgraph legend ["Legend"]', "        direction LR"]
    lines += [f"        legend_{k}{_shape(k, escape(k))}:::{k}" for k in LEGEND_KINDS]
    if traced:
        names += ["legend_visited", "legend_not_visited"]
        lines.append('        legend_visited["visited"]')
        lines.append('        legend_not_visited["not visited"]')
        lines.append(f"        style legend_visited stroke:{TAKEN},stroke-width:3px")
        lines.append(
            f"        style legend_not_visited fill:{DIM_FILL},stroke:{DIM_BORDER},"
            f"color:{DIM_TEXT}"
        )
    lines.append("        " + " ~~~ ".join(names))
    lines.append("    end")
    return lines


def _shape(kind: str, label: str) -> str:
    opening, closing = SHAPES.get(kind, SHAPES["unknown"])
    return f'{opening}"{label}"{closing}'


def _node_label(node: Node) -> str:
    parts = [f"<b>{escape(node.lines[0])}</b>", *(escape(x) for x in node.lines[1:])]
    if node.final:
        parts.append("■ final state")
    return "<br/>".join(parts)


def _node_style(node: Node) -> str:
    if node.final:
        return f"stroke:{TAKEN},stroke-width:5px"
    if node.visited:
        return f"stroke:{TAKEN},stroke-width:3px"
    if node.visited is False:
        return f"fill:{DIM_FILL},stroke:{DIM_BORDER},color:{DIM_TEXT}"
    return ""


def _links(graph: Graph, ids: Mapping[str, str]) -> tuple[list[str], list[str]]:
    """Link lines and their linkStyle lines (Mermaid numbers links in definition order)."""
    links: list[str] = []
    taken: list[int] = []
    dimmed: list[int] = []
    if graph.initial is not None:
        links.append('    entry(("start")):::entry')
        links.append(f"    entry --> {ids[graph.initial]}")
    base = 1 if graph.initial is not None else 0
    for i, edge in enumerate(graph.edges):
        arrow = "==>" if edge.taken else "-->"
        label = _edge_label(edge.label_lines)
        links.append(f"    {ids[edge.origin]} {arrow}{label} {ids[edge.destination]}")
        if edge.taken:
            taken.append(base + i)
        elif edge.taken is False:
            dimmed.append(base + i)
    styles = []
    if taken:
        styles.append(f"    linkStyle {_csv(taken)} stroke:{TAKEN},stroke-width:3px,color:{TAKEN}")
    if dimmed:
        styles.append(f"    linkStyle {_csv(dimmed)} stroke:{DIM_BORDER},color:{DIM_TEXT}")
    return links, styles


def _edge_label(lines: Sequence[str]) -> str:
    return f'|"{"<br/>".join(escape(x) for x in lines)}"|' if lines else ""


def _csv(numbers: Sequence[int]) -> str:
    return ",".join(str(n) for n in numbers)
