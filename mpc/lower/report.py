"""Lowering: plain-text tables of explain(), targets() and portability() for the CLI to print."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

# the width `mpc targets` wraps its last column to: a fixed 120 columns (not the terminal's, so
# the text is the same everywhere), --format json carries every text unwrapped
WRAP = 120


def table(headers: Sequence[str], rows: Sequence[Sequence[str]], wrap: int | None = None) -> str:
    """A left-aligned text table with a rule under the headers; trailing spaces stripped. With
    `wrap`, the last column is wrapped at word boundaries so a line stays within `wrap`
    characters (a word longer than the room left stays whole), continued under that column."""
    import textwrap

    widths = [max([len(h)] + [len(r[i]) for r in rows]) for i, h in enumerate(headers)]
    indent = sum(widths[:-1]) + 2 * (len(widths) - 1)
    if wrap is not None:
        widths[-1] = min(widths[-1], max(wrap - indent, len(headers[-1]), 20))

    def line(cells: Sequence[str]) -> str:
        return "  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)).rstrip()

    def lines(cells: Sequence[str]) -> list[str]:
        if wrap is None or len(cells[-1]) <= widths[-1]:
            return [line(cells)]
        parts = textwrap.wrap(cells[-1], widths[-1], break_long_words=False,
                              break_on_hyphens=False)
        return [line([*cells[:-1], parts[0]])] + [" " * indent + p for p in parts[1:]]

    out = [line(headers), line(["-" * w for w in widths])]
    out += [text for r in rows for text in lines(r)]
    return "\n".join(out) + "\n"


def _words(items: Sequence[str]) -> str:
    return ", ".join(items) if items else "-"


def explain_text(info: dict[str, Any]) -> str:
    """The mapping table of one embodiment (like the paper's Tables 3 and 5), then its events."""
    prims = [
        [
            r["primitive"],
            r["controller"] or "-",
            r["implementation"] or "-",
            r["other_parameters"] or "-",
            _words(r["requires"]),
        ]
        for r in info["primitives"]
    ]
    events = [
        [
            r["event"],
            r["combine"],
            _words([("not " if d["negate"] else "") + d["implementation"] for d in r["detectors"]]),
            _words(sorted({s for d in r["detectors"] for s in d["requires"]})),
        ]
        for r in info["events"]
    ]
    hand = info["hand"]
    fallbacks = [f"{k} -> {v}" for k, v in hand["fallbacks"].items()]
    return "\n".join([
        f"{info['name']}: {info['summary']}",
        f"sensors: {_words(info['sensors'])}",
        "",
        table(["abstract primitive", "controller", "implementation", "other parameters",
               "control and sensor requirements"], prims),
        table(["abstract event", "combine", "detectors", "sensors"], events),
        f"hand ({hand['kind']}): {_words(hand['shapes'])}",
        f"fallbacks: {_words(fallbacks)}",
        "",
    ])


def targets_text(rows: Sequence[dict[str, Any]]) -> str:
    """One line per embodiment whose description loads: name, the primitives it maps, summary."""
    return table(["target", "maps", "summary"],
                 [[r["name"], _words(r["maps"]), r["summary"]] for r in rows if r["loads"]], WRAP)


def portability_text(rows: Sequence[dict[str, Any]]) -> str:
    """One line per embodiment: compiles or not (and with how many warnings), and the first
    error, else the first warning (a task that compiles with a warning may still fail when
    run: MPC503 is a pose the arm cannot reach), else how many notes."""
    body = []
    for r in rows:
        errors, warnings = r["reasons"], r.get("warning_reasons") or []
        shown = errors or warnings
        why = (("" if errors else "warning ") + shown[0]) if shown else ""
        if len(shown) > 1:
            why += f" (+{len(shown) - 1} more)"
        if r["notes"]:
            why += ("; " if why else "") + f"{r['notes']} note(s)"
        if not r["compiles"]:
            verdict = "no"
        elif warnings:
            verdict = f"yes, {len(warnings)} warning{'s' if len(warnings) > 1 else ''}"
        else:
            verdict = "yes"
        body.append([r["target"], verdict, why])
    return table(["target", "compiles", "why"], body, WRAP)
