"""Experiment stage: the summaries as tables for people, beside the paper's figures."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

PAPER_TABLE4 = {("naive", "nominal"): 0.88, ("robust", "nominal"): 0.99,
                ("naive", "perturbed"): 0.19, ("robust", "perturbed"): 0.59}
# box_rig.STRATEGIES and its BEYOND_PAPER (not imported: that pulls in the simulator;
# tests/sim/test_experiments.py checks they agree)
STRATEGY_ORDER = ("random", "explore", "vision", "vision_plus", "random_plus")
BEYOND_PAPER = ("vision_plus", "random_plus")
READING_LABELS = {"nominal": "", "perturbed": " + error (±5 cm, ±15°)",
                  "perturbed_half": " + error (±2.5 cm, ±7.5°)"}


def _table(headers: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _readings(summary: Mapping[str, Any]) -> list[str]:
    """The readings the campaign ran, in the table's order."""
    ran = {k for o in summary["per_object"].values() for by in o.values() for k in by}
    return [k for k in READING_LABELS if k in ran]


def grasp(summary: Mapping[str, Any]) -> str:
    """Table 4 (overall, per reading), the per-object counts of Fig. 12 and the sweep."""
    readings, rows = _readings(summary), []
    for controller in ("naive", "robust"):
        for condition in readings:
            counts = [o[controller][condition] for o in summary["per_object"].values()
                      if condition in o.get(controller, {})]
            ok, n = sum(c["success"] for c in counts), sum(c["trials"] for c in counts)
            paper = PAPER_TABLE4.get((controller, condition))
            rows.append([controller + READING_LABELS[condition], str(ok), str(n - ok),
                         f"{ok / n:.0%}" if n else "-", f"{paper:.0%}" if paper else "-"])
    overall = _table(["controller", "stable grasps", "failures", "success (sim)",
                      "success (paper)"], rows)
    per = []
    for name, obj in summary["per_object"].items():
        cells = [f"{obj[c][k]['success']}/{obj[c][k]['trials']}" if k in obj.get(c, {}) else "-"
                 for k in readings for c in ("naive", "robust")]
        per.append([name, *cells])
    heads = [f"{c}{READING_LABELS[k].split(' (')[0]}{_short(k)}" for k in readings
             for c in ("naive", "robust")]
    objects = _table(["object", *heads], per)
    estimate = summary.get("estimate", "bbox")
    text = (f"Table 4, simulated on uji (estimate: {estimate}):\n\n" + overall
            + "\nPer object (Fig. 12):\n\n" + objects)
    return text + _sweep_table(summary.get("sweep") or {})


def _short(reading: str) -> str:
    return {"perturbed": " ±5", "perturbed_half": " ±2.5"}.get(reading, "")


def _sweep_table(sweep: Mapping[str, Any]) -> str:
    xs = sorted({r["magnitude_cm"] for rows in sweep.values() for r in rows})
    if len(xs) < 2:
        return ""
    rows = []
    for ctl, points in sweep.items():
        by = {r["magnitude_cm"]: r for r in points}
        rows.append([ctl, *[f"{by[x]['success']}/{by[x]['trials']}" if x in by else "-"
                            for x in xs]])
    head = ["controller", *[f"±{x:g} cm, ±{3 * x:g}°" for x in xs]]
    return "\nSuccess against error magnitude:\n\n" + _table(head, rows)


def empty_box(summary: Mapping[str, Any]) -> str:
    """Runs that emptied the box and mean (std) attempts per object by objects left (Fig. 17)."""
    strategies = [s for s in STRATEGY_ORDER if s in summary]
    lefts = sorted({int(k) for s in strategies for k in summary[s]["attempts_per_objects_left"]},
                   reverse=True)
    rows = []
    for s in strategies:
        per = summary[s]["attempts_per_objects_left"]
        cells = [f"{per[str(k)]['mean']:.1f} ± {per[str(k)]['std']:.1f}"
                 if per.get(str(k), {}).get("mean") is not None else "-" for k in lefts]
        label = f"{s} (beyond the paper)" if s in BEYOND_PAPER else s
        # a run the cap stopped has objects left: not emptied, counted apart from one the
        # strategy ended ("strategy found nothing")
        capped = summary[s].get("ended", {}).get("attempt cap", 0)
        rows.append([label, f"{summary[s]['emptied']}/{summary[s]['runs']}", str(capped), *cells])
    head = ["strategy", "emptied", "stopped by cap", *[f"{k} left" for k in lefts]]
    cap = summary.get("attempt_cap")
    return (f"Attempts per object, mean ± std over runs (Fig. 17); attempt cap {cap} per run (a run "
            "it stops is not emptied):\n\n"
            + _table(head, rows) + "\nThe paper: every strategy emptied the box 10/10; vision needs "
            "the fewest attempts.\n")


def cross(summary: Mapping[str, Any]) -> str:
    from mpc.experiment.cross import markdown

    return (f"The push ASM, then the pick-and-place ASM, per robot ({summary.get('mode')}):\n\n"
            + markdown(summary))


def report(name: str, summary: Mapping[str, Any]) -> str:
    """The text of an experiment's summary: `name` is grasp, empty-box or cross-embodiment."""
    return {"grasp": grasp, "empty-box": empty_box, "cross-embodiment": cross}[name](summary)
