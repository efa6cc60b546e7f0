"""The experiment campaign engine: resume, determinism across workers, the results.jsonl format."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from mpc.experiment import campaign
from mpc.experiment.campaign import CampaignError, key_of, read_results, run_campaign, trial_seed
from mpc.experiment.plots import bar_chart, mean_std_chart
from mpc.fileio import write_atomic

STOP_FILE = "stop-after"


def fake_trial(trial: dict[str, Any]) -> dict[str, Any]:
    """Cheap and seeded: a few random numbers from the trial's seed only."""
    rng = np.random.default_rng(trial["seed"])
    return {"value": float(rng.random()), "success": bool(rng.random() < 0.5)}


def failing_trial(trial: dict[str, Any]) -> dict[str, Any]:
    if trial["index"] == 1:
        raise ValueError("boom")
    return fake_trial(trial)


class Interrupt(Exception):
    pass


def trials(n: int = 6) -> list[dict[str, Any]]:
    return [{"experiment": "fake", "condition": c, "object": "obj", "index": i}
            for c in ("a", "b") for i in range(n // 2)]


def results(records: list[dict[str, Any]]) -> dict[str, Any]:
    return {r["key"]: r["result"] for r in records}


def test_keys_and_seeds_come_from_the_trial_not_the_order() -> None:
    t = trials()[0]
    assert key_of(t) == "fake/a/obj/0"
    assert trial_seed(0, "fake/a/obj/0") == trial_seed(0, "fake/a/obj/0")
    assert trial_seed(0, "fake/a/obj/0") != trial_seed(1, "fake/a/obj/0")
    assert trial_seed(0, "fake/a/obj/0") != trial_seed(0, "fake/a/obj/1")
    with pytest.raises(ValueError, match="two trials"):
        run_campaign(Path("unused"), [t, t], fake_trial, backend="inline")


def test_results_jsonl_format_and_progress(tmp_path: Path) -> None:
    calls: list[tuple[int, int, float | None]] = []
    records = run_campaign(tmp_path, trials(), fake_trial, seed=3, backend="inline",
                           progress=lambda d, t, e: calls.append((d, t, e)))
    assert [r["key"] for r in records] == [key_of(t) for t in trials()]
    lines = (tmp_path / "results.jsonl").read_text().splitlines()
    assert len(lines) == 6
    for line in lines:
        rec = json.loads(line)
        assert set(rec) == {"key", "trial", "result", "wall"}
        assert rec["trial"]["seed"] == trial_seed(3, rec["key"])
        assert set(rec["result"]) == {"value", "success"}
    assert [c[:2] for c in calls] == [(k, 6) for k in range(7)]
    assert calls[0][2] is None and calls[-1][2] == 0.0
    meta = json.loads((tmp_path / "campaign.json").read_text())
    assert meta == {"experiment": "fake", "seed": 3}


def test_same_seed_same_results_for_any_worker_count(tmp_path: Path) -> None:
    inline = run_campaign(tmp_path / "inline", trials(), fake_trial, seed=5, backend="inline")
    one = run_campaign(tmp_path / "one", trials(), fake_trial, seed=5, workers=1)
    two = run_campaign(tmp_path / "two", trials(), fake_trial, seed=5, workers=2)
    assert results(inline) == results(one) == results(two)
    other = run_campaign(tmp_path / "other", trials(), fake_trial, seed=6, backend="inline")
    assert results(other) != results(inline)


def test_resume_after_interruption_runs_only_the_missing_trials(tmp_path: Path,
                                                                monkeypatch: Any) -> None:
    real = campaign.execute
    seen: list[str] = []

    def interrupting(fn: Any, trial: dict[str, Any]) -> dict[str, Any]:
        if len(seen) == 4:
            raise Interrupt  # the campaign dies after four trials (Ctrl-C, a killed job)
        seen.append(trial["key"])
        return real(fn, trial)

    monkeypatch.setattr(campaign, "execute", interrupting)
    with pytest.raises(Interrupt):
        run_campaign(tmp_path, trials(), fake_trial, seed=1, backend="inline")
    assert len(read_results(tmp_path)) == 4
    with (tmp_path / "results.jsonl").open("a") as f:
        f.write('{"key": "fake/b/obj/2", "trial"')  # torn by a crash mid-write
    monkeypatch.setattr(campaign, "execute", real)
    ran: list[str] = []
    monkeypatch.setattr(campaign, "execute", lambda fn, t: ran.append(t["key"]) or real(fn, t))
    records = run_campaign(tmp_path, trials(), fake_trial, seed=1, backend="inline")
    assert sorted(ran) == sorted({key_of(t) for t in trials()} - set(seen))
    fresh = run_campaign(tmp_path / "fresh", trials(), fake_trial, seed=1, backend="inline")
    assert results(records) == results(fresh)
    lines = (tmp_path / "results.jsonl").read_text().splitlines()
    assert len(lines) == 6 and all(json.loads(x) for x in lines)   # the torn line is gone


def test_errors_are_recorded_and_retried_on_resume(tmp_path: Path) -> None:
    records = run_campaign(tmp_path, trials(), failing_trial, backend="inline")
    errors = [r for r in records if "error" in r["result"]]
    assert len(errors) == 2 and "ValueError: boom" in errors[0]["result"]["error"]
    records = run_campaign(tmp_path, trials(), fake_trial, backend="inline")
    assert not any("error" in r["result"] for r in records)


def test_another_campaign_in_the_same_out_is_refused(tmp_path: Path) -> None:
    run_campaign(tmp_path, trials(), fake_trial, seed=1, backend="inline")
    with pytest.raises(CampaignError, match="seed=1"):
        run_campaign(tmp_path, trials(), fake_trial, seed=2, backend="inline")
    with pytest.raises(ValueError, match="unknown backend"):
        run_campaign(tmp_path, trials(), fake_trial, seed=1, backend="dask")


def test_a_campaign_resumed_with_another_attempt_cap_is_refused(tmp_path: Path) -> None:
    run_campaign(tmp_path, trials(), fake_trial, seed=1, backend="inline", meta={"attempt_cap": 50})
    run_campaign(tmp_path, trials(), fake_trial, seed=1, backend="inline", meta={"attempt_cap": 50})
    with pytest.raises(CampaignError, match="attempt_cap=50, not 200"):
        run_campaign(tmp_path, trials(), fake_trial, seed=1, backend="inline",
                     meta={"attempt_cap": 200})
    # a campaign file from before the cap was recorded resumes under the cap asked for
    meta = tmp_path / campaign.META
    meta.write_text(json.dumps({"experiment": "fake", "seed": 1}), encoding="utf-8")
    run_campaign(tmp_path, trials(), fake_trial, seed=1, backend="inline", meta={"attempt_cap": 50})


def test_attempt_cap_is_an_empty_box_option(capsys: pytest.CaptureFixture[str]) -> None:
    from mpc.cli import main

    assert main(["experiment", "grasp", "--attempt-cap", "5", "--out", "/nonexistent/x"]) == 2
    assert "--attempt-cap applies to empty-box only" in capsys.readouterr().err
    assert main(["experiment", "empty-box", "--attempt-cap", "0"]) == 2


def test_atomic_write_leaves_no_temporary_files(tmp_path: Path) -> None:
    write_atomic(tmp_path / "summary.json", "{}\n")
    write_atomic(tmp_path / "summary.json", '{"a": 1}\n')
    assert os.listdir(tmp_path) == ["summary.json"]
    assert json.loads((tmp_path / "summary.json").read_text()) == {"a": 1}


def test_plots_are_pngs() -> None:
    png = bar_chart([("box", [0.5, 1.0]), ("duck", [0.0, 0.7])], ["naive", "robust"], "t", "y")
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    png = mean_std_chart([5, 4, 3, 2, 1], [("vision", [1, 1, 2, 1, 1], [0, 0.5, 1, 0, 0]),
                                           ("blind", [3, 4, float("nan"), 2, 9], [1] * 5)],
                         "t", "objects left", "attempts")
    assert png[:8] == b"\x89PNG\r\n\x1a\n"





def test_ray_backend_matches_the_process_pool(tmp_path: Path) -> None:
    ray = pytest.importorskip("ray")
    # Ray's workers import the trial function by module name: let them find this test file
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             runtime_env={"env_vars": {"PYTHONPATH": str(Path(__file__).parent)}})
    try:
        got = run_campaign(tmp_path / "ray", trials(4), fake_trial, seed=2, backend="ray",
                           workers=2)
    finally:
        ray.shutdown()
    want = run_campaign(tmp_path / "inline", trials(4), fake_trial, seed=2, backend="inline")
    assert results(got) == results(want)
