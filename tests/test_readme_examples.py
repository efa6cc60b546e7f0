"""The README's example task and the shipped tasks compile where the README says they run."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from mpc.asm import read_bytes
from mpc.check import validate_bytes
from mpc.diagnostics import Severity
from mpc.lower import compile_asm, list_embodiments

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
TASKS = sorted((ROOT / "tasks").glob("*.*"))
# what keeps a task off a robot, as the README's "What the tests check" table says: a primitive
# the robot does not map (slide on the Melfa) and a hand shape it lacks; never the workspace
NOT_MAPPED = {"MPC301", "MPC304"}


def example() -> bytes:
    found = re.search(r"```xml\n(<statemachine name=\"pick\".*?</statemachine>\n)```", README, re.S)
    assert found, "README.md lost its example task"
    return found.group(1).encode()


def test_the_readme_example_validates_without_a_warning() -> None:
    asm, diags = validate_bytes(example(), "README.md")
    assert asm is not None, diags
    assert [d for d in diags if d.level is not Severity.NOTE] == []


@pytest.mark.parametrize("target", list_embodiments())
def test_the_readme_example_compiles_for_every_robot(target: str) -> None:
    asm, _ = read_bytes(example(), "README.md")
    bundle, diags = compile_asm(asm, target)
    assert bundle is not None, [str(d) for d in diags]


@pytest.mark.parametrize("task", TASKS, ids=[t.name for t in TASKS])
def test_shipped_tasks_are_kept_off_a_robot_only_by_its_mapping(task: Path) -> None:
    for target in list_embodiments():
        asm, _ = read_bytes(task.read_bytes(), str(task))
        bundle, diags = compile_asm(asm, target)
        errors = {d.code.code for d in diags if d.level is Severity.ERROR}
        assert bundle is not None or errors <= NOT_MAPPED, (target, sorted(errors))
