"""The YAML writer: a model back to the YAML form (events as `name` or `{name: {attr: value}}`)."""

from __future__ import annotations

from typing import Any

import yaml

from mpc.asm.model import Asm


def _event(ev: dict[str, Any]) -> Any:
    attrs = {k: v for k, v in ev.items() if k != "type"}
    return {ev["type"]: attrs} if attrs else ev["type"]


def to_yaml(asm: Asm) -> str:
    data = dict(asm.to_data())
    data["transitions"] = [
        {**t, "events": [_event(e) for e in t.get("events", [])]} for t in data.get("transitions", [])
    ]
    return yaml.safe_dump({"statemachine": data}, sort_keys=False, allow_unicode=True)
