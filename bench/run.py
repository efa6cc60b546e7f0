"""Bench: the runner's overhead over bare physics, per embodiment, on grasp_and_lift.xml.

For each embodiment: the wall time of the run's loop (`trace["wall_time_s"]`) against the same
number of bare stepSimulation calls in the same scene (a fresh World + Robot, no controllers,
no detectors), measured interleaved in one process (run, bare, run, bare, ...) so machine load
affects both alike; the median of the per-pair ratios is that overhead. Physics with the hand
grasping and the joints moving costs 2-3x the idle physics of the bare baseline, so a second
figure times stepSimulation inside the run itself (CPU time): it separates the runner's and
the controllers' own cost (sensors, detectors, loop) from the physics. The fair baseline is
the run's own physics replayed (every step and motor command, logged, in a fresh world), timed
in wall-clock and in this thread's CPU time (`run / replay, CPU`: the run from its first step
to its last against the replay; time-slicing by other load on a shared machine counts in
neither, so it moves less with that load).

    .venv/bin/python bench/run.py [--repeat 5] [--task grasp_and_lift.xml] [EMBODIMENT ...]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any, TypeVar

from mpc.asm import load
from mpc.lower import compile_asm, list_embodiments
from mpc.resources import data_dir
from mpc.sim.execution import runner
from mpc.sim.robot.robot import Robot
from mpc.sim.world import scene
from mpc.sim.world.world import PhysicsCall, World

T = TypeVar("T")


class StepTimer:
    """The CPU time (this thread's, so other load does not count) spent inside a world's
    stepSimulation and between its calls, from the world's step hooks (attach it before the
    robot, so its post-step hook runs first, right after the physics)."""

    def __init__(self, world: World) -> None:
        self.physics, self.started = 0.0, 0.0
        self.first: float | None = None
        self.last: float | None = None
        world.add_pre_step(self._before)
        world.add_post_step(self._after)

    def _before(self) -> None:
        self.started = time.thread_time()
        if self.first is None:
            self.first = self.started

    def _after(self) -> None:
        self.last = time.thread_time()
        self.physics += self.last - self.started

    def span(self) -> float:
        """CPU time from the first step to the last (the run's loop, as this thread ran it)."""
        assert self.first is not None and self.last is not None
        return self.last - self.first

    def split(self) -> float:
        """CPU time from the first step to the last over the CPU time inside the steps."""
        return self.span() / self.physics


def run_in(instrument: Callable[[World], T], bundle: dict[str, Any]) -> tuple[dict[str, Any], T]:
    """Run the bundle with `instrument` attached to the runner's world (runner.run's on_world);
    the trace and what `instrument` returned."""
    made: list[T] = []
    trace = runner.run(bundle, on_world=lambda world: made.append(instrument(world)))
    return trace, made[0]


def record(bundle: dict[str, Any]) -> tuple[dict[str, Any], list[PhysicsCall]]:
    """Run the bundle once, logging its physics (World.log_physics); the trace and the log."""
    return run_in(World.log_physics, bundle)


def replay(bundle: dict[str, Any], log: list[Any]) -> tuple[float, float, Any]:
    """Wall and CPU time of the logged steps and commands in a fresh world (same scene, same
    robot); also the target object's final position, to show the replay is the same physics."""
    env, _ = scene.resolve(bundle["asm"], None)
    world = World(scene.environment(env), seed=0)
    Robot(world, bundle["embodiment"]["description"], base_dir=data_dir("embodiments"))
    calls = [(getattr(world.fast, name), args, kwargs) for name, args, kwargs in log]
    t0, c0 = time.perf_counter(), time.thread_time()
    for fn, args, kwargs in calls:
        fn(*args, **kwargs)
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    name = next(iter(world.objects), None)
    final = world.object_pose(name)[0] if name else None
    world.close()
    return wall, cpu, final


def compiled(task: str, target: str) -> dict[str, Any]:
    asm, diags = load(data_dir("tasks") / task)
    if asm is None:
        raise SystemExit(f"{task}: {diags}")
    bundle, diags = compile_asm(asm, target)
    if bundle is None:
        raise SystemExit(f"{task} does not compile for {target}")
    return bundle


def bare(bundle: dict[str, Any], ticks: int) -> float:
    """Wall time of `ticks` stepSimulation calls in the bundle's scene, robot idle."""
    env, _ = scene.resolve(bundle["asm"], None)
    world = World(scene.environment(env), seed=0)
    Robot(world, bundle["embodiment"]["description"], base_dir=data_dir("embodiments"))
    step = world.client.stepSimulation
    t0 = time.perf_counter()
    for _ in range(ticks):
        step()
    wall = time.perf_counter() - t0
    world.close()
    return wall


def in_run_split(bundle: dict[str, Any]) -> float:
    """The runner's cost over its own physics, tick by tick, in one run."""
    return run_in(StepTimer, bundle)[1].split()


def measure(target: str, task: str, repeat: int) -> dict[str, Any]:
    bundle = compiled(task, target)
    first = runner.run(bundle)  # warm-up: imports, caches, URDF rewrites
    ticks = round(first["sim_time_s"] * 240)
    runs, bares, ratios, replays, replay_ratios, cpu_ratios = [], [], [], [], [], []
    _, log = record(bundle)
    same = None
    for _ in range(repeat):
        trace, timer = run_in(StepTimer, bundle)
        b = bare(bundle, ticks)
        r, r_cpu, final = replay(bundle, log)
        runs.append(float(trace["wall_time_s"]))
        bares.append(b)
        replays.append(r)
        ratios.append(runs[-1] / b)
        replay_ratios.append(runs[-1] / r)
        cpu_ratios.append(timer.span() / r_cpu)
        obj = next(iter(trace["objects"].values()))["final"]["position"]
        same = final is not None and max(abs(a - b) for a, b in zip(obj, final, strict=True)) < 1e-3
    splits = [in_run_split(bundle) for _ in range(repeat)]
    return {"target": target, "outcome": first["outcome"], "ticks": ticks,
            "sim": first["sim_time_s"], "run": statistics.median(runs),
            "bare": statistics.median(bares), "ratio": statistics.median(ratios),
            "replay": statistics.median(replays), "replay_ratio": statistics.median(replay_ratios),
            "cpu_ratio": statistics.median(cpu_ratios),
            "same": same, "in_run": statistics.median(splits)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("targets", nargs="*", default=None)
    ap.add_argument("--task", default="grasp_and_lift.xml")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    rows = [measure(t, args.task, args.repeat) for t in args.targets or list_embodiments()]
    print(f"{args.task}, {args.repeat} interleaved pairs, medians\n")
    print("| embodiment | outcome | ticks | sim (s) | run (s) | replayed physics (s) | "
          "run / replay | run / replay, CPU | idle steps (s) | run / idle | in-run split | "
          "real-time factor |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        same = "" if r["same"] else " (replay diverged)"
        print(f"| {r['target']} | {r['outcome']} | {r['ticks']} | {r['sim']:.2f} | "
              f"{r['run']:.3f} | {r['replay']:.3f} | **{r['replay_ratio']:.3f}x**{same} | "
              f"{r['cpu_ratio']:.3f}x | "
              f"{r['bare']:.3f} | {r['ratio']:.2f}x | {r['in_run']:.3f}x | {r['sim'] / r['run']:.1f}x |")
    print("\nrun / replay: the run's wall time over replaying its own physics (every step and "
          "motor command, logged) in a fresh world: the runner's, controllers', sensors' and "
          "detectors' cost. CPU: the same ratio in this thread's CPU time (from the run's first "
          "step to its last; other load on the machine changes it less).\n"
          "run / idle: over as many stepSimulation calls with the robot idle "
          "(no contacts, cheaper physics). in-run split: the loop's CPU time over its own "
          "stepSimulation CPU time.")


if __name__ == "__main__":
    main()
