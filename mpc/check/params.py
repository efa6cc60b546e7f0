"""Parameter checks the schema cannot express: cross-field rules and references to the environment."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

from mpc.asm.model import Asm, State
from mpc.asm.read import kind_of
from mpc.asm.vocabulary import PRIMITIVE
from mpc.diagnostics import (
    BAD_VALUE,
    DUPLICATE_OBJECT,
    MISSING_PARAM,
    NO_TARGET,
    UNKNOWN_OBJECT,
    Diagnostic,
    did_you_mean,
)


def constrained_axes(asm: Asm, state: State) -> Iterator[Diagnostic]:
    movement, axes = state.params.get("movement"), state.params.get("fixed_axes")
    if movement == "constrained" and axes is None:
        yield Diagnostic(MISSING_PARAM, "constrained movement requires 'fixed_axes'",
                         state.param_span("movement"),
                         hint="add fixed_axes (e.g. x y: keep the object level)")
    elif axes is not None and movement != "constrained" and "fixed_axes" in _allowed(state):
        yield Diagnostic(BAD_VALUE, f"'fixed_axes' only applies to constrained movement, not {movement}",
                         state.param_span("fixed_axes"),
                         hint="set movement to constrained, or remove fixed_axes")


def _allowed(state: State) -> set[str]:
    spec = PRIMITIVE.get(state.type)
    return set(spec.parameters) if spec else set()


def force_range(asm: Asm, state: State) -> Iterator[Diagnostic]:
    value = state.params.get("force_range")
    if _numbers(value, 2) and value[0] >= value[1]:
        low, high = sorted(value)
        if _is_yaml(asm):
            written = f"force_range: [{low:g}, {high:g}]"
        else:
            written = f"<force_range>{low:g} {high:g}</force_range>"
        more = f" ({written})" if low < high else " (two different forces)"
        yield Diagnostic(BAD_VALUE, f"force_range must be [F_min, F_max] with F_min < F_max (got {value})",
                         state.param_span("force_range"),
                         hint=f"give the smaller force first, in newtons{more}: the slide presses "
                              "within this band (Eq. 6)")


def object_reference(asm: Asm, state: State) -> Iterator[Diagnostic]:
    name = state.params.get("object")
    if isinstance(name, str) and asm.environment.object(name) is None:
        known = [o.name for o in asm.environment.objects]
        hint = did_you_mean(name, known) or (
            f"known objects: {', '.join(known)}" if known else "add it to the <environment> section"
        )
        yield Diagnostic(UNKNOWN_OBJECT, f"object '{name}' is not in the environment",
                         state.param_span("object"), hint=hint)


def motion_target(asm: Asm, state: State) -> Iterator[Diagnostic]:
    if state.type in ("move", "push") and "path" not in state.params and not asm.environment.objects:
        msg = (f"{state.type} state '{state.name}' has no path and the ASM describes no object: it will "
               "move relative to the default scene's object")
        yield Diagnostic(NO_TARGET, msg, state.span, hint=_motion_target_hint(asm))


def _is_yaml(asm: Asm) -> bool:
    """Whether the task's own file is YAML (hints are written in its syntax), else XML."""
    return kind_of(asm.file, getattr(asm.spans.source, "raw", b"")) == "yaml"


def _motion_target_hint(asm: Asm) -> str:
    """MPC204's hint in the syntax of the task's own file (XML elements or YAML keys)."""
    if _is_yaml(asm):
        return ("give a path (path: [{position: [x, y, z]}]), or describe the object under "
                "environment: objects: to move relative to it")
    return "give a <path>, or describe the object in <environment> to move relative to it"


def _numbers(value: Any, n: int) -> bool:
    return (isinstance(value, list) and len(value) == n
            and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value))


STATE_RULES = (constrained_axes, force_range, object_reference, motion_target)


def environment_rules(asm: Asm) -> Iterator[Diagnostic]:
    seen: dict[str, Any] = {}
    for obj in (*asm.environment.objects, *asm.environment.obstacles):
        if obj.name in seen:
            yield Diagnostic(DUPLICATE_OBJECT, f"duplicate object name '{obj.name}'", obj.span,
                             hint="rename one of them: states name objects and obstacles by "
                                  "name, so each name must be unique in the environment",
                             notes=(f"first defined at line {seen[obj.name].line}",))
        seen.setdefault(obj.name, obj.span)
        approach = obj.data.get("approach")
        if _numbers(approach, 3) and math.hypot(*approach) < 1e-6:
            yield Diagnostic(BAD_VALUE, f"approach direction of '{obj.name}' is the zero vector",
                             asm.spans.at((*obj.where, "approach")),
                             hint="give a unit vector, e.g. 0 0 -1 for a top grasp")
