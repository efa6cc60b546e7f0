"""Benchmark: where a grasp trial's physics goes, per phase, in this tree and in another.

    .venv/bin/python bench/phases.py [--baseline TREE] [--trials-per-condition N]
                                     [--objects box,cylinder] [--repeat R]

Runs the campaign's trials (bench/campaign.py's 16 by default: nominal and +-5 cm, naive and
robust, box and cylinder, campaign seed 0) in one process per tree and round, interleaved, and
times every `stepSimulation` (pybullet's, wrapped before the world exists, so any tree's World
calls the timer). A step belongs to the trial's phase: `settle` (the object dropped 2 mm onto
the table), `open` (the hand opening, 0.3 s), `grasp` (the grasp controller), `lift` (the
guarded 15 cm lift) and `hold` (the 1 s wait). After each step (outside the timer) it counts
the contact points by pair (hand-object, object-table, hand-table) and the solver rows they
make, from pybullet's dynamics info and Bullet's rules (btManifoldResult combines rolling and
spinning friction as r_a mu_b + r_b mu_a; the multibody solver adds one normal row and two
friction rows a point, one spinning row when the combined spinning friction is > 0 and two
rolling rows when the combined rolling friction is > 0). Prints, per tree and phase: steps a
trial, CPU us a step (median over rounds), contact points and rows a step, and the CPU of the
trials outside the steps.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve()
PHASES = ("settle", "open", "grasp", "lift", "hold")


def profile(per_condition: int, objects: list[str]) -> dict[str, Any]:
    """Run the trials in this process with the timers; totals per phase."""
    import pybullet as pb

    from mpc.experiment import grasp
    from mpc.experiment.campaign import _prepare

    phase = ["setup"]
    tot: dict[str, dict[str, float]] = {}
    real_step = pb.stepSimulation
    friction: dict[tuple[int, int, int], tuple[float, float, float]] = {}
    counting = [0.0]  # CPU of the counting itself, taken off the trials' total

    def coeffs(cid: int, body: int, link: int) -> tuple[float, float, float]:
        key = (cid, body, link)
        if key not in friction:
            info = pb.getDynamicsInfo(body, link, physicsClientId=cid)
            friction[key] = (info[1], info[6], info[7])  # lateral, rolling, spinning
        return friction[key]

    def step(*a: Any, physicsClientId: int = 0, **k: Any) -> Any:
        t0 = time.process_time()
        out = real_step(*a, physicsClientId=physicsClientId, **k)
        dt = time.process_time() - t0
        row = tot.setdefault(phase[0], dict.fromkeys(
            ("steps", "cpu", "hand", "table", "other", "rows", "rolling_rows"), 0.0))
        row["steps"] += 1
        row["cpu"] += dt
        t1 = time.process_time()
        n = pb.getNumBodies(physicsClientId=physicsClientId)
        robot = max(range(n), key=lambda b: pb.getNumJoints(b, physicsClientId=physicsClientId))
        robot = robot if pb.getNumJoints(robot, physicsClientId=physicsClientId) else -1
        for p in pb.getContactPoints(physicsClientId=physicsClientId):
            a_, b_ = p[1], p[2]
            bodies = {a_, b_}
            kind = ("hand" if robot in bodies and 1 in bodies else
                    "table" if bodies == {0, 1} else "other")
            row[kind] += 1
            fa, fb = coeffs(physicsClientId, a_, p[3]), coeffs(physicsClientId, b_, p[4])
            spin = fa[2] * fb[0] + fb[2] * fa[0]
            roll = fa[1] * fb[0] + fb[1] * fa[0]
            extra = (spin > 0) + 2 * (roll > 0)
            row["rows"] += 3 + extra
            row["rolling_rows"] += extra
        counting[0] += time.process_time() - t1
        return out

    pb.stepSimulation = step
    _tag_phases(grasp, phase)
    try:
        todo = grasp.trials(per_condition, objects, readings=("nominal", "perturbed"))
    except TypeError:  # a tree from before the readings
        todo = grasp.trials(per_condition, objects)
    todo = _prepare(todo, 0)
    cpu0, ok = time.process_time(), 0
    for trial in todo:
        phase[0] = "setup"
        res = grasp.grasp_trial(trial)
        ok += bool(res.get("success"))
    cpu = time.process_time() - cpu0 - counting[0]
    return {"trials": len(todo), "cpu": cpu, "successes": ok, "phases": tot}


def _tag_phases(grasp: Any, phase: list[str]) -> None:
    """Wrap the trial's settle, idle and drive so that `phase[0]` names the running phase."""
    real_idle, real_drive, real_settle = grasp.idle, grasp.drive, grasp.settle

    def idle(world: Any, seconds: float) -> None:
        if phase[0] != "settle":
            phase[0] = "open" if phase[0] == "setup" else "hold"
        real_idle(world, seconds)

    def drive(world: Any, robot: Any, impl: str, *a: Any, **k: Any) -> str:
        phase[0] = "lift" if impl == "transport" else "grasp"
        return real_drive(world, robot, impl, *a, **k)

    def settle(*a: Any, **k: Any) -> None:
        phase[0] = "settle"
        real_settle(*a, **k)
        phase[0] = "setup"

    grasp.idle, grasp.drive, grasp.settle = idle, drive, settle


