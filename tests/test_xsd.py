"""schemas/asm.xsd (for XML editors) agrees with schemas/asm.schema.json on every XML file here."""

from __future__ import annotations

from pathlib import Path

import pytest
from lxml import etree

from mpc import schema
from mpc.asm.read import parse
from mpc.asm.source import admit

ROOT = Path(__file__).resolve().parent.parent
FILES = sorted(
    p for p in [*ROOT.glob("tasks/*.xml"), *ROOT.glob("tests/**/*.xml")] if b"<!DOCTYPE" not in p.read_bytes()
)


def _xsd() -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(ROOT / "schemas" / "asm.xsd")))


def _conditional(error: object) -> bool:
    """A rule that depends on another field: which parameters a state type takes (and requires),
    which sizes an object shape takes. Value rules of the parameters themselves are structural."""
    path = list(error.schema_path)  # type: ignore[attr-defined]
    if "then" not in path or list(error.absolute_path)[:1] == ["transitions"]:  # type: ignore[attr-defined]
        return False
    rest = path[len(path) - path[::-1].index("then"):]
    return rest in (["additionalProperties"], ["required"]) or rest[:2] == ["properties", "size"]


def _json_structurally_valid(path: Path) -> bool | None:
    """None for files that are not well formed XML (both refuse them before any schema)."""
    source, _ = admit(str(path), path.read_bytes())
    assert source is not None
    data, _, reader_diags = parse(source)
    if data is None:
        return None
    errors = list(schema.validator("asm").iter_errors(data))
    # XSD 1.0 cannot express rules that depend on a state's type or an object's shape
    conditional = [e for e in errors if _conditional(e)]
    structural = [e for e in errors if e not in conditional]
    return not structural and not reader_diags


@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_xsd_agrees(path: Path) -> None:
    verdict = _json_structurally_valid(path)
    if verdict is None:
        pytest.skip("not well formed")
    doc = etree.parse(str(path), etree.XMLParser(resolve_entities=False, no_network=True))
    assert _xsd().validate(doc) == verdict, _xsd().error_log


def test_both_schemas_see_invalid_and_valid_files() -> None:
    verdicts = {_json_structurally_valid(p) for p in FILES}
    assert {True, False} <= verdicts
