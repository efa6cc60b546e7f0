"""The copies of the vocabulary, generated: schema enumerations and per-primitive rules, the XSD's
enumerations, and the parameter tables of README.md and docs/DESIGN.md.

    python -m mpc.asm.generate            # exit 1 and name the stale files
    python -m mpc.asm.generate --write    # rewrite them in place (deterministic)

Only the parts that are pure vocabulary are rewritten; the rest of each file is kept as written.
"""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from mpc.asm import vocabulary as v

ROOT = Path(__file__).resolve().parents[2]  # the checkout
Json = dict[str, Any]


# --- JSON Schemas ----------------------------------------------------------------------------


def _at(node: Json, pointer: str) -> Json:
    for part in pointer.split("/"):
        node = node[int(part)] if isinstance(node, list) else node[part]
    return node


def _set_enum(schema: Json, pointer: str, values: Sequence[Any]) -> None:
    node = _at(schema, pointer)
    node["enum"] = [*values, None] if None in node["enum"] else list(values)


def _hand_shape_enums(schema: Json) -> None:
    """Every `hand_shape` (and `regrasp_shape`) property with an enumeration lists the
    vocabulary's shapes."""
    for name, node in schema["$defs"].items():
        for key in ("hand_shape", "regrasp_shape"):
            prop = node.get("properties", {}).get(key) if name.startswith("params_") else None
            if prop and "enum" in prop:
                _set_enum(schema, f"$defs/{name}/properties/{key}", v.HAND_SHAPES)


def _if_type(key: str, value: str, then: Json, *, required: bool = True) -> Json:
    cond: Json = {"properties": {key: {"const": value}}}
    if required:
        cond["required"] = [key]
    return {"if": cond, "then": then}


def _state_rules() -> list[Json]:
    """asm.schema.json: which parameters each state type takes, and which it requires."""
    rules = []
    for kind in v.STATE_TYPES:
        spec = v.PRIMITIVE.get(kind, v.Primitive(kind))
        props: Json = {"name": True, "type": True}
        props |= {p: {"$ref": f"#/$defs/parameters/properties/{p}"} for p in spec.parameters}
        then: Json = {"properties": props, "additionalProperties": False}
        if spec.required:
            then["required"] = list(spec.required)
        rules.append(_if_type("type", kind, then))
    return rules


def _params_rules(schema: Json, target: str) -> list[Json]:
    """A controller implementation's concrete parameters checked by its `params_NAME` definition."""
    return [_if_type("implementation", name, {"properties": {target: {"$ref": f"#/$defs/params_{name}"}}},
                     required=False)
            for name in v.CONTROLLERS if f"params_{name}" in schema["$defs"]]


def asm_schema(schema: Json) -> None:
    d = "$defs"
    _set_enum(schema, f"{d}/parameters/properties/movement", v.MOVEMENTS)
    _set_enum(schema, f"{d}/parameters/properties/hand_shape", v.HAND_SHAPES)
    _set_enum(schema, f"{d}/event/properties/type", v.EVENTS)
    _set_enum(schema, f"{d}/state/properties/type", v.STATE_TYPES)
    schema[d]["state"]["allOf"] = _state_rules()


def embodiment_schema(schema: Json) -> None:
    d = "$defs"
    _set_enum(schema, "properties/primitives/propertyNames", v.PRIMITIVES)
    _set_enum(schema, "properties/events/propertyNames", v.EVENTS)
    _set_enum(schema, f"{d}/shape", v.HAND_SHAPES)
    _set_enum(schema, f"{d}/capabilities/items", v.CAPABILITIES)
    _set_enum(schema, f"{d}/hand/properties/kind", tuple(v.HAND_KINDS))
    _set_enum(schema, f"{d}/controller/properties/implementation", v.CONTROLLERS)
    _set_enum(schema, f"{d}/detector/properties/implementation", v.DETECTORS)
    _set_enum(schema, f"{d}/params_transport/properties/mode", v.MOVEMENTS)
    _set_enum(schema, f"{d}/params_slide/properties/mode", v.MOVEMENTS)
    schema[d]["controller"]["allOf"] = _params_rules(schema, "defaults")


def bundle_schema(schema: Json) -> None:
    d = "$defs"
    _set_enum(schema, f"{d}/detector/properties/implementation", v.DETECTORS)
    _set_enum(schema, f"{d}/condition/properties/event", v.EVENTS)
    _set_enum(schema, f"{d}/terminal_state/properties/terminal", v.TERMINALS)
    _set_enum(schema, f"{d}/terminal_state/properties/primitive", v.TERMINALS)
    _set_enum(schema, f"{d}/state/properties/primitive", v.STATE_TYPES)
    _set_enum(schema, f"{d}/state/properties/terminal", v.TERMINALS)
    _set_enum(schema, f"{d}/state/properties/implementation", v.CONTROLLERS)
    _set_enum(schema, f"{d}/state/then/properties/primitive", v.PRIMITIVES)
    _set_enum(schema, f"{d}/params_transport/properties/mode", v.MOVEMENTS)
    _set_enum(schema, f"{d}/params_slide/properties/mode", v.MOVEMENTS)
    _hand_shape_enums(schema)
    schema[d]["state"]["then"]["allOf"] = _params_rules(schema, "params")


