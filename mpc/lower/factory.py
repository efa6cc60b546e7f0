"""Lowering: the factory (Sec. 3.2), per embodiment, driven by its description.

The factory maps ONE abstract state or ONE abstract event at a time to a concrete controller or
to concrete detectors, seeing also the ASM's environment. An optional hook module
`mpc/lower/hooks/NAME.py`, named by the description's `lowering_hook: NAME`, may choose the
controller or the hand shape.
"""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import PurePath
from types import ModuleType
from typing import Any

from mpc.asm.model import Environment, Event, SpanTable, State, Transition
from mpc.diagnostics import (
    BAD_VALUE,
    HOOK_CONTROLLER,
    MISSING_SENSOR,
    TOO_WIDE,
    UNMAPPED_EVENT,
    UNMAPPED_PRIMITIVE,
    Diagnostic,
    Span,
)
from mpc.lower import params as concrete
from mpc.lower.embodiment import Embodiment
from mpc.lower.hooks import load_hook

SENSOR_NAMES = {
    "arm": "arm control",
    "hand": "a hand",
    "clock": "a clock",
    "wrist_ft": "a wrist force-torque sensor (wrist_ft)",
    "tactile": "tactile sensors (tactile)",
    "joint_encoders": "joint encoders (joint_encoders)",
}


@dataclass(frozen=True)
class StateContext:
    """What the translator tells the factory about a state besides the state itself."""

    environment: Environment
    spans: SpanTable
    entry: tuple[float, float, float] | None = None  # tool position on entry, when known
    held: str | None = None  # the object a grasp before this state took, when known
    kinematic: bool = False  # the ASM describes objects: approach poses are checked by kinematics
    held_shape: str | None = None  # the hand_shape of the grasp that took it ("": its default)
    grasp_after: State | None = None  # a move whose success leads to this grasp (preshape_moves)
    # a grasp's shapes -> the ones its preshape moves took instead to clear a solid (jaws.pick),
    # with the reason (MPC504's message)
    overrides: Mapping[str, str] | None = None
    override_reason: str | None = None


@dataclass
class MappedState:
    controller: str | None = None
    implementation: str | None = None
    params: dict[str, Any] | None = None
    sensors: list[str] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    # a preshape move's: the shapes the grasp after it takes instead (Build.chosen), and why
    chosen: dict[str, str] = field(default_factory=dict)
    chosen_reason: str | None = None


@lru_cache(maxsize=64)
def _basename(file: str) -> str:
    return PurePath(file).name


def span_data(span: Span) -> dict[str, Any]:
    """A span as bundles hold it: the file's basename only."""
    return {"file": _basename(span.file), "line": span.line, "col": span.col}


