"""Render stage: graph description -> graphviz DOT; the one module that imports graphviz.

graphviz is imported lazily, inside the functions, so `import mpc.render` costs nothing.
Every label is an HTML-like label built from escaped text, so quotes, <, >, & and newlines in
state names or parameters cannot break the DOT source.
"""

from __future__ import annotations

import html
import itertools
import math
import shutil
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from mpc.diagnostics import GRAPHVIZ, OUTPUT_SUFFIX
from mpc.render.graph import (
    DIM_BORDER,
    DIM_FILL,
    DIM_TEXT,
    LEGEND_KINDS,
    STYLES,
    TAKEN,
    Edge,
    Graph,
    Node,
    RenderError,
    build_graph,
)

if TYPE_CHECKING:
    import graphviz

NO_DOT = "the graphviz 'dot' program is needed for .svg, .png and .pdf output and is not on the PATH"
INSTALL_HINT = (
    "install it with 'apt-get install graphviz' (Debian/Ubuntu) or 'brew install graphviz' "
    "(macOS), or write .dot or .mmd output instead"
)
FORMATS = ("svg", "png", "pdf")
FONT = "Helvetica"
ENTRY_ID = "mpc_entry"
LEGEND_PREFIX = "mpc_legend_"


def to_dot(data: Mapping[str, Any], trace: Mapping[str, Any] | None = None) -> str:
    """DOT source of an ASM or bundle dict (optionally highlighted by a run trace)."""
    return digraph(build_graph(data, trace)).source


def digraph(graph: Graph) -> graphviz.Digraph:
    """A `graphviz.Digraph` drawing `graph`: states, transitions, entry arrow and legend."""
    import graphviz

    dot = graphviz.Digraph(name="mpc", graph_attr=_graph_attrs(graph))
    dot.attr("node", fontname=FONT, fontsize="11", style="filled", margin="0.15,0.08")
    dot.attr("edge", fontname=FONT, fontsize="10", arrowsize="0.8")
    _add_legend(dot, graph.traced)
    if graph.initial is not None:
        dot.node(ENTRY_ID, label="", shape="point", width="0.15", tooltip="initial state")
        dot.edge(ENTRY_ID, graph.initial, penwidth="1.5", tooltip="initial state")
    for node in graph.nodes:
        dot.node(node.id, label=_node_label(node), **_node_attrs(node))
    failures = {n.id for n in graph.nodes if n.kind == "failure"}
    for edge in graph.edges:
        attrs = _edge_attrs(edge)
        if edge.destination in failures:
            attrs["weight"] = "0"  # failure exits are side branches: keep the main flow straight
        dot.edge(edge.origin, edge.destination, label=_edge_label(edge), **attrs)
    return dot


def pipe(graph: Graph, fmt: str) -> bytes:
    """Lay out and render `graph` with the `dot` program; RenderError when that is impossible."""
    import graphviz

    if fmt not in FORMATS:
        raise RenderError.of(OUTPUT_SUFFIX, f"unsupported output format '{fmt}'",
                             hint=f"use one of {', '.join(FORMATS)}")
    if shutil.which("dot") is None:
        raise RenderError.of(GRAPHVIZ, NO_DOT, hint=INSTALL_HINT)
    try:
        return digraph(graph).pipe(format=fmt)
    except graphviz.ExecutableNotFound as exc:
        raise RenderError.of(GRAPHVIZ, NO_DOT, hint=INSTALL_HINT) from exc
    except graphviz.CalledProcessError as exc:
        detail = (exc.stderr or b"").decode("utf-8", "replace").strip()
        raise RenderError.of(GRAPHVIZ, f"graphviz 'dot' failed to render {fmt}: {detail}",
                             hint="write .dot output (mpc render ... -o out.dot) and run "
                                  f"'dot -T{fmt} out.dot' to see graphviz's own error; "
                                  "reinstalling graphviz fixes a broken one") from exc


# ---------------------------------------------------------------- attributes