def _json(edit: Callable[[Json], None]) -> Callable[[str], str]:
    def rewrite(text: str) -> str:
        schema = json.loads(text)
        edit(schema)
        return json.dumps(schema, indent=2, ensure_ascii=False) + "\n"

    return rewrite


# --- XSD -------------------------------------------------------------------------------------


def _enumerations(values: Sequence[str], per_line: int, indent: str) -> str:
    items = [f'<xs:enumeration value="{x}"/>' for x in values]
    return "".join(f"{indent}{''.join(items[i:i + per_line])}\n" for i in range(0, len(items), per_line))


def _simple_type(text: str, name: str, values: Sequence[str], per_line: int) -> str:
    pattern = re.compile(rf'(<xs:simpleType name="{name}">\n    <xs:restriction base="xs:string">\n)'
                         r"(.*?)(    </xs:restriction>)", re.S)
    return _sub_once(pattern, lambda m: m[1] + _enumerations(values, per_line, " " * 6) + m[3], text)


def _inline_type(text: str, name: str, values: Sequence[str]) -> str:
    pattern = re.compile(rf'(<xs:simpleType name="{name}">\n    <xs:restriction base="xs:string">)'
                         r'(?:<xs:enumeration value="[^"]*"/>)+(</xs:restriction>)')
    return _sub_once(pattern, lambda m: m[1] + _enumerations(values, len(values), "")[:-1] + m[2], text)


def _event_elements(text: str) -> str:
    pattern = re.compile(r'(<xs:complexType name="transition">\n    <xs:choice minOccurs="1" '
                         r'maxOccurs="16">\n)(.*?)(    </xs:choice>)', re.S)
    lines = "".join(f'      <xs:element name="{e}" type="{e if e in v.EVENT_PARAMETERS else "empty"}"/>\n'
                    for e in v.EVENTS)
    return _sub_once(pattern, lambda m: m[1] + lines + m[3], text)


def _sub_once(pattern: re.Pattern[str], repl: Callable[[re.Match[str]], str], text: str) -> str:
    out, count = pattern.subn(repl, text)
    if count != 1:
        raise ValueError(f"schemas/asm.xsd: expected one match of {pattern.pattern[:60]!r}, found {count}")
    return out


def asm_xsd(text: str) -> str:
    text = _simple_type(text, "stateType", v.STATE_TYPES, 3)
    text = _inline_type(text, "movement", v.MOVEMENTS)
    text = _simple_type(text, "handShape", v.HAND_SHAPES, 2)
    return _event_elements(text)


# --- Markdown tables -------------------------------------------------------------------------

BEGIN = "<!-- primitives table: generated from mpc/asm/vocabulary.py by python -m mpc.asm.generate -->"
END = "<!-- end of generated table -->"


def _row(*cells: str) -> str:
    return "|" + "|".join(f" {c} " if c else " " for c in cells) + "|"


def primitive_table() -> str:
    rows = [_row("primitive", "required", "optional"), "|---|---|---|"]
    rows += [_row(p.name, ", ".join(p.required), ", ".join(p.optional)) for p in v.PRIMITIVE_SPECS]
    rows.append(_row(", ".join(v.TERMINALS), "", ""))
    return "\n".join(rows)


def markdown(text: str) -> str:
    pattern = re.compile(rf"({re.escape(BEGIN)}\n).*?(\n{re.escape(END)})", re.S)
    return _sub_once(pattern, lambda m: m[1] + primitive_table() + m[2], text)


# --- driver ----------------------------------------------------------------------------------

FILES: dict[str, Callable[[str], str]] = {
    "schemas/asm.schema.json": _json(asm_schema),
    "schemas/embodiment.schema.json": _json(embodiment_schema),
    "schemas/bundle.schema.json": _json(bundle_schema),
    "schemas/asm.xsd": asm_xsd,
    "README.md": markdown,
    "docs/DESIGN.md": markdown,
}


def generated(root: Path = ROOT) -> dict[str, tuple[str, str]]:
    """Each generated file: (its text now, the text the vocabulary gives)."""
    out = {}
    for name, rewrite in FILES.items():
        text = (root / name).read_text(encoding="utf-8")
        out[name] = (text, rewrite(text))
    return out


def main(argv: Sequence[str]) -> int:
    write = "--write" in argv
    texts = generated()
    stale = [name for name, (now, new) in texts.items() if now != new]
    for name in stale:
        if write:
            from mpc.fileio import write_atomic

            write_atomic(ROOT / name, texts[name][1])
        sys.stderr.write(f"{'rewrote' if write else 'stale'}: {name}\n")
    return 0 if write or not stale else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
