"""Tests of the render stage: DOT source, Mermaid text and files drawn from plain data."""

from __future__ import annotations

import copy
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from mpc.asm.vocabulary import STATE_TYPES
from mpc.diagnostics import DiagnosticError
from mpc.render import RenderError, render_bytes, render_to_file, to_dot, to_mermaid
from mpc.render import dot as dot_module
from mpc.render.graph import STYLES, build_graph

HAVE_DOT = shutil.which("dot") is not None


def grasp_and_lift() -> dict[str, Any]:
    """Fig. 2's grasp-and-lift ASM as canonical data."""
    return {
        "name": "grasp_and_lift",
        "initial": "approach",
        "states": [
            {"name": "approach", "type": "move", "movement": "free", "hand_shape": "open"},
            {"name": "preshape_hand", "type": "move", "movement": "guarded",
             "hand_shape": "pinch_grasp_preshape"},
            {"name": "grasp_object", "type": "grasp"},
            {"name": "lift_object", "type": "transport", "movement": "guarded",
             "path": [{"position": [0.2, 0.6, 0.25]}]},
            {"name": "success_end", "type": "success"},
            {"name": "fail_end", "type": "failure"},
        ],
        "transitions": [
            _t("approach", "preshape_hand", "success"),
            _t("preshape_hand", "grasp_object", "success"),
            _t("grasp_object", "lift_object", "success", "grasp_stable"),
            _t("lift_object", "fail_end", "grasp_lost"),
            _t("lift_object", "success_end", "success", "grasp_stable"),
        ],
    }  # fmt: skip


def _t(origin: str, destination: str, *events: str) -> dict[str, Any]:
    return {"origin": origin, "destination": destination,
            "events": [{"type": e} for e in events]}  # fmt: skip


DETECTORS = {"success": "controller_done", "grasp_stable": "tactile_contact",
             "grasp_lost": "tactile_release", "timeout": "timer"}  # fmt: skip
CONTROLLERS = {"move": ("move", "transport"), "grasp": ("grasp", "grasp"),
               "transport": ("transport", "transport")}  # fmt: skip


def bundle(target: str = "melfa") -> dict[str, Any]:
    """A bundle dict (only the keys the renderer reads) lowered from grasp_and_lift."""
    asm = grasp_and_lift()
    states = []
    for s in asm["states"]:
        kind = s["type"]
        terminal = kind if kind in ("success", "failure") else None
        controller, impl = CONTROLLERS.get(kind, (None, None))
        states.append({"name": s["name"], "asm_state": s["name"], "primitive": kind,
                       "terminal": terminal, "controller": controller,
                       "implementation": impl, "params": {}, "sensors": []})  # fmt: skip
    transitions = [
        {"index": i, "origin": t["origin"], "destination": t["destination"],
         "events": [{"event": e["type"], "combine": "all",
                     "detectors": [{"implementation": DETECTORS[e["type"]], "params": {}}]}
                    for e in t["events"]]}
        for i, t in enumerate(asm["transitions"])
    ]  # fmt: skip
    return {"format": "mpc-bundle", "version": "1.1", "target": target,
            "source": {"file": "grasp_and_lift.xml"}, "asm": asm,
            "fsm": {"initial": "approach", "states": states, "transitions": transitions}}  # fmt: skip


def failed_run() -> dict[str, Any]:
    return {
        "visited": ["approach", "preshape_hand", "grasp_object", "lift_object", "fail_end"],
        "transitions": [
            {"origin": "approach", "destination": "preshape_hand", "events": ["success"],
             "time": 1.2},
            {"origin": "preshape_hand", "destination": "grasp_object", "events": ["success"],
             "time": 2.0},
            {"origin": "grasp_object", "destination": "lift_object",
             "events": ["success", "grasp_stable"], "time": 3.1},
            {"origin": "lift_object", "destination": "fail_end", "events": ["grasp_lost"],
             "time": 4.4},
        ],
        "final_state": "fail_end",
        "outcome": "failure",
    }  # fmt: skip


def node_line(source: str, node_id: str) -> str:
    [line] = [x for x in source.splitlines() if x.strip().startswith(f"{node_id} [")]
    return line


def edge_lines(source: str, origin: str, destination: str) -> list[str]:
    return [x for x in source.splitlines() if x.strip().startswith(f"{origin} -> {destination} ")]