class Factory:
    """Maps abstract states and events to one embodiment's controllers and detectors."""

    def __init__(self, embodiment: Embodiment, hook: ModuleType | None = None) -> None:
        self.embodiment = embodiment
        named = embodiment.data.get("lowering_hook")  # by key, never by the description's name
        self.hook = hook if hook is not None else (load_hook(str(named)) if named else None)

    # --- states ---------------------------------------------------------------------------

    def map_state(self, state: State, ctx: StateContext) -> MappedState:
        """The controller, concrete parameters and sensors for one ASM state."""
        if state.terminal:
            return MappedState()
        entry = self.embodiment.primitive(state.type)
        if not entry:
            return MappedState(diagnostics=[self._unmapped(state)])
        obj = ctx.environment.object(state.params.get("object") or ctx.held)
        name = self._hook("choose_controller", state, obj, ctx.environment) or entry["controller"]
        controller = self.embodiment.controller(name)
        sensors = sorted(set(entry["requires"]) | set(controller["requires"]))
        out = MappedState(name, controller["implementation"], None, sensors)
        if name != entry["controller"]:
            out.diagnostics.append(self._chosen(state, name, entry["controller"]))
        out.diagnostics += self._missing(sensors, f"{state.type} -> {name}", state.span)
        build = concrete.Build(
            self.embodiment, state, obj, ctx.environment, ctx.spans,
            {**controller["defaults"], **(entry.get("defaults") or {})},
            entry.get("stand_off") or {}, ctx.entry, self._hook("hand_shape", state, obj),
            kinematic=ctx.kinematic, held_shape=ctx.held_shape,
            shape_overrides={**(self._hook("shape_overrides", state, obj) or {}),
                             **(ctx.overrides or {})},
            shape_reasons=dict.fromkeys(ctx.overrides or {}, ctx.override_reason or ""),
            closing_axis=self._hook("closing_axis", state, obj),
        )
        if ctx.grasp_after is not None and ctx.kinematic:
            self._preshape_for(build, ctx.grasp_after, ctx.environment)
        out.params = concrete.build(controller["implementation"], build)
        wide = self._hook("too_wide_hint", state, obj)   # what the hook would do instead
        out.diagnostics += [replace(d, hint=f"{wide}; or {d.hint}") if wide and d.code is TOO_WIDE
                            else d for d in build.diagnostics]
        out.chosen, out.chosen_reason = build.chosen, build.chosen_reason
        return out

    def _preshape_for(self, build: concrete.Build, grasp: State, environment: Environment) -> None:
        """Tell a move before `grasp` which object that grasp takes and the hook's shapes
        that keep its open hand clear of a solid (`clearing_shapes(grasp, obj, embodiment)`:
        grasp shape -> alternative), keyed by the grasp's concrete preshape and grasp shape
        (the state's hand_shape, else the hook's, else the controller's default)."""
        from mpc.lower.jaws import _resolve

        obj = environment.object(grasp.params.get("object"))
        alternatives = self._hook("clearing_shapes", grasp, obj) or {}
        if obj is None or not alternatives:
            return
        emb = self.embodiment
        entry = emb.primitive("grasp") or {}
        name = self._hook("choose_controller", grasp, obj, environment) or entry.get("controller")
        default = (emb.controller(name)["defaults"] or {}).get("hand_shape") if name else None
        wanted = grasp.params.get("hand_shape") or self._hook("hand_shape", grasp, obj) or default
        shape = _resolve(emb, str(wanted)) if wanted else None
        if shape is None or shape.endswith("_preshape"):
            shape = None if shape is None else _resolve(emb, shape.removesuffix("_preshape"))
        other = alternatives.get(shape) if shape else None
        pre = _resolve(emb, f"{shape}_preshape") if shape else None
        alt_pre = _resolve(emb, f"{other}_preshape") if other else None
        if shape is None or other is None or pre is None or alt_pre is None:
            return
        build.grasp_after, build.grasp_obj = grasp, obj
        build.clearing = {pre: alt_pre, shape: other}

    def _hook(self, function: str, state: State, obj: Any, environment: Any = None) -> Any:
        """The hook's `function(state, obj, embodiment)`, or None; a function that also takes
        `environment` (the ASM's known objects) is given it."""
        fn = getattr(self.hook, function, None)
        if not callable(fn):
            return None
        if environment is not None and "environment" in inspect.signature(fn).parameters:
            return fn(state, obj, self.embodiment, environment=environment)
        return fn(state, obj, self.embodiment)

    def _chosen(self, state: State, name: str, table: str) -> Diagnostic:
        hook = getattr(self.hook, "__name__", "the lowering hook")
        why = (getattr(getattr(self.hook, "choose_controller", None), "__doc__", "") or "").strip()
        return Diagnostic(
            HOOK_CONTROLLER,
            f"state '{state.name}' ({state.type}) runs '{name}' on {self.embodiment.name}, not the "
            f"table's '{table}': {hook}.choose_controller chose it for this object",
            state.span, " ".join(why.split()) or None)

    def _unmapped(self, state: State) -> Diagnostic:
        emb = self.embodiment
        return Diagnostic(
            UNMAPPED_PRIMITIVE,
            f"{emb.name} has no controller for the primitive '{state.type}' "
            f"(state '{state.name}'): {emb.name} maps {', '.join(emb.mapped_primitives)}",
            state.span,
            f"compile for an embodiment that maps '{state.type}', or describe the task "
            "without it",
        )

    def _missing(self, needs: list[str], what: str, span: Span) -> list[Diagnostic]:
        lacking = [n for n in needs if n not in self.embodiment.capabilities]
        if not lacking:
            return []
        names = ", ".join(SENSOR_NAMES.get(n, n) for n in lacking)
        return [Diagnostic(MISSING_SENSOR,
                           f"{self.embodiment.name} lacks {names}, which {what} needs", span,
                           f"compile for a robot that has {names} ('mpc targets --task FILE' "
                           "lists the robots that can run the task), or describe the task "
                           "without what needs it")]

    # --- events ---------------------------------------------------------------------------

    def map_event(self, event: Event, transition: Transition,
                  environment: Environment) -> tuple[dict[str, Any] | None, list[Diagnostic]]:
        """The concrete condition (one or more detectors) for one abstract event."""
        del transition, environment  # the shipped detectors need neither; hooks may
        entry = self.embodiment.event(event.type)
        if not entry:
            known = ", ".join(e for e, m in (self.embodiment.data.get("events") or {}).items()
                              if m) or "none"
            return None, [Diagnostic(UNMAPPED_EVENT,
                                     f"{self.embodiment.name} has no detector for the event "
                                     f"'{event.type}'", event.span,
                                     f"use an event {self.embodiment.name} detects ({known}), "
                                     "or compile for a robot that detects it ('mpc targets "
                                     "--task FILE' lists the robots that can run the task)")]
        diags: list[Diagnostic] = []
        detectors = []
        for det in entry["detectors"]:
            diags += self._missing(list(det["requires"]),
                                   f"the {event.type} detector {det['implementation']}", event.span)
            params, problems = self._detector_params(det, event)
            diags += problems
            detectors.append({"implementation": det["implementation"], "params": params,
                              "negate": bool(det.get("negate", False))})
        mapped = {"event": event.type, "span": span_data(event.span),
                  "combine": entry["combine"], "detectors": detectors}
        return mapped, diags

    def _detector_params(self, det: Mapping[str, Any],
                         event: Event) -> tuple[dict[str, Any], list[Diagnostic]]:
        params = dict(det["params"])
        kind = det["implementation"]
        if kind == "timer":
            if event.duration is None:
                return params, [Diagnostic(BAD_VALUE, "a timeout event needs a duration (s)",
                                           event.span, "write e.g. duration=\"20.0\"")]
            params["duration"] = event.duration
        elif kind in ("tactile_contact", "tactile_release"):
            params.setdefault("pads", self.embodiment.pads())
        elif kind == "finger_closure":
            params.setdefault("joints", self.embodiment.finger_joints())
        return params, []
