"""Lowering (Sec. 3.2): the translator and the per-embodiment factory turn an ASM into a bundle."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mpc import bundle
from mpc.asm.model import Asm
from mpc.diagnostics import Diagnostic, Severity, finalize, has_errors
from mpc.lower.embodiment import (
    Embodiment,
    EmbodimentError,
    list_embodiments,
    load_embodiment,
    require,
)
from mpc.lower.factory import Factory
from mpc.lower.translator import TranslationError, translate

__all__ = [
    "Embodiment",
    "EmbodimentError",
    "TranslationError",
    "compile_asm",
    "explain",
    "list_embodiments",
    "load_embodiment",
    "lower",
    "portability",
    "targets",
]


def lower(asm: Asm, embodiment: Embodiment) -> tuple[dict[str, Any] | None, list[Diagnostic]]:
    """The FSM of `asm` for `embodiment` (None when the mapping fails) and the diagnostics."""
    fsm, diags = translate(asm, Factory(embodiment))
    if fsm is not None:
        diags = _failing_start(asm, embodiment, fsm, diags)
    diags = finalize(diags)
    return (None if has_errors(diags) else fsm), diags


def _failing_start(asm: Asm, embodiment: Embodiment, fsm: dict[str, Any],
                   diags: list[Diagnostic]) -> list[Diagnostic]:
    """An MPC503 on the initial state says so when the run must fail at t = 0: the arm starts
    at home, so the inverse kinematics the run solves for the state's first waypoint (from
    home, as `reach` does) is the compiler's, and it finds no solution; and no exit of the
    state leads anywhere but a failure state without the state's success (a `failure` or
    `timeout` exit to a second strategy leaves it as it is: the ASM can react). It stays a
    warning (`--strict` makes it an error): the bundle is still written, to be run and seen
    failing, and a target with a warning shows as such in `mpc targets --task`."""
    from mpc.diagnostics import UNREACHABLE_APPROACH

    start = next((s for s in asm.states if s.name == asm.initial), None)
    flagged = [d for d in diags if d.code is UNREACHABLE_APPROACH and start is not None
               and d.span == start.span]
    state = next((s for s in fsm["states"] if s["name"] == fsm.get("initial")), None)
    if not flagged or state is None:
        return diags
    waypoints = (state.get("params") or {}).get("waypoints") or []
    from mpc.lower import reach

    if not waypoints or reach.reachable(embodiment, waypoints[0]["position"],
                                        waypoints[0]["orientation"]):
        return diags
    kind = {s["name"]: s.get("terminal") for s in fsm["states"]}
    exits = [t for t in fsm["transitions"] if t["origin"] == state["name"]]
    if any(kind.get(t["destination"]) != "failure"
           and not any(e["event"] == "success" for e in t["events"]) for t in exits):
        return diags
    at = ", ".join(f"{v:g}" for v in waypoints[0]["position"])
    certain = {id(d) for d in flagged}
    return [Diagnostic(d.code, f"{d.message}; it is the initial state, whose first waypoint ({at}) "
                       "the arm cannot reach from home, and its exits other than success lead "
                       "to failure states: the run fails at t = 0", d.span, d.hint, d.notes,
                       d.severity) if id(d) in certain else d for d in diags]


def compile_asm(asm: Asm, target: str,
                source: bytes | None = None) -> tuple[dict[str, Any] | None, list[Diagnostic]]:
    """The bundle of `asm` for the embodiment `target` (a name or a description path).

    `source` is the ASM file's bytes (hashed into the bundle); read from `asm.file` when not
    given, and the canonical ASM's JSON when that cannot be read either.
    """
    embodiment, diags = load_embodiment(target, asm.spans.at(()))
    if embodiment is None:
        return None, diags
    fsm, diags = lower(asm, embodiment)
    if fsm is None:
        return None, diags
    return bundle.build(asm, fsm, embodiment, _source_bytes(asm, source)), diags


def _source_bytes(asm: Asm, source: bytes | None) -> bytes:
    if source is not None:
        return source
    try:
        return Path(asm.file).read_bytes()
    except OSError:
        return bundle.canonical_json(asm.to_data()).encode("utf-8")


def explain(target: str) -> dict[str, Any]:
    """The mapping table of `target` (like the paper's Tables 3 and 5) plus its event detectors.

    Raises EmbodimentError when the target cannot be loaded.
    """
    emb = require(target)
    return {
        "name": emb.name,
        "summary": emb.data.get("summary", ""),
        "sensors": sorted(emb.capabilities),
        "primitives": [_primitive_row(emb, p, m) for p, m in emb.data["primitives"].items()],
        "events": [_event_row(e, m) for e, m in emb.data["events"].items()],
        "hand": {"kind": emb.data["hand"]["kind"], "shapes": list(emb.shapes),
                 "fallbacks": dict(emb.fallbacks)},
    }


def _primitive_row(emb: Embodiment, primitive: str, entry: Any) -> dict[str, Any]:
    if not entry:
        return {"primitive": primitive, "controller": None, "implementation": None,
                "other_parameters": "", "parameters": [], "requires": []}
    controller = emb.controller(entry["controller"])
    return {
        "primitive": primitive,
        "controller": entry["controller"],
        "implementation": controller["implementation"],
        "other_parameters": entry.get("other_parameters", ""),
        "parameters": list(entry.get("parameters") or []),
        "requires": sorted(set(entry["requires"]) | set(controller["requires"])),
    }


def _event_row(event: str, entry: Any) -> dict[str, Any]:
    return {
        "event": event,
        "combine": entry["combine"],
        "detectors": [{"implementation": d["implementation"], "requires": list(d["requires"]),
                       "negate": bool(d.get("negate", False))} for d in entry["detectors"]],
    }


def targets() -> tuple[list[dict[str, Any]], list[Diagnostic]]:
    """The embodiments (shipped and the user's): name, summary, the primitives each maps and
    whether its description loads; and, as warnings at their file:line:col, the problems of
    those that do not (a row with `loads` false and those warnings in `diagnostics`)."""
    rows, skipped = [], []
    for name in list_embodiments():
        embodiment, diags = load_embodiment(name)
        if embodiment is not None:
            rows.append({"name": name, "summary": embodiment.data.get("summary", ""),
                         "maps": embodiment.mapped_primitives, "loads": True, "diagnostics": []})
            continue
        warnings = finalize([Diagnostic(
            d.code, f"{d.message} (embodiment '{name}' is left out: its description does not "
            "load)", d.span, d.hint, d.notes, severity=Severity.WARNING) for d in diags])
        rows.append({"name": name, "summary": "", "maps": [], "loads": False,
                     "diagnostics": [d.to_data() for d in warnings]})
        skipped.extend(warnings)
    return rows, skipped


def portability(asm: Asm, targets: list[str] | None = None) -> list[dict[str, Any]]:
    """Per embodiment: does `asm` compile for it, and if not, why."""
    rows = []
    for target in targets if targets is not None else list_embodiments():
        embodiment, diags = load_embodiment(target, asm.spans.at(()))
        if embodiment is not None:
            _, diags = lower(asm, embodiment)
        errors = [d for d in diags if d.level is Severity.ERROR]
        warnings = [d for d in diags if d.level is Severity.WARNING]
        rows.append({
            "target": target,
            "compiles": not errors,
            "errors": len(errors),
            "warnings": len(warnings),
            "notes": sum(d.level is Severity.NOTE for d in diags),
            "reasons": [f"{d.code.code} {d.message}" for d in errors],
            "warning_reasons": [f"{d.code.code} {d.message}" for d in warnings],
            "diagnostics": [d.to_data() for d in diags],
        })
    return rows
