"""Output surface: no JSON mpc writes holds NaN or infinity (not JSON): traces, `--format json`,
campaign records (which a resumed campaign reads back) and summaries."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from mpc.experiment.campaign import read_results, run_campaign
from mpc.fileio import finite, json_text
from mpc.sim.execution import trace as traces


def _strict(text: str) -> Any:
    def refuse(name: str) -> Any:
        raise AssertionError(f"{name} in JSON output")

    return json.loads(text, parse_constant=refuse)


def test_non_finite_numbers_become_null_at_any_depth() -> None:
    data = {"a": [1.0, math.nan, {"b": math.inf, "c": -math.inf}], "d": (np.float32("nan"), 2),
            "e": np.array([1.0, np.inf]), "f": np.int64(3), "g": "NaN"}
    assert finite(data) == {"a": [1.0, None, {"b": None, "c": None}], "d": [None, 2],
                            "e": [1.0, None], "f": 3, "g": "NaN"}
    assert _strict(json_text(data)) == finite(data)


def test_a_trace_with_a_blown_up_pose_is_still_json() -> None:
    trace = {"objects": {"box": {"final": {"position": [math.nan, 0.0, math.inf]}}}}
    assert _strict(traces.dumps(trace))["objects"]["box"]["final"]["position"] == [None, 0.0, None]


def _nan_trial(trial: dict[str, Any]) -> dict[str, Any]:
    return {"lift": math.nan if trial["index"] == 0 else 0.1, "pose": np.array([np.inf, 1.0])}


def test_a_campaign_result_with_nan_is_written_as_null_and_resumes(tmp_path: Path) -> None:
    trials = [{"experiment": "x", "condition": "c", "object": "o", "index": i} for i in range(2)]
    first = run_campaign(tmp_path, trials, _nan_trial, backend="inline")
    lines = (tmp_path / "results.jsonl").read_text(encoding="utf-8").splitlines()
    assert len(lines) == 2 and all(_strict(line) for line in lines)
    assert first[0]["result"] == {"lift": None, "pose": [None, 1.0]}  # what was kept = what was written
    again = run_campaign(tmp_path, trials, _nan_trial, backend="inline")  # resume: nothing to run
    assert again == first
    assert read_results(tmp_path)["x/c/o/0"]["result"]["lift"] is None


def test_campaign_meta_with_nan_is_written_as_null(tmp_path: Path) -> None:
    trials = [{"experiment": "x", "condition": "c", "object": "o", "index": 0}]
    run_campaign(tmp_path, trials, _nan_trial, backend="inline", meta={"scale": math.nan})
    assert _strict((tmp_path / "campaign.json").read_text(encoding="utf-8"))["scale"] is None


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_cli_json_results_never_print_nan(value: float, capsys: pytest.CaptureFixture[str]) -> None:
    from mpc.cli import Reporter

    Reporter("json", "result").result({"x": value}, "text")
    assert _strict(capsys.readouterr().out) == {"x": None}


def test_a_file_name_that_is_not_utf8_gives_valid_json_sarif_and_bundles(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """A task named with bytes that are not UTF-8 (b"bad\\xff.xml", which Python hands over as
    the lone surrogate U+DCFF): `validate --format sarif` run beside it was MPC999 ("surrogates
    not allowed"), `compile` was MPC999 while hashing the bundle, and `--format json` printed
    "bad\\udcff.xml", a lone surrogate mpc's own reader refuses (MPC002). The name is written
    bad%FF.xml now, and each output is valid UTF-8 JSON."""
    import os

    import jsonschema

    from mpc import bundle as bundles
    from mpc.cli import main
    from tests.test_formatters import SCHEMA

    name = os.fsdecode(b"bad\xff.xml")
    root = Path(__file__).resolve().parents[2]
    (tmp_path / name).write_bytes((root / "tasks" / "pick_and_place.xml").read_bytes()
                                  .replace(b'type="grasp"', b'type="grab"', 1))
    monkeypatch.chdir(tmp_path)
    for fmt in ("json", "sarif"):
        assert main(["validate", name, "--format", fmt]) == 1
        out = capsys.readouterr().out
        out.encode("utf-8")  # no lone surrogate
        data = json.loads(out)
        assert "MPC999" not in out.replace('"id": "MPC999"', "")
        if fmt == "json":
            assert data[0]["file"] == "bad%FF.xml" and data[0]["code"] == "MPC101"
        else:
            jsonschema.validate(data, SCHEMA)
            loc = data["runs"][0]["results"][0]["locations"][0]["physicalLocation"]
            assert loc["artifactLocation"]["uri"] == "bad%FF.xml"
    (tmp_path / name).write_bytes((root / "tasks" / "pick_and_place.xml").read_bytes())
    code = main(["compile", name, "--target", "melfa", "-o", "b.json"])
    printed = capsys.readouterr()
    assert code == 0, printed
    bundle = bundles.read(tmp_path / "b.json")
    assert bundle["source"]["file"] == "bad%FF.xml"
