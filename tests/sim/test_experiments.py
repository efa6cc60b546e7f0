"""Sec. 5 experiments in miniature: one real grasp trial per controller, a tiny campaign."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from mpc.experiment.campaign import trial_seed
from mpc.experiment.grasp import (
    CONTROLLERS,
    STANDOFF,
    grasp_trial,
    perturbation,
    pregrasp,
    run_grasp,
)


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_one_nominal_grasp_trial_lifts_the_box(controller: str) -> None:
    trial = {"experiment": "grasp", "condition": f"{controller}-nominal", "object": "box",
             "index": 0, "controller": controller, "seed": trial_seed(0, "t")}
    result = grasp_trial(trial)
    assert result["success"], result
    assert result["grasp"] == "success" and result["lift"] == "success"
    assert result["dz"] >= 0.05 and result["error_position"] == [0.0, 0.0, 0.0]
    assert grasp_trial(trial) == result                       # seeded: the same trial again


def test_perturbation_is_bounded_and_tilts_the_top_grasp() -> None:
    rng = np.random.default_rng(1)
    for _ in range(50):
        d_pos, d_rpy = perturbation(rng, True)
        assert np.all(np.abs(d_pos) <= 0.05) and np.all(np.abs(d_rpy) <= 15.0)
    pos, quat = pregrasp(np.array([0.2, 0.6, 0.05]), 0.10, np.zeros(3), np.array([0, 0, 0.0]))
    assert pos == pytest.approx([0.2, 0.6, 0.10 + STANDOFF]) and quat == pytest.approx([1, 0, 0, 0])
    assert perturbation(rng, False)[0].tolist() == [0.0, 0.0, 0.0]


def test_a_tiny_grasp_campaign_writes_summary_and_plots(tmp_path: Path) -> None:
    def fake(trial: dict) -> dict:  # the campaign wiring only (inline: no pickling needed)
        return {"success": trial["controller"] == "robust" or trial["index"] == 0}

    summary = run_grasp(tmp_path, trials_per_condition=2, objects=["box", "duck"],
                        backend="inline", trial_fn=fake)
    assert summary["naive"] == {"nominal": 0.5, "perturbed": 0.5}
    assert summary["robust"] == {"nominal": 1.0, "perturbed": 1.0}
    assert summary["per_object"]["duck"]["naive"]["nominal"] == {"success": 1, "trials": 2}
    assert summary["paper"]["robust+error"] == 0.59
    assert json.loads((tmp_path / "summary.json").read_text()) == summary
    for cond in ("nominal", "perturbed"):
        assert (tmp_path / f"grasp_{cond}.png").read_bytes()[:4] == b"\x89PNG"


# -- Sec. 5.2: emptying a box ---------------------------------------------------------------
def test_empty_box_attempts_compile_for_uji_and_vision_sees_every_object() -> None:
    from mpc.experiment import empty_box as eb

    pick = eb.compile_data(eb.pick_asm([0.2, 0.5, 0.35], 0.2, 0.6, eb.DROP))
    assert [s["implementation"] for s in pick["fsm"]["states"]][:6] == [
        "transport", "transport", "robust_grasp", "transport", "transport", "release"]
    probe = eb.compile_data(eb.probe_asm([0.2, 0.5, 0.35], 0.2, 0.6))
    assert probe["fsm"]["states"][2]["implementation"] == "place"
    rig = eb.Rig(np.random.default_rng(1), 1)
    try:
        assert sorted(rig.remaining()) == sorted(eb.CONTENTS)
        clusters = eb.Vision(np.random.default_rng(1)).clusters(rig)
        assert 3 <= len(clusters) <= 5             # touching objects may merge into one
        centroids = np.array([c.mean(axis=0)[:2] for c in clusters])
        truth = np.array([rig.world.object_pose(n)[0][:2] for n in rig.world.objects])
        nearest = np.linalg.norm(centroids[:, None] - truth[None], axis=-1).min(axis=1)
        assert nearest.max() < 0.04                  # no cluster from the walls
        # the BH8-282 open lies flat: its lowest part, the bent fingertips' backs, is about
        # 5 cm behind the tool point (0.095 + 0.05 sin 42 deg + the link's edge, vs 0.185)
        assert rig.tip_below_tool == pytest.approx(-0.048, abs=0.005)
    finally:
        rig.world.close()


def test_one_vision_attempt_runs_the_compiled_fsm_in_the_box() -> None:
    from mpc.experiment.empty_box import empty_box_trial

    result = empty_box_trial({"condition": "vision", "seed": 1, "attempt_cap": 1})
    assert result["total_attempts"] == 1 and result["attempts"]["5"] == 1
    (attempt,) = result["log"]
    # a terminal state, or the state whose controller failed (the runner ends a run whose failed
    # controller fires no transition; the BH8-282's grasp in the box can fail)
    assert attempt["final_state"] in ("success_end", "fail_end") or \
        attempt["reason"].startswith(f"controller 'robust_grasp' failed in state "
                                     f"'{attempt['final_state']}'"), attempt
    assert result["ended"] == "attempt cap" and result["left"] == 5 - len(attempt["removed"])


def test_empty_box_summary_means_and_stds_per_objects_left() -> None:
    from mpc.experiment.empty_box import summarize

    def rec(attempts: list[int], left: int) -> dict:
        return {"trial": {"condition": "random"}, "result": {
            "attempts": {str(k): a for k, a in zip(range(5, 0, -1), attempts, strict=True)},
            "left": left, "emptied": left == 0, "total_attempts": sum(attempts),
            "ended": "empty" if left == 0 else "attempt cap"}}

    s = summarize([rec([1, 2, 3, 4, 5], 0), rec([3, 2, 1, 6, 0], 2)])["random"]
    per = s["attempts_per_objects_left"]
    assert per["5"] == {"mean": 2.0, "std": 1.0, "runs": 2}
    assert per["1"] == {"mean": 5.0, "std": 0.0, "runs": 1}   # the second run never got there
    assert s["emptied"] == 1 and s["ended"] == {"attempt cap": 1, "empty": 1}
    assert summarize([rec([1, 2, 3, 4, 0], 1)])["random"]["attempts_per_objects_left"]["1"] == {
        "mean": None, "std": None, "runs": 0}          # no attempt made with one left


# -- Sec. 5.3: cross-embodiment ---------------------------------------------------------------
def test_push_then_pick_and_place_continue_one_world_on_panda() -> None:
    from mpc.experiment.cross import cross_trial, markdown, summarize

    result = cross_trial({"object": "panda", "condition": "same-world", "seed": 0})
    push, pnp = result["steps"]
    assert push["outcome"] == "success" and push["blocker_moved"] > 0.1
    assert pnp["outcome"] == "success" and pnp["target_moved"] > 0.15
    first, second = result["traces"]
    assert second["scene"] == "continued from the previous step"
    assert second["objects"]["blocker"]["initial"] == first["objects"]["blocker"]["final"]
    assert first["format"] == "mpc-trace" and second["visited"][-1] == "success_end"
    table = markdown(summarize([{"trial": {"object": "panda", "condition": "same-world"},
                                 "result": result}]))
    assert "| panda | 1/1 success (success_end), blocker moved 0.1" in table
    assert "| 1/1 success (success_end), target moved 0.2" in table


def test_robust_grasp_stops_aligning_on_the_support() -> None:
    """A tilted approach whose fingertips land on the table reads an off-centre torque that flips
    side as soon as a correction starts; the alignment gives up after max_reversals and closes
    instead of sliding to and fro until the time cap (trial seed from a campaign run that used
    to time out)."""
    from mpc.experiment.grasp import grasp_trial

    trial = {"condition": "robust-perturbed", "controller": "robust", "experiment": "grasp",
             "index": 0, "key": "grasp/robust-perturbed/box/0", "object": "box", "seed": 972158484}
    result = grasp_trial(trial)
    assert result["grasp"] != "timeout", result
    assert "the support, not the object" in result["note"] or result["grasp"] == "success", result