def _graph_attrs(graph: Graph) -> dict[str, str]:
    return {
        "rankdir": "LR",
        "splines": "true",
        "nodesep": "0.45",
        "ranksep": "0.75",
        "forcelabels": "true",
        "newrank": "true",
        "outputorder": "edgesfirst",
        "fontname": FONT,
        "fontsize": "14",
        "labelloc": "t",
        "labeljust": "l",
        "label": _html([graph.title], bold_first=True),
        "pad": "0.2",
        "nslimit": "4",  # bound network simplex: big graphs lay out in seconds, not minutes
        "nslimit1": "4",
    }


def _node_attrs(node: Node) -> dict[str, str]:
    style = STYLES[node.kind]
    styles = ["filled"]
    if style.rounded:
        styles.append("rounded")
    if not node.defined:
        styles.append("dashed")
    tooltip = f"{node.name} ({node.kind})" + (", drawn once per origin" if node.copy else "")
    attrs = {
        "shape": style.shape,
        "fillcolor": style.fill,
        "color": style.border,
        "style": ",".join(styles),
        "tooltip": _plain(tooltip),
    }
    if node.visited is False:
        attrs.update(fillcolor=DIM_FILL, color=DIM_BORDER, fontcolor=DIM_TEXT)
    elif node.visited:
        attrs.update(color=TAKEN, penwidth="2.5")
    if node.final:
        attrs.update(penwidth="4", color=TAKEN)
    return attrs


def _edge_attrs(edge: Edge) -> dict[str, str]:
    if edge.taken is False:
        return {"color": DIM_BORDER, "fontcolor": DIM_TEXT}
    if edge.taken:
        times = ", ".join(f"{t:.2f} s" for t in edge.times if not math.isnan(t))
        attrs = {"color": TAKEN, "fontcolor": TAKEN, "penwidth": "2.5", "style": "bold"}
        if times:
            attrs["tooltip"] = _plain(f"taken at {times}")
        return attrs
    return {}


# ---------------------------------------------------------------- labels


def _node_label(node: Node) -> str:
    lines = list(node.lines)
    if node.final:
        lines.append("■ final state")
    return _html(lines, bold_first=True, small_rest=True)


def _edge_label(edge: Edge) -> str:
    return _html(list(edge.label_lines)) if edge.label_lines else ""


def _plain(text: str) -> str:
    """A plain (non-HTML) DOT string: backslashes literal, never read as an HTML label."""
    import graphviz

    return graphviz.escape(text.replace("\n", " "))


def _html(lines: Sequence[str], *, bold_first: bool = False, small_rest: bool = False) -> str:
    """An HTML-like DOT label: each line escaped, joined with <br/>."""
    parts = []
    for i, line in enumerate(lines):
        text = "<br/>".join(html.escape(piece) for piece in str(line).split("\n"))
        if i == 0 and bold_first:
            text = f"<b>{text}</b>"
        elif small_rest:
            text = f'<font point-size="10">{text}</font>'
        parts.append(text)
    return "<" + "<br/>".join(parts) + ">"


# ---------------------------------------------------------------- legend


def _add_legend(dot: graphviz.Digraph, traced: bool) -> None:
    with dot.subgraph(name="cluster_legend") as legend:
        legend.attr(label=_html(["Legend"], bold_first=True), style="rounded,dashed")
        legend.attr(color="#999999", fontsize="11")
        for kind in LEGEND_KINDS:
            style = STYLES[kind]
            styles = "filled,rounded" if style.rounded else "filled"
            legend.node(
                LEGEND_PREFIX + kind, label=_html([kind]), shape=style.shape,
                fillcolor=style.fill, color=style.border, style=styles, fontsize="10",
            )  # fmt: skip
        names = [LEGEND_PREFIX + k for k in LEGEND_KINDS]
        if traced:
            names += [LEGEND_PREFIX + "visited", LEGEND_PREFIX + "not_visited"]
            legend.node(
                LEGEND_PREFIX + "visited", label=_html(["visited"]), shape="box",
                fillcolor="#ffffff", color=TAKEN, penwidth="2.5", fontsize="10",
            )  # fmt: skip
            legend.node(
                LEGEND_PREFIX + "not_visited", label=_html(["not visited"]), shape="box",
                fillcolor=DIM_FILL, color=DIM_BORDER, fontcolor=DIM_TEXT, fontsize="10",
            )  # fmt: skip
        for tail, head in itertools.pairwise(names):  # a row, not a tall column
            legend.edge(tail, head, style="invis")
