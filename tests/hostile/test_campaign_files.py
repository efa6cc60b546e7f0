"""Input surface: OUT/results.jsonl of a campaign. A record of another shape, or one filed under
one trial's key but made for another trial, is a diagnostic at its line (MPC952), never an
internal error and never counted under the wrong condition."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from mpc.diagnostics import DiagnosticError
from mpc.experiment.campaign import run_campaign

TRIALS = [{"experiment": "x", "condition": "c", "object": "o", "index": i, "offset": (0.1, 0.2)}
          for i in range(2)]


def _fn(trial: dict[str, Any]) -> dict[str, Any]:
    return {"ok": True, "index": trial["index"]}


def _resume_with(out: Path, line: Any) -> DiagnosticError:
    run_campaign(out, TRIALS, _fn, backend="inline")
    good = (out / "results.jsonl").read_text(encoding="utf-8").splitlines()
    text = line if isinstance(line, str) else json.dumps(line(json.loads(good[0])))
    (out / "results.jsonl").write_text("\n".join([good[1], text]) + "\n", encoding="utf-8")
    with pytest.raises(DiagnosticError) as info:
        run_campaign(out, TRIALS, _fn, backend="inline")
    return info.value


@pytest.mark.parametrize(("line", "says"), [
    (lambda r: {**r, "key": ["x"]}, "a record is an object"),
    (lambda r: {**r, "key": {"a": 1}}, "a record is an object"),
    (lambda r: {**r, "result": None}, "needs a trial and a result that are objects"),
    (lambda r: {**r, "result": 5}, "needs a trial and a result that are objects"),
    (lambda r: {**r, "trial": "x"}, "needs a trial and a result that are objects"),
    ("[1, 2, 3]", "a record is an object"),
    (lambda r: {**r, "key": "x/c/o/1"}, "the record 'x/c/o/1' holds the trial 'x/c/o/0'"),
    (lambda r: {**r, "trial": {**r["trial"], "condition": "other"}},
     "the record 'x/c/o/0' was made for another trial (condition 'other', not 'c')"),
    (lambda r: {**r, "trial": {**r["trial"], "seed": 1}}, "made for another trial (seed 1"),
])
def test_a_bad_record_is_refused_at_its_line(tmp_path: Path, line: Any, says: str) -> None:
    err = _resume_with(tmp_path, line)
    (d,) = err.diagnostics
    assert d.code.code == "MPC952" and says in d.message, d.message
    assert (d.span.file, d.span.line) == (str(tmp_path / "results.jsonl"), 2)


def test_a_resumed_campaign_with_tuple_fields_counts_its_own_records(tmp_path: Path) -> None:
    first = run_campaign(tmp_path, TRIALS, _fn, backend="inline")
    again = run_campaign(tmp_path, TRIALS, lambda t: {"ran": "again"}, backend="inline")
    assert again == first and all(r["result"]["ok"] for r in again)
