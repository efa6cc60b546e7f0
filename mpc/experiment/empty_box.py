"""Experiment stage: Sec. 5.2, emptying a box with UJI by a pick-and-place loop (Figs. 14-17).

One run: a box (four static walls on the table) holding five objects at random poses (the rig:
`mpc.experiment.box_rig`); attempts until the box is empty or ATTEMPT_CAP attempts, each an ASM
compiled for uji and executed by the runner in one World that lives through the whole run. The
approach-vector strategies (`mpc.experiment.box_strategies`): random, blind exploration and
vision as the paper's, and beyond it vision_plus (the grasp roll from the cluster's principal
axis, objects against a wall slid free first) and random_plus (random, following up what a
missed pick's pads felt: a pick there, or a slide off the wall first); a slide counts as an
attempt.

Attempts are counted per number of objects still in the box (Fig. 17). The referee is the
simulator (the paper's human observer): an object is removed when it rests outside the box;
the strategies never see it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mpc.experiment.box_rig import (
    ATTEMPT_CAP,
    CONTENTS,
    DROP,
    DROP_STEP,
    EXPERIMENT,
    INNER,
    N_OBJECTS,
    STRATEGIES,
    Rig,
    compile_data,
    drop_asm,
    pick_asm,
    slide_asm,
)
from mpc.experiment.box_strategies import Action, reachable, strategy
from mpc.experiment.campaign import Progress, run_campaign
from mpc.experiment.plots import mean_std_chart
from mpc.fileio import json_text, write_atomic

__all__ = ["CONTENTS", "STRATEGIES", "Rig", "compile_data", "empty_box_trial", "run_empty_box",
           "summarize"]


# -- one run -------------------------------------------------------------------------------
def attempt(rig: Rig, action: Action, removed: int) -> dict[str, Any]:
    """Carry out one action (a pick, or a slide) from where the rig is; its trace."""
    if action.kind == "slide":
        assert action.target is not None
        return rig.execute(slide_asm(rig.here(), *action.point, action.top, action.target))
    point = reachable(action.point, action.size, action.yaw)
    return rig.execute(pick_asm(rig.here(), point[0], point[1], drop_point(removed), action.yaw,
                                action.size), feel=action.feel)


def drop_point(removed: int) -> tuple[float, float]:
    """Where the next object goes on the table outside the box: one point per object."""
    return DROP[0], DROP[1] + DROP_STEP * (removed % N_OBJECTS)


def let_go(rig: Rig, removed: int) -> dict[str, Any] | None:
    """Before a run ends because the strategy found nothing: if the hand's own sensors say it
    still holds something (a release that could not let go), carry it out and release it
    there; the trace, or None when the hand is empty."""
    if not rig.holding():
        return None
    return rig.execute(drop_asm(rig.here(), drop_point(removed)))


def entry(rig: Rig, action: Action, left: Sequence[str], now: Sequence[str],
          trace: Mapping[str, Any]) -> dict[str, Any]:
    """One line of a run's log: what was done, what it removed and what fell back in."""
    gone, back = sorted(set(left) - set(now)), sorted(set(now) - set(left))
    return {"action": action.kind, "point": [round(v, 4) for v in action.point],
            "yaw": round(action.yaw, 1), "left": len(left),
            "outcome": trace["outcome"], "final_state": trace["final_state"],
            "removed": gone, "back_in": back, "reason": trace["reason"][:120],
            "notes": trace["notes"], "tool": trace["tool"], **action.notes,
            "time": round(rig.world.time, 2)}


def left_at(rig: Rig, names: Sequence[str]) -> dict[str, dict[str, Any]]:
    """The referee's record of where the objects left in the box rest: position (task frame,
    m), orientation (roll, pitch, yaw, degrees), the top of the bounding box (m) and its gap to
    the nearest wall's inner face (m, negative: over the wall). The evaluation's, never a
    strategy's input."""
    (x0, y0), (x1, y1) = INNER
    c, out = rig.world.client, {}
    for n in names:
        pos, orn = rig.world.object_pose(n)
        lo, hi = c.getAABB(rig.world.objects[n])
        gap = min(lo[0] - x0, x1 - hi[0], lo[1] - y0, y1 - hi[1])
        out[n] = {"position": [round(float(v), 4) for v in pos],
                  "orientation": [round(float(np.degrees(a)), 1)
                                  for a in c.getEulerFromQuaternion(orn)],
                  "top": round(float(hi[2]), 4), "wall_gap": round(float(gap), 4)}
    return out