def run_in(tree: Path, per_condition: int, objects: list[str]) -> dict[str, Any]:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    out = subprocess.run([sys.executable, str(HERE), "--one", "--trials-per-condition",
                          str(per_condition), "--objects", ",".join(objects)],
                         env=env, cwd=tree, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def report(name: str, runs: list[dict[str, Any]]) -> list[str]:
    n = runs[0]["trials"]
    lines = [f"{name}: {n} trials, {runs[0]['successes']} successes, CPU a trial "
             f"{statistics.median(r['cpu'] for r in runs) / n:.3f} s (median of {len(runs)})",
             "| phase | steps a trial | CPU us a step | hand-object points | object-table points "
             "| other points | solver rows a step | of them rolling/spinning | CPU ms a trial |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    steps_cpu = []
    for ph in PHASES:
        rows = [r["phases"].get(ph) for r in runs]
        if not rows[0]:
            continue
        s = rows[0]["steps"]
        us = statistics.median(1e6 * r["cpu"] / r["steps"] for r in rows)
        steps_cpu.append(statistics.median(r["cpu"] for r in rows))
        lines.append(f"| {ph} | {s / n:.0f} | {us:.0f} | {rows[0]['hand'] / s:.1f} | "
                     f"{rows[0]['table'] / s:.1f} | {rows[0]['other'] / s:.1f} | "
                     f"{rows[0]['rows'] / s:.1f} | {rows[0]['rolling_rows'] / s:.1f} | "
                     f"{1e3 * steps_cpu[-1] / n:.0f} |")
    total = statistics.median(r["cpu"] for r in runs)
    lines.append(f"| outside the steps | | | | | | | | {1e3 * (total - sum(steps_cpu)) / n:.0f} |")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path)
    ap.add_argument("--trials-per-condition", type=int, default=2)
    ap.add_argument("--objects", default="box,cylinder")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--one", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    objects = args.objects.split(",")
    if args.one:
        print(json.dumps(profile(args.trials_per_condition, objects)))
        return
    trees = [("after", HERE.parent.parent)]
    if args.baseline is not None:
        trees.insert(0, ("before", args.baseline.resolve()))
    runs: dict[str, list[dict[str, Any]]] = {name: [] for name, _ in trees}
    for _ in range(args.repeat):
        for name, tree in trees:
            runs[name].append(run_in(tree, args.trials_per_condition, objects))
    for name, _ in trees:
        print("\n".join([*report(name, runs[name]), ""]))


if __name__ == "__main__":
    main()
