"""Simulation stage: the controller interface (the tick: start, update -> Status, stop) and its
registry."""

from __future__ import annotations

import enum
import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

if TYPE_CHECKING:
    from mpc.sim.robot.hands import Hand
    from mpc.sim.robot.robot import Robot


class Status(enum.Enum):
    """What a controller's tick reports."""

    RUNNING = "running"
    SUCCESS = "success"
    FAILURE = "failure"


@dataclass
class Context:
    """What a controller sees each tick: the robot (sensors and commands only) and the clock."""

    robot: Robot
    time: float = 0.0
    dt: float = 1.0 / 240.0
    log: list[str] = field(default_factory=list)

    @property
    def hand(self) -> Hand:
        """The robot's hand."""
        return self.robot.hand


class Controller:
    """One embodiment-specific primitive. The caller (the runner) calls `tick` every physics
    tick; `tick` is the template (py_trees' `Behaviour.tick`): the first tick calls `start`,
    control ticks (every `period` physics ticks at the `control_rate` parameter, Hz) call
    `update`, and when `update` returns SUCCESS or FAILURE the status is recorded and `stop`
    runs once. Later ticks return that status. Subclasses implement `start` and `update` (and
    `stop` when the arm should do more than hold still).

    Parameters come one way only: the constructor's mapping, the bundle's concrete params (the
    factory merged the embodiment's catalogue defaults with the state's parameters; DESIGN.md).
    There are no defaults in code: a parameter the mapping lacks is a KeyError.
    """

    name: ClassVar[str] = "controller"

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.params: dict[str, Any] = dict(params)
        self.status = Status.RUNNING
        self.started = False
        self.ended = False
        self.start_time = 0.0
        self._ticks = 0

    def p(self, key: str) -> Any:
        """The parameter `key` (None where the bundle says null)."""
        try:
            return self.params[key]
        except KeyError:
            raise KeyError(f"controller {self.name!r} needs the parameter {key!r}; the "
                           "embodiment's controller catalogue must give it") from None

    def period_ticks(self, dt: float) -> int:
        """Physics ticks per control tick at the `control_rate` parameter (Hz)."""
        return max(1, round(1.0 / (float(self.p("control_rate")) * dt)))

    # -- the tick (template method) ---------------------------------------------------------
    def tick(self, ctx: Context) -> Status:
        """Advance one physics tick; never steps the simulation."""
        if not self.started:
            self.begin(ctx)
        if self.ended:
            return self.status
        self._ticks += 1
        if (self._ticks - 1) % self.period:
            return Status.RUNNING  # commands persist in the motors between control ticks
        status = self.update(ctx)
        if status is not Status.RUNNING:
            self.status = status
            self.end(ctx)
        return status

    def begin(self, ctx: Context) -> None:
        """Call `start` unless it ran: the first tick does; a caller may do it earlier in the
        same physics tick (the runner, on entering the state, so that start's notes come
        before the runner's own)."""
        if self.started:
            return
        self.started = True
        self.start_time = ctx.time
        self.period = self.period_ticks(ctx.dt)
        self.control_dt = self.period * ctx.dt
        self.start(ctx)

    def end(self, ctx: Context) -> None:
        """Call `stop` once: when the status leaves RUNNING, or when the caller leaves the
        state while the controller still runs."""
        if not self.ended:
            self.ended = True
            self.stop(ctx)

    # -- what subclasses implement -----------------------------------------------------------
    def start(self, ctx: Context) -> None:
        """Begin the primitive (the first tick, before the first update)."""

    def update(self, ctx: Context) -> Status:
        """One control tick: read the sensors, command the robot, report the status."""
        raise NotImplementedError

    def stop(self, ctx: Context) -> None:
        """End the primitive: by default the arm holds its position, the hand keeps its command."""
        ctx.robot.hold_position()

    # -- helpers -----------------------------------------------------------------------------
    def elapsed(self, ctx: Context) -> float:
        """Seconds since start()."""
        return ctx.time - self.start_time

    def note(self, ctx: Context, message: str) -> None:
        """Append a timestamped note to the context's log."""
        ctx.log.append(f"{ctx.time:.3f} {self.name}: {message}")

    def finish(self, ctx: Context, status: Status, message: str | None = None) -> Status:
        """Note why the primitive ends (optional) and return the final status."""
        if message:
            self.note(ctx, message)
        return status

    def grip_holds(self, ctx: Context) -> tuple[bool, float, list[float]]:
        """The stability rule of both grasps: every side of an opposition feels at least
        `hold_fraction` x `grip_force` (Hand.holds). Returns (holds, that level in N, the pad
        forces rounded for a note)."""
        hand = ctx.robot.hand
        level = float(self.p("hold_fraction")) * float(self.p("grip_force"))
        return hand.holds(level), level, np.round(hand.pad_forces(), 2).tolist()

    def preshape_settled(self, ctx: Context, since: float) -> bool:
        """The preshape-settle rule: the hand has been shaping for more than `preshape_min_s`
        and its finger joints move slower than `preshape_still_speed` (rad/s or m/s), or it has
        been shaping for more than `preshape_max_s`."""
        t = ctx.time - since
        return ((t > float(self.p("preshape_min_s"))
                 and ctx.hand.is_still(float(self.p("preshape_still_speed"))))
                or t > float(self.p("preshape_max_s")))

    def fingers_stopped(self, ctx: Context, since: float) -> bool:
        """A closing hand is done: closing for at least `close_min_s` and no finger moves on."""
        return ctx.time - since >= float(self.p("close_min_s")) and ctx.hand.settled()

    def close_timed_out(self, ctx: Context, since: float) -> bool:
        """The "fingers never stopped" limit: closing for `close_timeout_s` or more."""
        return ctx.time - since >= float(self.p("close_timeout_s"))


CONTROLLERS: dict[str, type[Controller]] = {}


def register(name: str) -> Callable[[type[Controller]], type[Controller]]:
    """Class decorator: put a controller in CONTROLLERS under its implementation name."""

    def _register(cls: type[Controller]) -> type[Controller]:
        cls.name = name
        CONTROLLERS[name] = cls
        return cls

    return _register


def make_controller(implementation: str, params: Mapping[str, Any]) -> Controller:
    """A controller instance; imports mpc.sim.execution.controllers.<implementation> on first use."""
    if implementation not in CONTROLLERS:
        try:
            importlib.import_module(f"mpc.sim.execution.controllers.{implementation}")
        except ModuleNotFoundError as exc:
            if exc.name != f"mpc.sim.execution.controllers.{implementation}":
                raise
            raise KeyError(f"no controller implementation {implementation!r}") from exc
    if implementation not in CONTROLLERS:
        raise KeyError(f"module mpc.sim.execution.controllers.{implementation} registers no controller")
    return CONTROLLERS[implementation](params)