def empty_box_trial(trial: Mapping[str, Any]) -> dict[str, Any]:
    """Empty one box with one strategy; attempts per number of objects left, and the log."""
    seed = int(trial["seed"])
    rng = np.random.default_rng(seed)
    name = str(trial["condition"])
    cap = int(trial.get("attempt_cap", ATTEMPT_CAP))
    rig = Rig(rng, seed)
    try:
        choose: Any = strategy(name, rng)
        attempts = {str(k): 0 for k in range(N_OBJECTS, 0, -1)}
        log: list[dict[str, Any]] = []
        left, drops = rig.remaining(), 0
        while left and sum(attempts.values()) < cap:
            action = choose(rig)
            if action is None:
                trace = let_go(rig, N_OBJECTS - len(left)) if drops < N_OBJECTS else None
                if trace is not None:   # not an attempt: the end of the last one
                    drops += 1
                    now = rig.remaining()
                    log.append(entry(rig, Action("drop", tuple(DROP)), left, now, trace))
                    left = now
                    continue
                # the referee again, now the strategy's last look moved the arm away: an object
                # the hand still touched at the drop (counted as not resting) may rest outside
                left = rig.remaining()
                break
            attempts[str(len(left))] += 1
            trace = attempt(rig, action, N_OBJECTS - len(left))
            now = rig.remaining()
            gone = set(left) - set(now)
            log.append(entry(rig, action, left, now, trace))
            if gone and hasattr(choose, "picked"):
                choose.picked()
            elif not gone and hasattr(choose, "missed"):
                choose.missed(action)
            left = now
        total = sum(attempts.values())
        return {"strategy": name, "emptied": not left, "left": len(left),
                "left_at": left_at(rig, left),
                "attempts": attempts, "total_attempts": total,
                "probes": getattr(choose, "probes", 0), "slides": getattr(choose, "slides", 0),
                "log": log, "sim_time": round(rig.world.time, 2),
                "ended": "empty" if not left else (
                    "attempt cap" if total >= cap else "strategy found nothing")}
    finally:
        rig.world.close()


# -- the campaign --------------------------------------------------------------------------
def trials(runs: int = 10, strategies: Sequence[str] | None = None,
           attempt_cap: int = ATTEMPT_CAP) -> list[dict[str, Any]]:
    names = list(strategies or STRATEGIES)
    bad = [s for s in names if s not in STRATEGIES]
    if bad:
        raise ValueError(f"unknown strategy {bad[0]!r}; known: {', '.join(STRATEGIES)}")
    return [{"experiment": EXPERIMENT, "condition": s, "object": "box5", "index": i,
             "attempt_cap": attempt_cap} for s in names for i in range(runs)]


def summarize(records: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Per strategy: runs, emptied, and mean/std attempts per number of objects left (Fig. 17)."""
    out: dict[str, Any] = {}
    for s in STRATEGIES:
        res = [r["result"] for r in records if r["trial"]["condition"] == s
               and "error" not in r["result"]]
        if not res:
            continue
        per: dict[str, Any] = {}
        for k in range(N_OBJECTS, 0, -1):
            # runs that made attempts with k objects left (a run that stopped there gives a
            # lower bound)
            vals = [r["attempts"][str(k)] for r in res
                    if r["left"] < k or (r["left"] == k and r["attempts"][str(k)])]
            per[str(k)] = {"mean": round(float(np.mean(vals)), 3) if vals else None,
                           "std": round(float(np.std(vals)), 3) if vals else None,
                           "runs": len(vals)}
        out[s] = {"runs": len(res), "emptied": sum(bool(r["emptied"]) for r in res),
                  "attempts_per_objects_left": per,
                  "mean_total_attempts": round(float(np.mean([r["total_attempts"]
                                                               for r in res])), 3),
                  "ended": {e: sum(r["ended"] == e for r in res)
                            for e in sorted({r["ended"] for r in res})}}
    out["errors"] = sum("error" in r["result"] for r in records)
    out["paper"] = {"runs_per_strategy": 10, "emptied": "10/10 for every strategy",
                    "note": "Fig. 17: vision needs the fewest attempts; blind random's std "
                            "with one object left is 39.32"}
    return out


def write_outputs(out: Path, summary: Mapping[str, Any]) -> None:
    """OUT/summary.json and Fig. 17 (mean +- std attempts per objects left) as PNG."""
    write_atomic(out / "summary.json", json_text(summary, indent=2, sort_keys=True) + "\n")
    xs = list(range(N_OBJECTS, 0, -1))
    series = []
    for s in STRATEGIES:
        per = summary.get(s, {}).get("attempts_per_objects_left")
        if per:
            series.append((s, [_num(per[str(k)]["mean"]) for k in xs],
                           [_num(per[str(k)]["std"]) for k in xs]))
    png = mean_std_chart(xs, series, "Attempts to lift an object vs objects in the box "
                         "(cf. Fig. 17)", "objects remaining", "attempts")
    write_atomic(out / "empty_box_attempts.png", png)


def _num(v: float | None) -> float:
    return float("nan") if v is None else float(v)


def run_empty_box(
    out: Path,
    *,
    trials_per_condition: int = 10,
    seed: int = 0,
    workers: int | None = None,
    strategies: Sequence[str] | None = None,
    attempt_cap: int = ATTEMPT_CAP,
    progress: Progress | None = None,
    backend: str = "process",
    address: str | None = None,
) -> dict[str, Any]:
    """Run (or resume) the Sec. 5.2 campaign into OUT: `trials_per_condition` runs per
    strategy; returns the summary (also OUT/summary.json and OUT/empty_box_attempts.png)."""
    out = Path(out)
    records = run_campaign(out, trials(trials_per_condition, strategies, attempt_cap),
                           empty_box_trial, seed=seed, workers=workers, progress=progress,
                           backend=backend, address=address, meta={"attempt_cap": attempt_cap})
    summary = summarize(records)
    summary.update(seed=seed, runs_per_strategy=trials_per_condition, attempt_cap=attempt_cap)
    write_outputs(out, summary)
    return summary
