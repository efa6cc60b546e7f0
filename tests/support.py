"""Helpers the test suites share (importable from every test folder: tests/conftest.py's folder
is on sys.path)."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

from mpc import bundle as bundle_io
from mpc.asm import load
from mpc.lower import compile_asm
from mpc.resources import data_dir


@cache
def _compiled(task: str, target: str) -> str:
    asm, diags = load(task)
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, target)
    assert bundle is not None, diags
    return bundle_io.dumps(bundle)


def compiled(task: str | Path, target: str) -> dict[str, Any]:
    """A fresh copy (tests may modify it) of the bundle of `task` for `target`: a path, or the
    name of a shipped task in tasks/. Compiled once per process."""
    path = Path(task) if Path(task).is_absolute() else data_dir("tasks") / task
    return json.loads(_compiled(str(path), target))