# ---------------------------------------------------------------- DOT, ASM


def test_import_does_not_load_graphviz() -> None:
    code = "import sys, mpc.render; assert 'graphviz' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_dot_has_every_state_and_transition() -> None:
    source = to_dot(grasp_and_lift())
    assert source.startswith("digraph")
    assert "rankdir=LR" in source
    for state in grasp_and_lift()["states"]:
        assert f"<b>{state['name']}</b>" in node_line(source, state["name"])
    for t in grasp_and_lift()["transitions"]:
        assert len(edge_lines(source, t["origin"], t["destination"])) == 1


def test_dot_labels_show_type_and_key_params() -> None:
    source = to_dot(grasp_and_lift())
    assert "move · free" in node_line(source, "approach")
    assert "hand: pinch_grasp_preshape" in node_line(source, "preshape_hand")
    lift = node_line(source, "lift_object")
    assert "transport · guarded" in lift and "→ [0.2, 0.6, 0.25]" in lift
    assert "shape=box3d" in lift


def test_dot_edges_join_events_with_and() -> None:
    source = to_dot(grasp_and_lift())
    [edge] = edge_lines(source, "grasp_object", "lift_object")
    assert "label=<success ∧ grasp_stable>" in edge


def test_dot_timeout_shows_duration() -> None:
    asm = grasp_and_lift()
    asm["transitions"].append(
        {"origin": "lift_object", "destination": "fail_end",
         "events": [{"type": "timeout", "duration": 5.0}]}
    )  # fmt: skip
    labels = " ".join(edge_lines(to_dot(asm), "lift_object", "fail_end"))
    assert "timeout(5 s)" in labels and "grasp_lost" in labels


def test_terminal_states_are_distinct() -> None:
    source = to_dot(grasp_and_lift())
    success, failure = node_line(source, "success_end"), node_line(source, "fail_end")
    assert "shape=doublecircle" in success and STYLES["success"].fill in success
    assert "shape=doubleoctagon" in failure and STYLES["failure"].fill in failure


def test_initial_state_has_entry_arrow() -> None:
    source = to_dot(grasp_and_lift())
    assert "shape=point" in node_line(source, "mpc_entry")
    assert len(edge_lines(source, "mpc_entry", "approach")) == 1


def test_legend_has_every_kind() -> None:
    source = to_dot(grasp_and_lift())
    assert "subgraph cluster_legend" in source
    for kind in STATE_TYPES:  # every primitive of the vocabulary, then the terminals
        assert f"shape={STYLES[kind].shape}" in node_line(source, f"mpc_legend_{kind}")


def test_dot_is_deterministic() -> None:
    assert to_dot(grasp_and_lift()) == to_dot(copy.deepcopy(grasp_and_lift()))
    assert to_dot(grasp_and_lift(), failed_run()) == to_dot(grasp_and_lift(), failed_run())


def test_dot_escapes_awkward_names() -> None:
    asm = grasp_and_lift()
    asm["states"][0]["name"] = 'app"roach <&>\nnext'
    asm["initial"] = asm["states"][0]["name"]
    asm["transitions"][0]["origin"] = asm["states"][0]["name"]
    source = to_dot(asm)
    assert "app&quot;roach &lt;&amp;&gt;<br/>next" in source
    assert len(edge_lines(source, "mpc_state_0", "preshape_hand")) == 1
    if HAVE_DOT:  # the DOT parses
        subprocess.run(["dot", "-Tsvg"], input=source.encode(), check=True, capture_output=True)


def test_undeclared_state_is_drawn_dashed() -> None:
    asm = grasp_and_lift()
    asm["transitions"].append(_t("lift_object", "nowhere", "hardware_failure"))
    assert "dashed" in node_line(to_dot(asm), "nowhere")


def test_widely_shared_terminal_is_drawn_per_origin() -> None:
    asm = grasp_and_lift()
    for origin in ("approach", "preshape_hand", "grasp_object"):
        asm["transitions"].append(_t(origin, "fail_end", "hardware_failure"))
    graph = build_graph(asm)
    copies = [n for n in graph.nodes if n.name == "fail_end"]
    assert len(copies) == 4 and sum(not n.copy for n in copies) == 1
    assert len({e.destination for e in graph.edges if e.destination.endswith("fail_end")}) == 4


