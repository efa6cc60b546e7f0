"""Hostile or broken input never gives a traceback and is refused in bounded time and memory."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from mpc.asm import read_bytes
from mpc.check import check_bytes, validate_file
from mpc.diagnostics import has_errors


def codes(raw: bytes, name: str = "x.xml") -> set[str]:
    _, diags = check_bytes(raw, name)
    return {d.code.code for d in diags}


def test_external_entities_are_never_read(tmp_path: Path) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET")
    raw = (f'<!DOCTYPE s [<!ENTITY x SYSTEM "file://{secret}">]>'
           '<statemachine><state name="a" type="move"><movement>&x;</movement></state></statemachine>')
    _, diags = read_bytes(raw.encode(), "x.xml")
    assert [d.code.code for d in diags] == ["MPC005"]
    assert all("TOPSECRET" not in d.message for d in diags)


def test_entity_bomb_is_refused_quickly() -> None:
    refs = [f"&e{i - 1};" * 10 for i in range(1, 12)]
    entities = "".join(f'<!ENTITY e{i} "{ref}">' for i, ref in enumerate(refs, start=1))
    raw = f'<!DOCTYPE s [<!ENTITY e0 "boom">{entities}]><statemachine>&e11;</statemachine>'
    start = time.perf_counter()
    assert codes(raw.encode()) == {"MPC005"}
    assert time.perf_counter() - start < 1.0


def test_yaml_python_tags_are_refused() -> None:
    raw = b"statemachine: !!python/object/apply:os.system ['touch /tmp/mpc-pwned']\n"
    assert codes(raw, "x.yaml") == {"MPC005"}
    assert not Path("/tmp/mpc-pwned").exists()


def test_yaml_alias_bomb_is_refused_quickly() -> None:
    lines = ['a0: &a0 ["x","x","x","x","x","x","x","x","x","x"]']
    lines += [f"a{i}: &a{i} [{','.join([f'*a{i-1}'] * 10)}]" for i in range(1, 9)]
    raw = ("\n".join(lines) + "\nstatemachine: {states: [*a8], transitions: []}\n").encode()
    start = time.perf_counter()
    assert codes(raw, "x.yaml") == {"MPC005"}
    assert time.perf_counter() - start < 2.0


def test_files_over_the_size_limit_are_refused_with_the_limit_named() -> None:
    _, diags = read_bytes(b"<statemachine>" + b" " * 2000 + b"</statemachine>", "x.xml", max_bytes=1000)
    assert [d.code.code for d in diags] == ["MPC001"]
    assert "1,000 bytes" in diags[0].message


@pytest.mark.parametrize(
    ("raw", "name", "code"),
    [
        (b"\xff\xfe<statemachine/>", "x.xml", "MPC002"),
        (b"<statemachine><state", "x.xml", "MPC003"),
        (b"statemachine: [", "x.yaml", "MPC004"),
        (b"", "x.yaml", "MPC004"),
        (b"- 1\n- 2\n", "x.yaml", "MPC011"),
        (b"<other/>", "x.xml", "MPC011"),
        (b"statemachine: 3\n", "x.yaml", "MPC011"),
        (b"statemachine: {states: 1, transitions: x}\n", "x.yaml", "MPC203"),
        (b"statemachine: {states: [{name: a, type: move, movement: .nan}], transitions: []}\n",
         "x.yaml", "MPC012"),  # NaN is refused by the reader, before the schema sees it
    ],
)
def test_broken_input_gets_a_diagnostic(raw: bytes, name: str, code: str) -> None:
    assert code in codes(raw, name)


def test_unreadable_file_is_a_diagnostic(tmp_path: Path) -> None:
    _, diags = validate_file(tmp_path)  # a directory cannot be read as a file
    assert has_errors(diags)


def test_reading_does_not_check_the_schema_the_check_stage_does() -> None:
    raw = (b"statemachine: {states: [{name: a, type: move, movement: 3}, {name: b, type: success}],"
           b" transitions: [{origin: a, destination: b, events: [success]}]}\n")
    asm, diags = read_bytes(raw, "x.yaml")
    assert asm is not None and diags == []  # the model of schema-invalid data is still built
    _, checked = check_bytes(raw, "x.yaml")
    assert "MPC203" in {d.code.code for d in checked}
    assert any("must be one of free, guarded, constrained" in d.message for d in checked)
