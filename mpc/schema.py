"""Loading the JSON Schemas in schemas/ (the single source of truth for structure)."""

from __future__ import annotations

import json
import re
from functools import cache
from typing import Any

from mpc.resources import data_dir


@cache
def load(name: str) -> dict[str, Any]:
    """The schema `schemas/<name>.schema.json`."""
    path = data_dir("schemas") / f"{name}.schema.json"
    return json.loads(path.read_text(encoding="utf-8"))


@cache
def validator(name: str) -> Any:
    schema = load(name)
    cls = validator_class(schema)
    return cls(schema, format_checker=cls.FORMAT_CHECKER)


def validator_class(schema: dict[str, Any]) -> Any:
    """The jsonschema validator class for `schema`, with `pattern` read as ECMA-262 reads it.

    Python's `$` also matches before a trailing newline, so `^[a-z]+$` took "go\\n" (and a state
    "go\\n" beside "go"); here `$` is the end of the string, as in JSON Schema (and jsonschema-rs).
    """
    import jsonschema

    cls = jsonschema.validators.validator_for(schema)
    return jsonschema.validators.extend(cls, {"pattern": _pattern})


def _pattern(validator: Any, pattern: str, instance: Any, _schema: Any) -> Any:
    from jsonschema.exceptions import ValidationError

    if validator.is_type(instance, "string") and not _ecma(pattern).search(instance):
        yield ValidationError(f"{instance!r} does not match {pattern!r}")


@cache
def _ecma(pattern: str) -> re.Pattern[str]:
    return re.compile(re.sub(r"(?<!\\)\$", r"\\Z", pattern))


@cache
def fast_validator(name: str) -> Any:
    """jsonschema-rs for the same schema, or None where it is not installed."""
    try:
        import jsonschema_rs
    except ImportError:
        return None
    return jsonschema_rs.validator_for(load(name))


def _resolve(node: dict[str, Any], root: dict[str, Any]) -> dict[str, Any]:
    while "$ref" in node:
        ref = node["$ref"]
        node = root
        for part in ref.removeprefix("#/").split("/"):
            node = node[part]
    return node


@cache
def form(section: str, key: str) -> str:
    """How an XML text value of `key` in `section` (parameters, object, surface) is read.

    One of "number", "numbers" (whitespace separated), "words", "text"; derived from the schema.
    """
    root = load("asm")
    owner = root["$defs"][section]["properties"]
    if key not in owner:
        return "text"
    node = _resolve(owner[key], root)
    kind = node.get("type")
    if kind == "number":
        return "number"
    if kind == "array":
        items = _resolve(node.get("items", {}), root)
        return "numbers" if items.get("type") == "number" else "words"
    return "text"


MAX_MESSAGE = 200  # characters of a schema error's message; jsonschema's repeat the whole value


def message(error: Any) -> str:
    """`error.message`, with the offending value cut short: jsonschema writes the value whole
    ("[{...5000 objects...}] is too long"), which made one diagnostic 1.4 MB."""
    text = str(error.message)
    if len(text) <= MAX_MESSAGE:
        return text
    if error.validator in ("maxItems", "minItems") and isinstance(error.instance, list):
        bound = "at most" if error.validator == "maxItems" else "at least"
        return f"{len(error.instance):,} items, but {bound} {error.validator_value} are allowed"
    shown = repr(error.instance)
    return text.replace(shown, shown[:60] + "...", 1)[:MAX_MESSAGE]