# ---------------------------------------------------------------- bundle


def test_bundle_shows_controllers_detectors_and_title() -> None:
    source = to_dot(bundle())
    assert "grasp_and_lift on melfa" in source
    assert "controller: move [transport]" in node_line(source, "approach")
    assert "controller: grasp<" in node_line(source, "grasp_object")
    [edge] = edge_lines(source, "grasp_object", "lift_object")
    assert "success: controller_done" in edge and "grasp_stable: tactile_contact" in edge


def test_bundle_keeps_the_asm_node_ids() -> None:
    def ids(source: str) -> list[str]:
        return re.findall(r"^\t(\w+) \[", source, flags=re.MULTILINE)

    asm_ids = ids(to_dot(grasp_and_lift()))
    assert ids(to_dot(bundle("melfa"))) == asm_ids == ids(to_dot(bundle("uji")))


# ---------------------------------------------------------------- trace


def test_trace_highlights_path_and_dims_the_rest() -> None:
    source = to_dot(grasp_and_lift(), failed_run())
    [first] = edge_lines(source, "approach", "preshape_hand")
    assert "label=<1. success>" in first and "style=bold" in first
    [last] = edge_lines(source, "lift_object", "fail_end")
    assert "4. grasp_lost" in last
    [untaken] = edge_lines(source, "lift_object", "success_end")
    assert "style=bold" not in untaken and "#c4c4c4" in untaken
    assert "penwidth=2.5" in node_line(source, "grasp_object")
    assert "fillcolor=\"#f3f3f3\"" in node_line(source, "success_end")
    final = node_line(source, "fail_end")
    assert "final state" in final and "penwidth=4" in final
    assert "run: failure at fail_end" in source


def test_trace_picks_the_edge_by_events() -> None:
    asm = grasp_and_lift()
    asm["transitions"].append(
        {"origin": "lift_object", "destination": "fail_end",
         "events": [{"type": "timeout", "duration": 20.0}]}
    )  # fmt: skip
    run = failed_run()
    run["transitions"][-1]["events"] = [{"type": "timeout"}]
    graph = build_graph(asm, run)
    taken = [e for e in graph.edges if e.taken]
    assert taken[-1].events == ("timeout",) and taken[-1].steps == (4,)


def test_trace_on_bundle() -> None:
    source = to_dot(bundle(), failed_run())
    [edge] = edge_lines(source, "grasp_object", "lift_object")
    assert "3. success: controller_done" in edge


# ---------------------------------------------------------------- Mermaid


def test_mermaid_flowchart() -> None:
    text = to_mermaid(grasp_and_lift())
    assert "flowchart LR" in text and text.endswith("\n")
    assert 's0("<b>approach</b><br/>move · free<br/>hand: open"):::move' in text
    assert "s4(((" in text and ":::success" in text and "s5((" in text
    assert "entry --> s0" in text
    assert 's2 -->|"success ∧ grasp_stable"| s3' in text
    assert 'subgraph legend ["Legend"]' in text
    assert text == to_mermaid(grasp_and_lift())


def test_mermaid_escapes_and_keyword_names() -> None:
    asm = grasp_and_lift()
    asm["states"][2]["name"] = 'end "#1" <x>'
    for t in asm["transitions"]:
        for key in ("origin", "destination"):
            if t[key] == "grasp_object":
                t[key] = asm["states"][2]["name"]
    text = to_mermaid(asm)
    assert "end #quot;#35;1#quot; #lt;x#gt;" in text
    assert 's1 -->|"success"| s2' in text


def test_mermaid_trace() -> None:
    text = to_mermaid(bundle(), failed_run())
    assert 's0 ==>|"1. success: controller_done"| s1' in text
    assert "linkStyle 1,2,3,4 stroke:#1a56b0" in text
    assert "linkStyle 5 stroke:#c4c4c4" in text
    assert "■ final state" in text


# ---------------------------------------------------------------- files


@pytest.mark.parametrize("suffix", [".dot", ".mmd"])
def test_text_outputs(tmp_path: Path, suffix: str) -> None:
    out = tmp_path / f"g{suffix}"
    render_to_file(grasp_and_lift(), out)
    expected = to_dot(grasp_and_lift()) if suffix == ".dot" else to_mermaid(grasp_and_lift())
    assert out.read_text(encoding="utf-8") == expected
    assert [p.name for p in tmp_path.iterdir()] == [out.name]


