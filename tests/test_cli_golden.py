"""Golden command lines: each tests/golden/cli/NAME.cmd beside its expected exit code and output.

A case file holds comment lines (`# ...`), set-up lines and one `mpc ARGS...` line:
`env NAME=VALUE`, `unset NAME`, `big FILE BYTES` (a file of one line of BYTES 'x' characters).
The case runs through `mpc.cli.main` (so exit codes and usage errors are as a user gets them) in a
scratch copy of the folder; the working directory shown in SARIF reads `<cwd>`. `pytest
--update-golden` rewrites NAME.cmd.expected; a missing one fails.

`test_every_code_is_produced` reads every golden expected output (validate, bundles, cli): each code
in mpc.diagnostics.CODES must appear in at least one, so the table lists no code mpc never emits.
"""

from __future__ import annotations

import contextlib
import io
import re
import shlex
import shutil
from pathlib import Path

import pytest

from mpc.cli import main
from mpc.diagnostics import CODES

GOLDEN = Path(__file__).parent / "golden"
CLI = GOLDEN / "cli"
CASES = sorted(CLI.glob("*.cmd"))
# a code as emitted: error[MPC101] (text), "code": "MPC101" (JSON), "ruleId": "MPC101" (SARIF
# results; the rules list of every SARIF log names all codes and does not count)
EMITTED = re.compile(r'(?:\[|"code": "|"ruleId": ")(MPC\d{3})\b')


def run_case(case: Path, scratch: Path, monkeypatch: pytest.MonkeyPatch) -> str:
    shutil.copytree(CLI, scratch, dirs_exist_ok=True, ignore=shutil.ignore_patterns("*.cmd", "*.expected"))
    monkeypatch.chdir(scratch)
    argv: list[str] = []
    for line in case.read_text(encoding="utf-8").splitlines():
        words = shlex.split(line, comments=True)
        if not words:
            continue
        if words[0] == "env":
            name, _, value = words[1].partition("=")
            monkeypatch.setenv(name, value)
        elif words[0] == "unset":
            monkeypatch.delenv(words[1], raising=False)
        elif words[0] == "big":
            (scratch / words[1]).write_bytes(b"x" * int(words[2]))
        elif words[0] == "mpc":
            argv = words[1:]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    text = f"exit {code}\n--- stdout\n{out.getvalue()}--- stderr\n{err.getvalue()}"
    cwd = str(scratch.resolve())
    return text.replace(Path(cwd).as_uri(), "file://<cwd>").replace(cwd, "<cwd>")


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_golden_command(case: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                        update_golden: bool) -> None:
    text = run_case(case, tmp_path / "work", monkeypatch)
    assert "Traceback" not in text and "internal error" not in text
    expected = case.with_name(case.name + ".expected")
    if update_golden:
        expected.write_text(text, encoding="utf-8")
    assert expected.exists(), f"{expected.name} is missing: run pytest --update-golden and review it"
    assert text == expected.read_text(encoding="utf-8")


def test_every_code_is_produced() -> None:
    produced: set[str] = set()
    for path in GOLDEN.rglob("*"):
        if path.name.endswith((".expected", ".diagnostics")):
            produced |= set(EMITTED.findall(path.read_text(encoding="utf-8")))
    # MPC999 is a bug in mpc, which no input may produce: tests/test_formatters.py provokes it
    missing = sorted(set(CODES) - produced - {"MPC999"})
    assert not missing, f"codes no golden input produces: {', '.join(missing)}"
