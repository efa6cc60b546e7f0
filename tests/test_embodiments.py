"""Embodiments are data: no module, test or bench spells the list of robots."""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

from mpc.lower import list_embodiments

ROOT = Path(__file__).resolve().parents[1]


def _robot_lists(tree: ast.AST, names: set[str]) -> list[int]:
    """Lines of list, tuple and set literals that name two or more shipped robots."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.List | ast.Tuple | ast.Set):
            spelled = {e.value for e in node.elts if isinstance(e, ast.Constant)} & names
            if len(spelled) >= 2:
                found.append(node.lineno)
    return found


def test_no_module_or_test_hard_codes_the_robots() -> None:
    names = set(list_embodiments())
    assert len(names) >= 2
    offenders = {}
    for folder in ("mpc", "tests", "bench"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            lines = _robot_lists(ast.parse(path.read_text()), names)
            if lines:
                offenders[str(path.relative_to(ROOT))] = lines
    assert not offenders


def test_the_check_finds_a_hard_coded_list() -> None:
    tree = ast.parse("ROBOTS = ('a', 'b')\nfor t in ['c']: pass\n")
    assert _robot_lists(tree, set("abc")) == [1]


def test_design_documents_every_key_of_the_embodiment_schema() -> None:
    schema = json.loads((ROOT / "schemas" / "embodiment.schema.json").read_text())
    text = (ROOT / "docs" / "DESIGN.md").read_text()
    section = text[text.index("## Embodiment description"):text.index("## The bundle")]

    def keys(node: object) -> set[str]:
        if isinstance(node, dict):
            found = set(node.get("properties") or {}) if isinstance(node.get("properties"), dict) else set()
            return found.union(*(keys(v) for k, v in node.items() if k != "params_transport"))
        if isinstance(node, list):
            return set().union(*(keys(v) for v in node))
        return set()

    embodiment_keys = keys({k: v for k, v in schema.items() if k != "$defs"}) | keys(
        {k: v for k, v in schema["$defs"].items() if not k.startswith("params_")})
    missing = sorted(k for k in embodiment_keys if not re.search(rf"(?<![\w]){k}(?![\w])", section))
    assert not missing
