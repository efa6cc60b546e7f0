"""Bench: the runner's overhead over bare physics, per embodiment, on grasp_and_lift.xml.

For each embodiment: the wall time of the run's loop (`trace["wall_time_s"]`) against the same
number of bare stepSimulation calls in the same scene (a fresh World + Robot, no controllers,
no detectors), measured interleaved in one process (run, bare, run, bare, ...) so machine load
affects both alike; the median of the per-pair ratios is that overhead. Physics with the hand
grasping and the joints moving costs 2-3x the idle physics of the bare baseline, so a second
figure times stepSimulation inside the run itself (CPU time): it separates the runner's and
the controllers' own cost (sensors, detectors, loop) from the physics.

    .venv/bin/python bench/run.py [--repeat 5] [--task grasp_and_lift.xml] [EMBODIMENT ...]
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

from mpc.asm import load
from mpc.lower import compile_asm, list_embodiments
from mpc.resources import data_dir
from mpc.sim.execution import runner
from mpc.sim.robot.robot import Robot
from mpc.sim.world import scene
from mpc.sim.world.world import World


class TimedWorld(World):
    """A World that measures the CPU time (this thread's, so other load does not count) spent
    inside stepSimulation and between its calls."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        raw, clock = self._step, time.thread_time
        self.physics = 0.0
        self.first = self.last = None

        def timed() -> None:
            t = clock()
            raw()
            self.last = clock()
            self.physics += self.last - t
            if self.first is None:
                self.first = t

        self._step = timed

    def split(self) -> float:
        """CPU time from the first step to the last over the CPU time inside the steps."""
        assert self.first is not None and self.last is not None
        return (self.last - self.first) / self.physics


COMMANDS = ("setJointMotorControl2", "setJointMotorControlArray", "changeDynamics",
            "changeConstraint", "resetJointState", "resetBasePositionAndOrientation")


class RecordingWorld(World):
    """A World that logs, in order, every physics step and every command that changes the
    simulation (motor commands, dynamics, resets). Replaying the log in a fresh world gives the
    same physics without any controller, sensor, detector or runner code."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.log: list[tuple[str, tuple[Any, ...], dict[str, Any]]] = []
        raw = self._step

        def step() -> None:
            self.log.append(("stepSimulation", (), {}))
            raw()

        self._step = step
        for name in COMMANDS:
            setattr(self.fast, name, self._recorder(name, getattr(self.fast, name)))

    def _recorder(self, name: str, real: Any) -> Any:
        def call(*args: Any, **kwargs: Any) -> Any:
            self.log.append((name, args, kwargs))
            return real(*args, **kwargs)

        return call


def run_in(world_class: type[World], bundle: dict[str, Any]) -> tuple[dict[str, Any], Any]:
    """Run the bundle with the runner building a `world_class` world; the trace and the world."""
    worlds: list[World] = []

    def make(*args: Any, **kwargs: Any) -> World:
        worlds.append(world_class(*args, **kwargs))
        return worlds[-1]

    saved = runner.World
    runner.World = make  # type: ignore[assignment, misc]
    try:
        trace = runner.run(bundle)
    finally:
        runner.World = saved  # type: ignore[misc]
    return trace, worlds[0]


def record(bundle: dict[str, Any]) -> tuple[dict[str, Any], list[Any]]:
    """Run the bundle once, logging its physics; the trace and the log."""
    trace, world = run_in(RecordingWorld, bundle)
    return trace, world.log


def replay(bundle: dict[str, Any], log: list[Any]) -> tuple[float, Any]:
    """Wall time of the logged steps and commands in a fresh world (same scene, same robot);
    also the target object's final position, to show the replay is the same physics."""
    env, _ = scene.resolve(bundle["asm"], None)
    world = World(scene.environment(env), seed=0)
    Robot(world, bundle["embodiment"]["description"], base_dir=data_dir("embodiments"))
    calls = [(getattr(world.fast, name), args, kwargs) for name, args, kwargs in log]
    t0 = time.perf_counter()
    for fn, args, kwargs in calls:
        fn(*args, **kwargs)
    wall = time.perf_counter() - t0
    name = next(iter(world.objects), None)
    final = world.object_pose(name)[0] if name else None
    world.close()
    return wall, final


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
    return run_in(TimedWorld, bundle)[1].split()


def measure(target: str, task: str, repeat: int) -> dict[str, Any]:
    bundle = compiled(task, target)
    first = runner.run(bundle)  # warm-up: imports, caches, URDF rewrites
    ticks = round(first["sim_time_s"] * 240)
    runs, bares, ratios, replays, replay_ratios = [], [], [], [], []
    _, log = record(bundle)
    same = None
    for _ in range(repeat):
        trace = runner.run(bundle)
        b = bare(bundle, ticks)
        r, final = replay(bundle, log)
        runs.append(float(trace["wall_time_s"]))
        bares.append(b)
        replays.append(r)
        ratios.append(runs[-1] / b)
        replay_ratios.append(runs[-1] / r)
        obj = next(iter(trace["objects"].values()))["final"]["position"]
        same = final is not None and max(abs(a - b) for a, b in zip(obj, final, strict=True)) < 1e-3
    splits = [in_run_split(bundle) for _ in range(repeat)]
    return {"target": target, "outcome": first["outcome"], "ticks": ticks,
            "sim": first["sim_time_s"], "run": statistics.median(runs),
            "bare": statistics.median(bares), "ratio": statistics.median(ratios),
            "replay": statistics.median(replays), "replay_ratio": statistics.median(replay_ratios),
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
          "run / replay | idle steps (s) | run / idle | in-run split | real-time factor |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        same = "" if r["same"] else " (replay diverged)"
        print(f"| {r['target']} | {r['outcome']} | {r['ticks']} | {r['sim']:.2f} | "
              f"{r['run']:.3f} | {r['replay']:.3f} | **{r['replay_ratio']:.3f}x**{same} | "
              f"{r['bare']:.3f} | {r['ratio']:.2f}x | {r['in_run']:.3f}x | {r['sim'] / r['run']:.1f}x |")
    print("\nrun / replay: the run's wall time over replaying its own physics (every step and "
          "motor command, logged) in a fresh world: the runner's, controllers', sensors' and "
          "detectors' cost.\nrun / idle: over as many stepSimulation calls with the robot idle "
          "(no contacts, cheaper physics). in-run split: the loop's CPU time over its own "
          "stepSimulation CPU time.")


if __name__ == "__main__":
    main()
