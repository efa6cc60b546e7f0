"""Dev script: drive the arm controllers through a grasp-and-lift without the runner."""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np
import yaml

from mpc.resources import data_dir
from mpc.sim.execution.controllers.base import Context, Status, make_controller
from mpc.sim.execution.sequence import run_sequence
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World

BOX = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.10], "mass": 0.15,
       "position": [0.2, 0.6, 0.05], "orientation": [0, 0, 0], "approach": [0, 0, -1]}
SCENE = {"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0}, "objects": [BOX]}
DOWN = [0.7071068, 0.7071068, 0.0, 0.0]  # tool z down, tool x along task +y: euler (180, 0, 90)


def load(name: str) -> dict[str, Any]:
    """An embodiment description by name."""
    return yaml.safe_load((data_dir("embodiments") / f"{name}.yaml").read_text())


def sequence(x: float = 0.2, y: float = 0.6, z: float = 0.07) -> list[tuple[str, dict[str, Any]]]:
    """The hand-coded grasp-and-lift: free above, guarded down, grasp, guarded lift with hold."""
    est = {"position": [x, y, z], "orientation": [0, 0, 0, 1]}
    common = {"object": "box", "object_pose_estimate": est}
    return [
        ("transport", {**common, "mode": "free", "hand_shape": "open", "max_velocity": 0.3,
                       "waypoints": [{"position": [x, y, 0.20], "orientation": DOWN}]}),
        ("transport", {**common, "mode": "guarded", "max_velocity": 0.08,
                       "waypoints": [{"position": [x, y, z], "orientation": DOWN}]}),
        ("grasp", {**common, "hand_shape": "parallel", "grip_force": 10.0}),
        ("transport", {**common, "mode": "guarded", "hold": True, "max_velocity": 0.1,
                       "waypoints": [{"position": [x, y, 0.25], "orientation": None}]}),
    ]


def run(world: World, robot: Robot, steps: list[tuple[str, dict[str, Any]]],
        max_time: float = 10.0, log: list[str] | None = None) -> list[Status]:
    """Run controllers one after another; each until it ends or `max_time` passes."""
    return run_sequence(world, robot, steps, [] if log is None else log, max_time)


def overhead(embodiment: str) -> tuple[float, float, int]:
    """Per-tick stepSimulation time and the loop's extra time (s), tick by tick in one run.

    Both are timed in the same ticks, so machine load affects them alike; the 2 % slowest ticks
    (the process descheduled) are dropped."""
    world = World(SCENE, seed=0)
    robot = Robot(world, load(embodiment))
    raw, clk = world._step, time.perf_counter
    steps: list[float] = []
    ticks: list[float] = []

    def timed_step() -> None:
        t = clk()
        raw()
        steps.append(clk() - t)

    world._step = timed_step
    for impl, params in sequence():
        ctl = make_controller(impl, params)
        ctx = Context(robot=robot, params={}, time=world.time, dt=world.dt)
        ctl.start(ctx)
        status = Status.RUNNING
        while status is Status.RUNNING:
            t0 = clk()
            ctx.time = world.time
            status = ctl.step(ctx)
            world.step()
            ticks.append(clk() - t0)
        ctl.stop(ctx)
    s, t = np.array(steps), np.array(ticks)
    keep = t < np.quantile(t, 0.98)
    return float(s[keep].mean()), float((t - s)[keep].mean()), len(t)


def idle(world: World, seconds: float) -> None:
    """Step the world with no controller (the last commands persist)."""
    for _ in range(round(seconds / world.dt)):
        world.step()


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("embodiment", nargs="?", default="melfa")
    ap.add_argument("--gui", action="store_true")
    ap.add_argument("--place", action="store_true", help="then place and release")
    ap.add_argument("--bench", action="store_true", help="measure the per-tick overhead")
    args = ap.parse_args()
    if args.bench:
        step, extra, n = overhead(args.embodiment)
        print(f"{args.embodiment}: {n} ticks; stepSimulation {step * 1e6:.1f} us, controllers + "
              f"sensors + loop {extra * 1e6:.1f} us per tick -> {1 + extra / step:.3f}x")
        return
    world = World(SCENE, seed=0, gui=args.gui)
    robot = Robot(world, load(args.embodiment))
    log: list[str] = []
    t0 = time.perf_counter()
    statuses = run(world, robot, sequence(), log=log)
    z_lift = world.object_pose("box")[0][2]
    idle(world, 1.0)
    if args.place:
        statuses += run(world, robot, [("place", {"force_threshold": 2.0}), ("release", {})],
                        log=log)
    wall = time.perf_counter() - t0
    print("\n".join(log))
    print([s.value for s in statuses], f"box z after lift {z_lift:.3f}, after 1 s",
          np.round(world.object_pose("box")[0], 3), "pads", robot.pad_forces(),
          f"sim {world.time:.2f} s in {wall:.2f} s wall")


if __name__ == "__main__":
    main()
