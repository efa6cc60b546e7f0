"""Experiment stage: the summaries as tables for people, beside the paper's figures."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

PAPER_TABLE4 = {("naive", "nominal"): 0.88, ("robust", "nominal"): 0.99,
                ("naive", "perturbed"): 0.19, ("robust", "perturbed"): 0.59}


def _table(headers: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def grasp(summary: Mapping[str, Any]) -> str:
    """Table 4 (overall) and the per-object counts of Fig. 12."""
    rows = []
    for controller in ("naive", "robust"):
        for condition, label in (("nominal", ""), ("perturbed", " + error")):
            counts = [o[controller][condition] for o in summary["per_object"].values()]
            ok, n = sum(c["success"] for c in counts), sum(c["trials"] for c in counts)
            rows.append([controller + label, str(ok), str(n - ok), f"{ok / n:.0%}" if n else "-",
                         f"{PAPER_TABLE4[controller, condition]:.0%}"])
    overall = _table(["controller", "stable grasps", "failures", "success (sim)", "success (paper)"], rows)
    per = []
    for name, obj in summary["per_object"].items():
        cells = [f"{obj[c][k]['success']}/{obj[c][k]['trials']}"
                 for k in ("nominal", "perturbed") for c in ("naive", "robust")]
        per.append([name, *cells])
    objects = _table(["object", "naive", "robust", "naive + error", "robust + error"], per)
    return "Table 4, simulated on uji:\n\n" + overall + "\nPer object (Fig. 12):\n\n" + objects


def empty_box(summary: Mapping[str, Any]) -> str:
    """Runs that emptied the box and mean (std) attempts per object by objects left (Fig. 17)."""
    strategies = [s for s in ("random", "explore", "vision") if s in summary]
    lefts = sorted({int(k) for s in strategies for k in summary[s]["attempts_per_objects_left"]},
                   reverse=True)
    rows = []
    for s in strategies:
        per = summary[s]["attempts_per_objects_left"]
        cells = [f"{per[str(k)]['mean']:.1f} ± {per[str(k)]['std']:.1f}" if str(k) in per else "-"
                 for k in lefts]
        rows.append([s, f"{summary[s]['emptied']}/{summary[s]['runs']}", *cells])
    head = ["strategy", "emptied", *[f"{k} left" for k in lefts]]
    cap = summary.get("attempt_cap")
    return (f"Attempts per object, mean ± std over runs (Fig. 17); attempt cap {cap} per run:\n\n"
            + _table(head, rows) + "\nThe paper: every strategy emptied the box 10/10; vision needs "
            "the fewest attempts.\n")


def cross(summary: Mapping[str, Any]) -> str:
    from mpc.experiment.cross import markdown

    return (f"The push ASM, then the pick-and-place ASM, per robot ({summary.get('mode')}):\n\n"
            + markdown(summary))


def report(name: str, summary: Mapping[str, Any]) -> str:
    """The text of an experiment's summary: `name` is grasp, empty-box or cross-embodiment."""
    return {"grasp": grasp, "empty-box": empty_box, "cross-embodiment": cross}[name](summary)
