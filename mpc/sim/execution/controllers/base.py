"""Simulation stage: the controller interface (start / step -> Status / stop) and its registry."""

from __future__ import annotations

import enum
import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

if TYPE_CHECKING:
    from mpc.sim.robot.hands import Hand
    from mpc.sim.robot.robot import Robot


class Status(enum.Enum):
    """What a controller's step reports."""

    RUNNING = "running"
    SUCCESS = "success"
    FAILURE = "failure"


@dataclass
class Context:
    """What a controller sees each tick: the robot (sensors and commands only), params, clock."""

    robot: Robot
    params: dict[str, Any] = field(default_factory=dict)
    time: float = 0.0
    dt: float = 1.0 / 240.0
    log: list[str] = field(default_factory=list)

    @property
    def hand(self) -> Hand:
        """The robot's hand."""
        return self.robot.hand


class Controller:
    """One embodiment-specific primitive; the runner calls step() every physics tick.

    Parameters are the bundle's concrete params (DESIGN.md) over the class `defaults`; `start`
    also merges `ctx.params` on top, so either way of passing them works.
    """

    name: ClassVar[str] = "controller"
    defaults: ClassVar[dict[str, Any]] = {}
    control_rate: ClassVar[float] = 30.0  # Hz; the `control_rate` param overrides it

    def __init__(self, params: Mapping[str, Any] | None = None) -> None:
        self.params: dict[str, Any] = {**self.defaults, **dict(params or {})}
        self.start_time = 0.0
        self.status = Status.RUNNING

    def p(self, key: str, default: Any = None) -> Any:
        """A parameter, or `default` when absent or null."""
        value = self.params.get(key)
        return default if value is None else value

    def start(self, ctx: Context) -> None:
        """Begin the primitive (called once, before the first step)."""
        if ctx.params and ctx.params is not self.params:
            self.params = {**self.params, **ctx.params}
        self.start_time = ctx.time
        self.status = Status.RUNNING
        rate = float(self.p("control_rate", self.control_rate))
        self.period = max(1, round(1.0 / (rate * ctx.dt)))
        self.control_dt = self.period * ctx.dt
        self._ticks = 0

    def due(self, ctx: Context) -> bool:
        """True on control ticks (every `period` physics ticks, the first call included).

        Commands persist in the motors between control ticks; skipping the others keeps the
        controller's cost a fraction of stepSimulation's."""
        self._ticks += 1
        return (self._ticks - 1) % self.period == 0

    def step(self, ctx: Context) -> Status:
        """Advance one tick; never steps the simulation."""
        raise NotImplementedError

    def stop(self, ctx: Context) -> None:
        """End the primitive: by default the arm holds its position, the hand keeps its command."""
        ctx.robot.hold_position()

    def elapsed(self, ctx: Context) -> float:
        """Seconds since start()."""
        return ctx.time - self.start_time

    def note(self, ctx: Context, message: str) -> None:
        """Append a timestamped note to the context's log."""
        ctx.log.append(f"{ctx.time:.3f} {self.name}: {message}")

    def finish(self, ctx: Context, status: Status, message: str | None = None) -> Status:
        """Record the final status (and a note) and return it."""
        if message:
            self.note(ctx, message)
        self.status = status
        return status


CONTROLLERS: dict[str, type[Controller]] = {}


def register(name: str) -> Callable[[type[Controller]], type[Controller]]:
    """Class decorator: put a controller in CONTROLLERS under its implementation name."""

    def _register(cls: type[Controller]) -> type[Controller]:
        cls.name = name
        CONTROLLERS[name] = cls
        return cls

    return _register


def make_controller(implementation: str, params: Mapping[str, Any] | None = None) -> Controller:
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
