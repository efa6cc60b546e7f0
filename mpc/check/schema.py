"""Schema check: the canonical data against schemas/asm.schema.json, errors mapped to spans and codes."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from mpc import schema
from mpc.asm.model import SpanTable
from mpc.asm.vocabulary import EVENTS, HAND_SHAPES, STATE_TYPES
from mpc.diagnostics import (
    BAD_VALUE,
    MISSING_PARAM,
    NO_STATES,
    SCHEMA,
    UNEXPECTED_PARAM,
    UNKNOWN_ELEMENT,
    UNKNOWN_EVENT,
    UNKNOWN_PRIMITIVE,
    Diagnostic,
    did_you_mean,
)

_VALUE_RULES = {
    "type", "minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "minItems", "maxItems",
    "uniqueItems", "pattern", "enum", "const",
}


def schema_diagnostics(data: Any, spans: SpanTable, *, accelerate: bool = True) -> Iterator[Diagnostic]:
    """Every schema violation of `data`, as a diagnostic at the element it concerns.

    python-jsonschema is the reference and explains each error; jsonschema-rs (about 800x faster)
    decides first whether there is anything to explain and where, so a valid 100,000-state file
    costs milliseconds and an invalid one only the failing items' worth of Python validation.
    """
    for error in reference_errors(data, accelerate=accelerate):
        yield from _explain(error, data, spans)


def reference_errors(data: Any, *, accelerate: bool = True) -> Iterator[Any]:
    fast = schema.fast_validator("asm") if accelerate else None
    if fast is None:
        yield from schema.validator("asm").iter_errors(data)
        return
    if fast.is_valid(data):
        return
    failing = sorted({_item(list(e.instance_path)) for e in fast.iter_errors(data)}, key=str)
    for prefix in failing:
        yield from _errors_at(data, prefix)


_ITEM_DEFS = {"states": "state", "transitions": "transition", "environment": "environment"}


def _item(path: list[Any]) -> tuple[Any, ...]:
    """The smallest independently checkable part holding an error: one state, transition, or env."""
    if len(path) >= 2 and path[0] in ("states", "transitions") and isinstance(path[1], int):
        return (path[0], path[1])
    if path[:1] == ["environment"]:
        return ("environment",)
    return ()


def _errors_at(data: Any, prefix: tuple[Any, ...]) -> Iterator[Any]:
    ref = schema.validator("asm")
    if not prefix:
        # the document's own keys: check it with its item lists emptied (their items are checked apart)
        skeleton = {k: ([] if k in ("states", "transitions") and isinstance(v, list) else v)
                    for k, v in data.items()} if isinstance(data, dict) else data
        for error in ref.iter_errors(skeleton):
            path = list(error.absolute_path)
            emptied = path == ["states"] and error.validator == "minItems" and data.get("states")
            if not emptied and path[:1] != ["environment"]:
                yield error
        return
    instance = data
    for key in prefix:
        instance = instance[key]
    sub = ref.evolve(schema=schema.load("asm")["$defs"][_ITEM_DEFS[prefix[0]]])
    for error in sub.iter_errors(instance):
        error.path.extendleft(reversed(prefix))
        yield error


def _where(path: tuple[Any, ...]) -> str:
    if len(path) >= 2 and path[0] == "states":
        return "state"
    if len(path) >= 2 and path[0] == "transitions":
        return "event" if "events" in path[2:3] else "transition"
    if path[:1] == ("environment",):
        return "environment"
    return "document"


def _timeout_hint(spans: SpanTable) -> str:
    """How to write a timeout's duration, in the syntax of the task's own file."""
    from mpc.asm.read import kind_of

    if kind_of(spans.file, getattr(spans.source, "raw", b"")) == "yaml":
        return "write {timeout: {duration: 5}} (seconds) in the transition's events"
    return 'write <timeout duration="5"/> (seconds)'


def _state_type(data: Any, path: tuple[Any, ...]) -> str:
    try:
        return str(data["states"][path[1]]["type"])
    except (KeyError, IndexError, TypeError):
        return "?"


def _explain(error: Any, data: Any, spans: SpanTable) -> Iterator[Diagnostic]:
    path = tuple(error.absolute_path)
    where = _where(path)
    rule = error.validator
    if _no_states(error, path):
        yield Diagnostic(NO_STATES, "the state machine has no states", spans.at(path),
                         hint="add the states, at least one that ends in success or failure")
    elif rule == "additionalProperties":
        yield from _extra_keys(error, data, path, where, spans)
    elif rule == "required":
        missing = error.message.split("'")[1] if "'" in error.message else "?"
        if where == "state" and len(path) == 2 and missing not in ("name", "type"):
            kind = _state_type(data, path)
            yield Diagnostic(MISSING_PARAM, f"{kind} requires parameter '{missing}'", spans.at(path),
                             hint=f"add '{missing}' to the state")
        elif where == "event":
            yield Diagnostic(BAD_VALUE, f"the timeout event needs a {missing}", spans.at(path),
                             hint=_timeout_hint(spans))
        elif missing == "size" and len(path) == 3 and path[1] in ("objects", "obstacles"):
            yield _missing_size(data, path, spans)
        else:
            yield Diagnostic(SCHEMA, f"{where} is missing '{missing}'", spans.at(path),
                             hint=f"add '{missing}' (README, \"The ASM format\", lists every key)")
    elif rule == "enum" and path[-1:] == ("type",) and where == "state":
        yield _unknown(UNKNOWN_PRIMITIVE, "state type", error.instance, STATE_TYPES, spans.at(path))
    elif rule == "enum" and path[-1:] == ("type",) and where == "event":
        yield _unknown(UNKNOWN_EVENT, "event", error.instance, EVENTS, spans.at(path))
    elif rule == "enum" and path[-1:] == ("hand_shape",):
        yield _unknown(BAD_VALUE, "hand shape", error.instance, HAND_SHAPES, spans.at(path))
    elif rule == "not" and path[:1] == ("transitions",):
        yield Diagnostic(BAD_VALUE, "only a timeout event takes a duration", spans.at(path),
                         hint="remove the duration, or make the event a timeout")
    elif rule == "type" and isinstance(error.instance, str) and error.validator_value == "array":
        msg = f"'{_name(path)}' must be numbers separated by spaces (got {_short(error.instance)})"
        yield Diagnostic(BAD_VALUE, msg, spans.at(path),
                         hint="write the numbers separated by spaces in XML (0.2 0.6 0.25), a list in "
                         "YAML ([0.2, 0.6, 0.25])")
    elif rule in _VALUE_RULES:
        yield Diagnostic(BAD_VALUE, _value_message(error, path), spans.at(path),
                         hint=_value_hint(error, path))
    else:
        yield Diagnostic(SCHEMA, schema.message(error), spans.at(path),
                         hint="README, \"The ASM format\", gives every key's form and range")


_SIZE_FORMS = {"box": "size: x y z extents (m)", "cylinder": "size: radius height (m)",
               "sphere": "size: radius (m)"}


def _missing_size(data: Any, path: tuple[Any, ...], spans: SpanTable) -> Diagnostic:
    """An object or obstacle without `size`: say which one, and the form its shape takes (a mesh
    needs none: its URDF gives the geometry)."""
    try:
        item = data["environment"][path[1]][path[2]]
        name, shape = item.get("name", "?"), item.get("shape", "?")
    except (KeyError, IndexError, TypeError, AttributeError):
        name, shape = "?", "?"
    kind = "object" if path[1] == "objects" else "obstacle"
    return Diagnostic(SCHEMA, f"{kind} {name!r} of shape {shape!r} is missing 'size'", spans.at(path),
                      hint=f"add {_SIZE_FORMS.get(str(shape), 'its size')}")


def _no_states(error: Any, path: tuple[Any, ...]) -> bool:
    """`states` absent, empty or null (`states:` with nothing under it)."""
    if path == () and error.validator == "required":
        return "'states'" in error.message
    return path == ("states",) and (error.validator == "minItems" or error.instance is None)


def _unknown(code: Any, what: str, value: Any, choices: tuple[str, ...], span: Any) -> Diagnostic:
    hint = did_you_mean(str(value), choices) if isinstance(value, str) else None
    return Diagnostic(code, f"unknown {what} {value!r}", span,
                      hint=hint or f"one of: {', '.join(choices)}")


def _name(path: tuple[Any, ...]) -> str:
    names = [p for p in path if isinstance(p, str)]
    return names[-1] if names else "value"


def _value_message(error: Any, path: tuple[Any, ...]) -> str:
    name, got, rule, limit = _name(path), error.instance, error.validator, error.validator_value
    if isinstance(path[-1] if path else None, int):
        name = f"{name}[{path[-1]}]"
    words = {
        "minimum": f"at least {limit}",
        "maximum": f"at most {limit}",
        "exclusiveMinimum": f"greater than {limit}",
        "exclusiveMaximum": f"less than {limit}",
        "minItems": f"at least {limit} values",
        "maxItems": f"at most {limit} values",
        "uniqueItems": "without repeated values",
        "pattern": "a name of letters, digits and _ (starting with a letter or _)",
        "type": f"of type {limit}",
        "enum": "one of " + ", ".join(map(str, limit)) if isinstance(limit, list) else "",
        "const": f"{limit!r}",
    }
    return f"'{name}' must be {words[rule]} (got {_short(got)})"


# The unit of each ASM key a range applies to (README, "The ASM format"), for the hint of a
# value out of range: a size written in millimetres is told the metre form.
_UNITS = {
    "size": "in metres (box: x y z extents; cylinder: radius height; sphere: radius)",
    "position": "in metres, in the task frame (z up from the surface)", "height": "in metres",
    "mass": "in kilograms", "friction": "a coefficient", "scale": "a factor on the mesh's size",
    "orientation": "in degrees (roll pitch yaw)", "approach": "a unit vector (0 0 -1: from above)",
    "distance": "in metres", "velocity": "in m/s", "acceleration": "in m/s^2",
    "force_threshold": "in newtons", "force_range": "in newtons (F_min F_max)", "grip_force": "in newtons",
    "pregrasp_size": "in metres", "duration": "in seconds",
}
_METRIC = {"size": "a 5 cm box is 0.05 0.05 0.05", "position": "50 cm is 0.5",
           "mass": "150 g is 0.15", "distance": "15 cm is 0.15", "pregrasp_size": "8 cm is 0.08",
           "height": "10 cm is 0.1"}
_BOUND_RULES = ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum")


def _value_hint(error: Any, path: tuple[Any, ...]) -> str:
    """How to fix a value out of range or of the wrong form: the key's unit, and for a large
    length or mass the metric form (millimetres and grams are the usual slip); for a key without
    a unit the choices (an enum) or where the key's form is written down."""
    name = _name(path)
    unit = _UNITS.get(name)
    if unit is None:
        if error.validator == "enum" and isinstance(error.validator_value, list):
            got = error.instance
            close = did_you_mean(got, [str(v) for v in error.validator_value]) \
                if isinstance(got, str) else None
            return close or f"write one of {', '.join(map(str, error.validator_value))}"
        return "README, \"The ASM format\", gives every key's form and range"
    hint = f"{name} is {unit}"
    got = error.instance
    if error.validator in _BOUND_RULES and name in _METRIC and isinstance(got, int | float) \
            and abs(got) > 5:
        hint += f" ({_METRIC[name]})"
    return hint


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _extra_keys(error: Any, data: Any, path: tuple[Any, ...], where: str,
                spans: SpanTable) -> Iterator[Diagnostic]:
    allowed = [k for k in error.schema.get("properties", {}) if k not in ("name", "type")]
    for key in sorted(set(error.instance) - set(error.schema.get("properties", {}))):
        at = spans.at((*path, key))
        if where == "state" and len(path) == 2:
            kind = _state_type(data, path)
            hint = did_you_mean(key, allowed) or (
                f"{kind} takes: {', '.join(allowed)}" if allowed else f"{kind} takes no parameters"
            )
            yield Diagnostic(UNEXPECTED_PARAM, f"parameter '{key}' does not belong to {kind}", at, hint)
        elif where == "event":
            yield Diagnostic(BAD_VALUE, f"unknown event attribute '{key}'", at,
                             hint="only timeout takes an attribute: duration")
        else:
            expected = f"expected one of: {', '.join(allowed)}" if allowed else None
            hint = did_you_mean(key, allowed) or expected
            yield Diagnostic(UNKNOWN_ELEMENT, f"unknown {where} key '{key}'", at, hint)
