"""Experiment stage: Sec. 5.3, one pair of abstract files on several embodiments (Figs. 18-19).

tasks/push.xml (push the blocker aside) and then tasks/pick_and_place_fig18.xml (pick the
target, place it elsewhere), compiled from the same files for each robot and executed one
after the other in the SAME world:

- `same-world` (default): one World and one Robot; the runner's FSM loop
  (`mpc.sim.execution.runner.Execution`) executes the push bundle, then the pick-and-place bundle from the
  state the push left (objects where they ended, the robot where it stopped);
- `handoff`: `mpc.sim.execution.runner.run` twice through its public API: the push, then the
  pick-and-place in a new world whose objects stand where the push trace's `objects.final`
  poses say (the robot starts from home again).

Each step's trace (the runner's trace format) is written to OUT/traces/ROBOT_STEP.json.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mpc.asm.read import load
from mpc.diagnostics import DiagnosticError, Severity
from mpc.experiment.campaign import Progress, run_campaign
from mpc.fileio import check_output_dir, json_text, write_atomic
from mpc.lower import compile_asm, list_embodiments
from mpc.resources import data_dir
from mpc.sim.execution.runner import Execution, hardware_failure, run
from mpc.sim.execution.trace import build as build_trace
from mpc.sim.execution.trace import object_motion, pose_data
from mpc.sim.execution.trace import write as write_trace
from mpc.sim.robot.robot import Robot
from mpc.sim.world import scene as scenes
from mpc.sim.world.world import World, pb

__all__ = ["MODES", "STEPS", "cross_robots", "cross_trial", "run_cross_embodiment", "summarize"]

EXPERIMENT = "cross-embodiment"
STEPS = (("push", "push.xml"), ("pick_and_place", "pick_and_place_fig18.xml"))
MODES = ("same-world", "handoff")
MAX_TIME = 120.0  # s of simulated time per step


def cross_robots() -> tuple[str, ...]:
    """The embodiments (shipped and the user's) for which both steps compile."""
    out = []
    for name in list_embodiments():
        try:
            bundles(name)
        except ValueError:
            continue
        out.append(name)
    return tuple(out)


def bundles(robot: str) -> list[tuple[str, dict[str, Any]]]:
    """The two steps' bundles for `robot`, compiled from the shipped abstract files."""
    out = []
    for step, file in STEPS:
        asm, diags = load(data_dir("tasks") / file)
        if asm is None:
            raise DiagnosticError(diags)
        bundle, diags = compile_asm(asm, robot)
        if bundle is None:
            raise DiagnosticError([d for d in diags if d.level is Severity.ERROR] or diags)
        out.append((step, bundle))
    return out


def _poses(world: World) -> dict[str, dict[str, list[float]]]:
    return {n: pose_data(world.object_pose(n)) for n in [*world.objects, *world.obstacles]}


def same_world(robot: str, seed: int) -> list[dict[str, Any]]:
    """Both steps in one World and one Robot; the second starts where the first stopped."""
    steps = bundles(robot)
    scene, _ = scenes.resolve(steps[0][1]["asm"], None)
    desc = steps[0][1]["embodiment"]["description"]
    hardware = hardware_failure(desc)
    traces = []
    with World(scenes.environment(scene), seed=seed) as world:
        bot = Robot(world, desc, base_dir=data_dir("embodiments"))
        for k, (_, bundle) in enumerate(steps):
            initial = _poses(world)
            t0, wall0 = world.time, time.perf_counter()
            exe = Execution(world, bot, bundle["fsm"], max_time=t0 + MAX_TIME, injections=[],
                            hardware=hardware)
            exe.execute()
            where = "asm environment" if k == 0 else "continued from the previous step"
            final = _poses(world)
            motion = object_motion(initial, final, list(world.objects))
            traces.append(build_trace(bundle, exe, seed=seed, scene=where, noise={},
                                      max_time=MAX_TIME, objects=motion, sim_time=world.time,
                                      wall=time.perf_counter() - wall0,
                                      obstacles=object_motion(initial, final, list(world.obstacles))))
            if exe.outcome != "success":
                break
    return traces


def handoff(robot: str, seed: int) -> list[dict[str, Any]]:
    """`runner.run` twice; the second scene takes the first trace's final object poses."""
    steps = bundles(robot)
    first = run(steps[0][1], seed=seed, max_time=MAX_TIME)
    if first["outcome"] != "success":
        return [first]
    scene, _ = scenes.resolve(steps[1][1]["asm"], None)
    objects = []
    for spec in scene.get("objects", []):
        pose = first["objects"].get(spec["name"], {}).get("final")
        moved = dict(spec)
        if pose is not None:
            rpy = np.degrees(pb.getEulerFromQuaternion(pose["orientation"]))
            moved.update(position=pose["position"], orientation=rpy.tolist())
        objects.append(moved)
    scene = {**scene, "objects": objects}
    return [first, run(steps[1][1], seed=seed, scene=scene, max_time=MAX_TIME)]


def _moved(trace: Mapping[str, Any], name: str) -> float | None:
    obj = trace.get("objects", {}).get(name)
    if obj is None:
        return None
    a, b = (np.asarray(obj[k]["position"]) for k in ("initial", "final"))
    return round(float(np.linalg.norm(b[:2] - a[:2])), 4)


def cross_trial(trial: Mapping[str, Any]) -> dict[str, Any]:
    """Push, then pick and place, on one robot; a row per step and the traces."""
    robot, mode, seed = str(trial["object"]), str(trial["condition"]), int(trial["seed"])
    traces = (same_world if mode == "same-world" else handoff)(robot, seed)
    rows = []
    for (step, _), tr in zip(STEPS, traces, strict=False):
        rows.append({"step": step, "outcome": tr["outcome"], "final_state": tr["final_state"],
                     "reason": tr["reason"], "visited": tr["visited"],
                     "blocker_moved": _moved(tr, "blocker"), "target_moved": _moved(tr, "target"),
                     "sim_time": tr["sim_time_s"]})
    for step, _ in STEPS[len(traces):]:
        rows.append({"step": step, "outcome": "not run", "final_state": None,
                     "reason": "the previous step failed"})
    return {"robot": robot, "mode": mode, "steps": rows, "traces": traces,
            "success": all(r["outcome"] == "success" for r in rows)}


def trials(repeats: int = 1, robots: Sequence[str] | None = None,
           mode: str = "same-world") -> list[dict[str, Any]]:
    if mode not in MODES:
        raise ValueError(f"unknown mode {mode!r}; choose {' or '.join(MODES)}")
    return [{"experiment": EXPERIMENT, "condition": mode, "object": r, "index": i}
            for r in (robots or cross_robots()) for i in range(repeats)]


def summarize(records: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The table: per robot and step, the outcome (and counts when repeated)."""
    table: dict[str, dict[str, Any]] = {}
    for rec in records:
        res = rec["result"]
        robot = rec["trial"]["object"]
        if "error" in res:
            table.setdefault(robot, {})["error"] = res["error"]
            continue
        for row in res["steps"]:
            cell = table.setdefault(robot, {}).setdefault(row["step"], {
                "success": 0, "runs": 0, "outcomes": []})
            cell["runs"] += 1
            cell["success"] += row["outcome"] == "success"
            cell["outcomes"].append({k: row.get(k) for k in (
                "outcome", "final_state", "reason", "blocker_moved", "target_moved")})
    mode = records[0]["trial"]["condition"] if records else None
    return {"mode": mode, "table": table,
            "paper": "Fig. 19: the same two ASMs ran on Tombatossals (uji) and the Melfa"}


def markdown(summary: Mapping[str, Any]) -> str:
    """The outcome table as markdown (robot x step)."""
    lines = ["| robot | " + " | ".join(s for s, _ in STEPS) + " |",
             "|---|" + "---|" * len(STEPS)]
    for robot, cells in summary["table"].items():
        row = []
        for step, _ in STEPS:
            c = cells.get(step)
            if c is None:
                row.append(cells.get("error", "-"))
                continue
            last = c["outcomes"][-1]
            what, moved = ("blocker", last["blocker_moved"]) if step == "push" else (
                "target", last["target_moved"])
            shift = f", {what} moved {moved:.3f} m" if moved is not None else ""
            row.append(f"{c['success']}/{c['runs']} {last['outcome']} ({last['final_state']})"
                       f"{shift}")
        lines.append(f"| {robot} | " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def _diagram(bundle: Mapping[str, Any], trace: Mapping[str, Any], stem: Path) -> None:
    """The bundle's graph with the run's path highlighted (Fig. 19's role): SVG where graphviz's
    `dot` is installed, DOT source otherwise."""
    import shutil

    from mpc.render import render_to_file

    check_output_dir(stem.parent)
    render_to_file(bundle, stem.with_suffix(".svg" if shutil.which("dot") else ".dot"), trace=trace)


def run_cross_embodiment(
    out: Path,
    *,
    trials_per_condition: int = 1,
    seed: int = 0,
    workers: int | None = None,
    robots: Sequence[str] | None = None,
    mode: str = "same-world",
    progress: Progress | None = None,
    backend: str = "process",
    address: str | None = None,
) -> dict[str, Any]:
    """Run (or resume) Sec. 5.3 into OUT: summary.json, table.md, traces/ROBOT_STEP[_N].json and
    diagrams/ROBOT_STEP[_N].svg (each step's bundle with the path its run took)."""
    out = Path(out)
    records = run_campaign(out, trials(trials_per_condition, robots, mode), cross_trial,
                           seed=seed, workers=workers, progress=progress, backend=backend,
                           address=address, meta={"mode": mode})
    summary = summarize(records)
    summary.update(seed=seed, repeats=trials_per_condition)
    for rec in records:
        res, idx = rec["result"], rec["trial"]["index"]
        compiled = dict(bundles(res["robot"])) if res.get("traces") else {}
        for (step, _), tr in zip(STEPS, res.get("traces", []), strict=False):
            name = f"{res['robot']}_{step}" + (f"_{idx}" if trials_per_condition > 1 else "")
            write_trace(check_output_dir(out / "traces") / f"{name}.json", tr)
            _diagram(compiled[step], tr, out / "diagrams" / name)
    write_atomic(out / "summary.json", json_text(summary, indent=2, sort_keys=True) + "\n")
    write_atomic(out / "table.md", markdown(summary))
    return summary
