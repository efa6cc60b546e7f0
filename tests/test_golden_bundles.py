"""Golden bundles: every task in tasks/ compiled for every target, beside its expected bundle.

tests/golden/bundles/<task file>.<target>.json is the bundle (absent when the compile fails);
<task file>.<target>.diagnostics lists the lowering diagnostics. `pytest --update-golden`
rewrites both (a missing one fails the test until then), so reviewing the diff reviews a change.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from mpc import bundle
from mpc.asm import load
from mpc.diagnostics import Diagnostic
from mpc.lower import compile_asm, list_embodiments
from mpc.resources import data_dir

GOLDEN = Path(__file__).parent / "golden" / "bundles"
TASKS = sorted(p for p in data_dir("tasks").glob("*") if p.suffix in (".xml", ".yaml", ".yml"))
CASES = [(task, target) for task in TASKS for target in list_embodiments()]


def render(diags: list[Diagnostic]) -> str:
    return "".join(f"{Path(d.span.file).name}:{d.span.line}:{d.span.col}: {d.level.value}"
                   f"[{d.code.code}] {d.message}\n" for d in diags)


def check(path: Path, text: str | None, update: bool) -> None:
    if text is None:
        if update and path.exists():
            path.unlink()
        assert not path.exists(), f"{path.name} is stale: the compile now fails"
        return
    if update:
        GOLDEN.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    assert path.exists(), f"{path.name} is missing: run pytest --update-golden and review it"
    assert text == path.read_text(encoding="utf-8"), f"{path.name} differs (--update-golden?)"


@pytest.mark.parametrize(("task", "target"), CASES,
                         ids=[f"{t.name}-{e}" for t, e in CASES])
def test_golden_bundle(task: Path, target: str, update_golden: bool) -> None:
    asm, _ = load(task)
    if asm is None:
        pytest.skip(f"{task.name} does not read")
    bun, diags = compile_asm(asm, target)
    stem = GOLDEN / f"{task.name}.{target}"
    check(stem.with_name(stem.name + ".diagnostics"), render(diags), update_golden)
    check(stem.with_name(stem.name + ".json"), bundle.dumps(bun) if bun else None, update_golden)
    if bun is not None:
        bundle.verify(bun)