@pytest.mark.skipif(not HAVE_DOT, reason="graphviz 'dot' program not installed")
def test_real_svg_and_png(tmp_path: Path) -> None:
    svg, png = tmp_path / "g.svg", tmp_path / "g.png"
    render_to_file(bundle(), svg, trace=failed_run())
    render_to_file(grasp_and_lift(), png)
    text = svg.read_text(encoding="utf-8")
    assert text.lstrip().startswith("<?xml") and "<svg" in text
    for state in grasp_and_lift()["states"]:
        assert state["name"] in text
    assert png.read_bytes().startswith(b"\x89PNG")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.png", "g.svg"]


def test_missing_dot_program(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(dot_module.shutil, "which", lambda name: None)
    existing = tmp_path / "g.svg"
    existing.write_text("old")
    with pytest.raises(RenderError, match=r"'dot' program .* not on the PATH") as info:
        render_to_file(grasp_and_lift(), existing)
    assert re.search(r"apt-get install graphviz.*brew install graphviz",
                     info.value.diagnostics[0].hint or "")
    assert existing.read_text() == "old"
    render_to_file(grasp_and_lift(), tmp_path / "g.dot")
    render_to_file(grasp_and_lift(), tmp_path / "g.mmd")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.dot", "g.mmd", "g.svg"]


def test_executable_not_found_is_a_render_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import graphviz

    def pipe(*args: Any, **kwargs: Any) -> bytes:
        raise graphviz.ExecutableNotFound(["dot"])

    monkeypatch.setattr(dot_module.shutil, "which", lambda name: "/usr/bin/dot")
    monkeypatch.setattr(graphviz.Digraph, "pipe", pipe)
    with pytest.raises(RenderError, match="not on the PATH") as info:
        render_to_file(grasp_and_lift(), tmp_path / "g.png")
    assert "apt-get install graphviz" in (info.value.diagnostics[0].hint or "")
    assert list(tmp_path.iterdir()) == []


def test_failed_write_leaves_existing_output(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "g.dot"
    out.write_text("old")

    def boom(src: str, dst: str) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("mpc.fileio.os.replace", boom)
    with pytest.raises(RenderError, match="No space left"):
        render_to_file(grasp_and_lift(), out)
    assert out.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["g.dot"]


def test_overwrite_replaces_atomically(tmp_path: Path) -> None:
    out = tmp_path / "g.mmd"
    out.write_text("old")
    render_to_file(grasp_and_lift(), out)
    assert out.read_text(encoding="utf-8") == to_mermaid(grasp_and_lift())
    assert [p.name for p in tmp_path.iterdir()] == ["g.mmd"]


def test_bad_suffix_and_bad_data(tmp_path: Path) -> None:
    with pytest.raises(DiagnosticError, match=r"unsupported suffix \.txt") as bad_suffix:
        render_to_file(grasp_and_lift(), tmp_path / "g.txt")
    assert bad_suffix.value.diagnostics[0].code.code == "MPC406"
    with pytest.raises(RenderError, match=r"suffix '\.txt'"):
        render_bytes(grasp_and_lift(), ".txt")
    with pytest.raises(RenderError, match="canonical ASM"):
        render_to_file({"nothing": 1}, tmp_path / "g.dot")
    with pytest.raises(DiagnosticError, match="does not exist") as missing:
        render_to_file(grasp_and_lift(), tmp_path / "missing" / "g.dot")
    assert missing.value.diagnostics[0].code.code == "MPC403"
    assert list(tmp_path.iterdir()) == []


def test_trace_marks_only_the_entered_copy_of_a_shared_terminal() -> None:
    asm = grasp_and_lift()
    for origin in ("approach", "preshape_hand", "grasp_object"):
        asm["transitions"].append(_t(origin, "fail_end", "hardware_failure"))
    graph = build_graph(asm, failed_run())
    ends = {n.id: n for n in graph.nodes if n.name == "fail_end"}
    [entered] = [e.destination for e in graph.edges if e.taken and "fail_end" in e.destination]
    assert ends[entered].final and ends[entered].visited
    assert not any(n.visited or n.final for i, n in ends.items() if i != entered)
    assert to_mermaid(asm, failed_run()).count("■ final state") == 1
