"""Simulation stage: a fixed sequence of controllers, without an FSM (tests, experiments, tools).

The runner's loop in miniature: each tick `controller.tick(ctx)`, then `world.step()`; the next
controller starts when one succeeds, and the sequence stops at the first that does not.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from mpc.sim.execution.controllers.base import Context, Status, make_controller


def drive(world: Any, robot: Any, implementation: str, params: Mapping[str, Any], log: list[str],
          max_time: float = 20.0) -> Status:
    """Run one controller until it ends or `max_time` passes (then RUNNING is returned)."""
    controller = make_controller(implementation, params)
    ctx = Context(robot=robot, time=world.time, dt=world.dt, log=log)
    status, t_end = Status.RUNNING, world.time + max_time
    while status is Status.RUNNING and world.time < t_end:
        ctx.time = world.time
        status = controller.tick(ctx)
        world.step()
    ctx.time = world.time
    controller.end(ctx)  # cut by max_time: stop it
    return status


def run_sequence(world: Any, robot: Any, steps: Iterable[tuple[str, Mapping[str, Any]]],
                 log: list[str], max_time: float = 20.0) -> list[Status]:
    """Run (implementation, params) steps in order; the status each one ended with."""
    out = []
    for implementation, params in steps:
        out.append(drive(world, robot, implementation, params, log, max_time))
        if out[-1] is not Status.SUCCESS:
            break
    return out


def idle(world: Any, seconds: float) -> None:
    """Let the physics run with the last commands held."""
    for _ in range(round(seconds / world.dt)):
        world.step()
