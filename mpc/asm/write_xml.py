"""The XML writer: canonical data back to the Fig. 2 format (used by tests and benchmarks)."""

from __future__ import annotations

from typing import Any
from xml.sax.saxutils import quoteattr


def _text(value: Any) -> str:
    if isinstance(value, list):
        return " ".join(_text(v) for v in value)
    return repr(value) if isinstance(value, float) else str(value)


def _fields(item: dict[str, Any], skip: tuple[str, ...], indent: str) -> list[str]:
    lines = []
    for key, value in item.items():
        if key in skip:
            continue
        if key == "path":
            lines.append(f"{indent}<path>")
            for w in value:
                lines.append(f"{indent}  <position>{_text(w['position'])}</position>")
                if "orientation" in w:
                    lines.append(f"{indent}  <orientation>{_text(w['orientation'])}</orientation>")
            lines.append(f"{indent}</path>")
        else:
            lines.append(f"{indent}<{key}>{_text(value)}</{key}>")
    return lines


def to_xml(data: dict[str, Any]) -> str:
    attrs = "".join(f" {k}={quoteattr(str(data[k]))}" for k in ("name", "initial") if k in data)
    out = [f"<statemachine{attrs}>"]
    env = data.get("environment")
    if env is not None:
        out.append("  <environment>")
        if "surface" in env:
            out += ["    <surface>", *_fields(env["surface"], (), "      "), "    </surface>"]
        for key, tag in (("objects", "object"), ("obstacles", "obstacle")):
            for obj in env.get(key, []):
                out.append(f"    <{tag} name={quoteattr(obj['name'])}>")
                out += _fields(obj, ("name",), "      ")
                out.append(f"    </{tag}>")
        out.append("  </environment>")
    for s in data.get("states", []):
        out.append(f"  <state name={quoteattr(s['name'])} type={quoteattr(s['type'])}>")
        out += _fields(s, ("name", "type"), "    ")
        out.append("  </state>")
    for t in data.get("transitions", []):
        ends = f"origin={quoteattr(t['origin'])} destination={quoteattr(t['destination'])}"
        out.append(f"  <transition {ends}>")
        for e in t["events"]:
            extra = "".join(f" {k}={quoteattr(_text(v))}" for k, v in e.items() if k != "type")
            out.append(f"    <{e['type']}{extra}/>")
        out.append("  </transition>")
    out.append("</statemachine>")
    return "\n".join(out) + "\n"
