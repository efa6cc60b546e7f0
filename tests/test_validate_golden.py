"""Golden tests: each file in tests/golden/validate/ beside its expected `mpc validate` output."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from click.testing import CliRunner

from mpc.cli import cli

GOLDEN = Path(__file__).parent / "golden" / "validate"
CASES = sorted(p for p in GOLDEN.iterdir() if p.suffix in (".xml", ".yaml"))


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_golden(case: Path, update_golden: bool) -> None:
    cwd = os.getcwd()
    os.chdir(GOLDEN)
    try:
        result = CliRunner().invoke(cli, ["validate", case.name])
    finally:
        os.chdir(cwd)
    assert "Traceback" not in result.output
    expected = case.with_suffix(case.suffix + ".expected")
    if update_golden:
        expected.write_text(result.output, encoding="utf-8")
    assert expected.exists(), f"{expected.name} is missing: run pytest --update-golden and review it"
    assert result.output == expected.read_text(encoding="utf-8")
    assert result.exit_code == (1 if "invalid (" in result.output else 0)
