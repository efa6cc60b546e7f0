"""The shared strict loader (mpc/strictload.py): bounded reads, strict YAML and JSON, spans."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from mpc import strictload
from mpc.diagnostics import DiagnosticError, Span
from mpc.strictload import load_json, load_yaml, read_bounded


def refusal(call: object, *args: object, **kwargs: object) -> tuple[str, Span, str | None]:
    with pytest.raises(DiagnosticError) as info:
        call(*args, **kwargs)  # type: ignore[operator]
    d = info.value.diagnostics[0]
    return d.code.code, d.span, d.hint


# --- read_bounded ------------------------------------------------------------------------------
def test_a_file_within_the_limit_is_read(tmp_path: Path) -> None:
    path = tmp_path / "a.yaml"
    path.write_bytes(b"x: 1\n")
    assert read_bounded(path, 100, "scene file") == b"x: 1\n"


def test_a_regular_file_over_the_limit_is_refused_by_its_size(tmp_path: Path) -> None:
    path = tmp_path / "a.yaml"
    path.write_bytes(b"#" * 101)
    code, span, hint = refusal(read_bounded, path, 100, "scene file")
    assert (code, span) == ("MPC001", Span(str(path)))
    assert hint and "100 bytes" in hint


def test_dev_zero_is_read_only_up_to_the_limit() -> None:
    start = time.perf_counter()
    code, span, _ = refusal(read_bounded, "/dev/zero", 4 << 20, "trace")
    assert (code, span.file) == ("MPC001", "/dev/zero")
    assert time.perf_counter() - start < 5


def test_a_pipe_is_read_once(tmp_path: Path) -> None:
    read_end, write_end = os.pipe()
    os.write(write_end, b'{"a": 1}')
    os.close(write_end)
    try:
        assert read_bounded(f"/dev/fd/{read_end}", 100, "bundle") == b'{"a": 1}'
    finally:
        os.close(read_end)


def test_directories_and_missing_files_are_unreadable(tmp_path: Path) -> None:
    assert refusal(read_bounded, tmp_path, 100, "scene file")[0] == "MPC007"
    assert refusal(read_bounded, tmp_path / "none.yaml", 100, "scene file")[0] == "MPC007"


# --- YAML --------------------------------------------------------------------------------------
def test_yaml_gives_plain_data_and_spans() -> None:
    loaded = load_yaml(b"a:\n  b: [1, 2.5]\n  c: x\n", "s.yaml")
    assert loaded.data == {"a": {"b": [1, 2.5], "c": "x"}}
    assert loaded.spans.at(("a", "c")) == Span("s.yaml", 3, 3)
    assert loaded.spans.at(("a", "c", "deeper")) == Span("s.yaml", 3, 3)  # nearest ancestor


@pytest.mark.parametrize(
    ("raw", "code", "line"),
    [
        (b"a: &x [1]\nb: *x\n", "MPC005", 2),
        (b"a: !!python/object:os.system x\n", "MPC005", 1),
        (b"a: 1\na: 2\n", "MPC008", 2),
        (b"a: 1\na: [1, 2]\n", "MPC008", 2),
        (b"a: 1\na: {b: 1}\n", "MPC008", 2),
        (b"? [1, 2]\n: x\n", "MPC014", 1),
        (b"? {a: 1}\n: x\n", "MPC014", 1),
        (b"a: " + b"[" * 100_000 + b"]" * 100_000 + b"\n", "MPC009", 1),
        (b"a: " + b"9" * 10_000 + b"\n", "MPC012", 1),
        (b"a: .nan\n", "MPC012", 1),
        (b"a:\n  - .inf\n", "MPC012", 2),
        (b"a: -.Inf\n", "MPC012", 1),
        (b"a: 1.0e+999\n", "MPC012", 1),
        (b"a: [1,\n", "MPC004", 2),
        (b"a: 1\n---\nb: 2\n", "MPC004", 2),
        (b"a: \xff\n", "MPC002", 1),
    ],
)
def test_yaml_refusals_are_coded_with_a_position(raw: bytes, code: str, line: int) -> None:
    got, span, hint = refusal(load_yaml, raw, "s.yaml")
    assert (got, span.file, span.line) == (code, "s.yaml", line)
    assert hint


def test_an_alias_bomb_is_refused_quickly_with_a_short_message() -> None:
    bomb = b"a: &a [x, x, x, x, x, x, x, x, x]\n" + b"".join(
        b"%c: &%c [%s]\n" % (98 + i, 98 + i, b",".join([b"*%c" % (97 + i)] * 9)) for i in range(9))
    start = time.perf_counter()
    with pytest.raises(DiagnosticError) as info:
        load_yaml(bomb, "s.yaml")
    assert time.perf_counter() - start < 1
    assert info.value.diagnostics[0].code.code == "MPC005"
    assert len(str(info.value)) < 200


def test_every_duplicate_key_is_reported() -> None:
    with pytest.raises(DiagnosticError) as info:
        load_yaml(b"a: 1\na: 2\nb: {c: 1, c: 2}\n", "s.yaml")
    assert [(d.code.code, d.span.line) for d in info.value.diagnostics] == [("MPC008", 2), ("MPC008", 3)]


# --- JSON --------------------------------------------------------------------------------------
def test_json_gives_plain_data() -> None:
    assert load_json(b'{"a": [1, 2.5, "x", null, true]}', "b.json").data == {"a": [1, 2.5, "x", None, True]}


@pytest.mark.parametrize(
    ("raw", "code", "line", "col"),
    [
        (b'{"a": 1,\n "a": 2}', "MPC008", 2, 2),
        (b'{"a": {"b": 1, "b": 2}}', "MPC008", 1, 16),
        (b"[" * 100_000 + b"]" * 100_000, "MPC009", 1, 1),
        (b'{"a": ' + b"9" * 10_000 + b"}", "MPC012", 1, 7),
        (b'{"a": NaN}', "MPC012", 1, 7),
        (b'{"a": [1,\n -Infinity]}', "MPC012", 2, 2),
        (b'{"a": 1e999}', "MPC012", 1, 7),
        (b'{"a": 1,\n', "MPC013", 2, 1),
        (b'{"a": "\xff"}', "MPC002", 1, 8),
    ],
)
def test_json_refusals_are_coded_with_a_position(raw: bytes, code: str, line: int, col: int) -> None:
    got, span, hint = refusal(load_json, raw, "b.json")
    assert (got, span) == (code, Span("b.json", line, col))
    assert hint


def test_json_strings_do_not_count_as_nesting_or_numbers() -> None:
    raw = b'{"a": "' + b"[" * 1000 + b"9" * 1000 + b'", "b": "NaN"}'
    assert load_json(raw, "b.json").data["b"] == "NaN"


def test_json_depth_counts_levels() -> None:
    assert strictload.json_depth(b'{"a": [[1], {"b": []}]}', 64) == 4
    assert strictload.json_depth(b"[" * 500 + b"]" * 500, 64) == 65


# --- lone surrogates (hostile8): a bundle with "\ud800" was an internal UnicodeEncodeError -------
def test_a_lone_surrogate_escape_is_refused_at_its_position() -> None:
    code, span, hint = refusal(load_json, b'{"a": 1,\n "b": "x\\ud800y"}', "b.json")
    assert (code, span.line, span.col) == ("MPC002", 2, 9) and hint
    code, _, _ = refusal(load_json, b'{"b": "\\udc00"}', "b.json")
    assert code == "MPC002"


def test_a_surrogate_pair_and_an_escaped_backslash_pass() -> None:
    assert load_json(b'{"b": "\\ud83d\\ude00"}', "b.json").data == {"b": "\U0001f600"}
    assert load_json(b'{"b": "\\\\ud800"}', "b.json").data == {"b": "\\ud800"}


# --- json_span (hostile8): bundle problems are placed at the path they name ----------------------
def test_json_span_finds_members_and_items() -> None:
    raw = b'{\n  "a": [\n    {"x": 1},\n    {"x": 2, "y\\"z": [3, 4]}\n  ],\n  "b": {}\n}\n'
    where = {p: (s.line, s.col) for p in ("a", "a/0", "a/1", "a/1/y\"z", "a/1/y\"z/1", "b", "a/2", "c")
             for s in [strictload.json_span(raw, "f.json", p)]}
    assert where == {"a": (2, 3), "a/0": (3, 5), "a/1": (4, 5), "a/1/y\"z": (4, 14),
                     "a/1/y\"z/1": (4, 26), "b": (6, 3), "a/2": (0, 0), "c": (0, 0)}
    assert strictload.json_span(raw, "f.json", ("a", 1, "x")).line == 4


# --- FIFOs (hostile8): a named FIFO nobody writes hung every reader (`mpc targets` over a folder) --
def test_a_fifo_nobody_writes_is_refused_after_the_wait(tmp_path: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(strictload, "PIPE_WAIT_S", 0.2)
    fifo = tmp_path / "r.yaml"
    os.mkfifo(fifo)
    start = time.monotonic()
    code, _, hint = refusal(read_bounded, fifo, 100, "embodiment description")
    assert code == "MPC007" and hint and "pipe" in hint
    assert time.monotonic() - start < 5


def test_a_fifo_a_process_writes_into_is_read(tmp_path: Path) -> None:
    import threading

    fifo = tmp_path / "t.yaml"
    os.mkfifo(fifo)

    def write() -> None:
        time.sleep(0.3)
        fifo.write_bytes(b"x: 1\n")

    writer = threading.Thread(target=write)
    writer.start()
    assert read_bounded(fifo, 100, "scene file") == b"x: 1\n"
    writer.join()


def test_a_directory_is_named_with_its_article(tmp_path: Path) -> None:
    _, _, hint = refusal(read_bounded, tmp_path, 100, "embodiment description")
    assert hint == "give the path of an embodiment description"


# --- the 64-bit integer range (hostile8): a description default of 10**30 crashed the bundle writer
@pytest.mark.parametrize("number", ["1" + "0" * 30, str(2 ** 64), str(-(2 ** 63) - 1)])
def test_an_integer_outside_64_bits_is_refused_in_yaml_and_json(number: str) -> None:
    for load, text in ((load_yaml, f"a:\n  b: {number}\n"), (load_json, f'{{"a":\n {{"b": {number}}}}}')):
        code, span, hint = refusal(load, text.encode(), "f")
        assert (code, span.line) == ("MPC012", 2) and hint
    assert strictload.plain_problems({"b": int(number)}, lambda p: Span("f"))


def test_the_64_bit_ends_pass() -> None:
    for number in (2 ** 64 - 1, -(2 ** 63)):
        assert load_yaml(f"a: {number}\n".encode(), "f").data == {"a": number}
        assert load_json(f'{{"a": {number}}}'.encode(), "f").data == {"a": number}


@pytest.mark.parametrize(("raw", "line", "col", "says", "hint"), [
    (b"a: &m {x: 1}\nb:\n  <<: *m\n  y: 2\n", 3, 3, "merge keys ('<<') are refused",
     "write the merged keys out"),
    (b"name: 2024-01-01\n", 1, 7, "'2024-01-01' reads as a YAML timestamp",
     "quote it to make it text: '2024-01-01'"),
    (b"- {name: =}\n", 1, 10, "'=' reads as a YAML value", "quote it"),
])
def test_plain_text_yaml_reads_as_another_type_names_what_was_written(
        raw: bytes, line: int, col: int, says: str, hint: str) -> None:
    """A merge key, a date or `=` resolve to YAML 1.1 types mpc refuses; the user wrote no tag,
    so the diagnostic no longer says "YAML tag 'tag:yaml.org,2002:merge' ... remove the tag"
    but what they wrote and how to keep it text (a user's anchors-and-merge-keys task)."""
    with pytest.raises(DiagnosticError) as err:
        load_yaml(raw, "f.yaml")
    d = err.value.diagnostics[0]
    assert (d.code.code, d.span.line, d.span.col) == ("MPC005", line, col)
    assert says in d.message and hint in (d.hint or "") and "tag:yaml.org" not in d.message
