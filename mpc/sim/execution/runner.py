"""Simulation stage: the runner executes a bundle's FSM in a World (controllers, detectors, clock).

The runner owns the loop and the clock (240 Hz). Each tick it senses and decides, then acts:
on evaluation ticks (the controller's own control ticks, at most EVAL_RATE Hz, so detectors
and controller share that tick's sensor readings; and the tick after a controller ends) it
samples every detector of every transition leaving the current state, and of the transitions
whose abstract events ALL hold the one of highest priority fires (`vocabulary.PRIORITY`: one on
hardware_failure, then one on failure, then file order); then it ticks the state's controller
(`Controller.tick`: `start` on the first tick, `update` on its control ticks until SUCCESS or
FAILURE, `stop` once when it ends or the state is left) and steps the physics. A controller
that has ended leaves the decision to the ASM: the arm holds still and the transitions keep
being evaluated. Terminal states end the run with their outcome. The run also ends (outcome
failure) when

- the controller has ended and no transition of the state can fire any more
  (`mpc.sim.execution.ending` says which events still can: a timeout can, success cannot
  after a failure, sensor events for their debounce after the end);
- `hardware_failure` holds (the embodiment's detectors: physics blow-up, a joint far past its
  limit; a NaN or exploding object; or an injected fault) and no transition of the state
  handles it (checked at MONITOR_RATE whatever the state's transitions are);
- the simulated time reaches `max_time` ("max time");
- the wall clock reaches `max_wall` ("wall-clock limit"; default WALL_FACTOR x max_time), read
  every tick: a scene that makes the physics slow (hundreds of interpenetrating
  bodies) cannot hold a run, or a campaign worker, for much longer than it would simulate.

`inject=["grasp_lost@carry_object+0.5"]` forces the abstract event FAULT (hardware_failure or
grasp_lost) to hold from DELAY s (default 0) after STATE is first entered until it is left, and
the event it excludes (grasp_stable, resp. success) not to hold. Each injection fires once.

Same bundle + scene + seed give the same trace: nothing in the loop reads the wall clock but
`wall_time_s`, the GUI's real-time pacing and the wall-clock limit (which only ends a run that
would otherwise have gone on).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mpc.asm.vocabulary import priority
from mpc.diagnostics import (
    BAD_INJECTION,
    ROBOT_MISMATCH,
    Span,
)
from mpc.sim.execution import ending
from mpc.sim.execution import trace as traces
from mpc.sim.execution.controllers.base import Context, Controller, Status, make_controller
from mpc.sim.execution.detectors import EXCLUDES, Condition, Probe
from mpc.sim.execution.run_setup import (
    WALL_FACTOR,
    RunError,
    add_noise,
    check_options,
    check_overlaps,
    check_recording,
    check_scene_objects,
    check_wall,
    gui_camera,
    make_robot,
    model_root,
    resolve_scene,
    verify_bundle,
)
from mpc.sim.execution.trace import pose_data, rounded, trace_text
from mpc.sim.world import scene as scenes
from mpc.sim.world.world import World

__all__ = ["RunError", "parse_injection", "run", "trace_text"]

INJECTABLE = ("hardware_failure", "grasp_lost")
SUPPRESSES = {fault: EXCLUDES[fault] for fault in INJECTABLE}  # an injected event blocks these
EVAL_RATE = 60.0  # Hz: detectors are sampled at most this often (on controller ticks)
MONITOR_RATE = 10.0  # Hz: the always-on hardware_failure check
MAX_OBJECT_SPEED = 50.0  # m/s: an object faster than this means the physics blew up
DEFAULT_HARDWARE = {"combine": "any", "detectors": [
    {"implementation": "physics_fault", "params": {"max_velocity": 20.0}},
    {"implementation": "joint_limits", "params": {"margin": 0.05}}]}


@dataclass(frozen=True)
class Injection:
    """`FAULT@STATE[+DELAY]`: force an abstract event after entering a state."""

    fault: str
    state: str
    delay: float = 0.0

    def __str__(self) -> str:
        return f"{self.fault}@{self.state}" + (f"+{self.delay:g}" if self.delay else "")


def parse_injection(text: str | Injection, states: Iterable[str] = ()) -> Injection:
    """Read `FAULT@STATE` or `FAULT@STATE+DELAY`; RunError saying what is wrong."""
    if isinstance(text, Injection):
        inj = text
    else:
        fault, sep, rest = str(text).strip().partition("@")
        if not sep or not rest:
            raise RunError.of(BAD_INJECTION, f"--inject {text!r}: write FAULT@STATE or "
                              "FAULT@STATE+DELAY", hint="e.g. grasp_lost@lift_object+0.5")
        state, plus, delay_text = rest.partition("+")
        try:
            delay = float(delay_text) if plus else 0.0
        except ValueError:
            raise RunError.of(BAD_INJECTION, f"--inject {text!r}: the delay {delay_text!r} is "
                              "not a number of seconds", hint="e.g. grasp_lost@lift_object+0.5") from None
        if not math.isfinite(delay) or delay < 0:
            raise RunError.of(BAD_INJECTION, f"--inject {text!r}: the delay must be >= 0 s",
                              hint="a finite number of seconds after the state is entered, e.g. +0.5")
        inj = Injection(fault.strip(), state.strip(), delay)
    if inj.fault not in INJECTABLE:
        raise RunError.of(BAD_INJECTION, f"--inject {str(inj)!r}: cannot inject {inj.fault!r}",
                          hint=f"the faults are {', '.join(INJECTABLE)}")
    names = list(states)
    if names and inj.state not in names:
        from mpc.diagnostics import did_you_mean

        hint = did_you_mean(inj.state, names) or f"the states are {', '.join(names)}"
        raise RunError.of(BAD_INJECTION, f"--inject {str(inj)!r}: the task has no state "
                          f"{inj.state!r} to inject into", hint=hint)
    return inj


@dataclass
class Visit:
    """One stay in one FSM state."""

    state: dict[str, Any]
    entered: float
    controller: Controller | None = None
    ctx: Context | None = None
    status: Status = Status.RUNNING
    ended: float | None = None  # when the controller returned SUCCESS or FAILURE
    next_eval: int = 0  # physics tick of the next detector evaluation
    period: int = 1  # ticks between evaluations
    conditions: list[tuple[dict[str, Any], list[Condition]]] = field(default_factory=list)
    due: list[tuple[float, Injection]] = field(default_factory=list)
    record: dict[str, Any] = field(default_factory=dict)


class Execution:
    """The loop: one World, one Robot, one bundle's FSM."""

    def __init__(self, world: World, robot: Any, fsm: Mapping[str, Any], *,
                 max_time: float, injections: Sequence[Injection], max_wall: float | None = None,
                 hardware: Mapping[str, Any], recorder: Any = None, gui: bool = False) -> None:
        self.world, self.robot = world, robot
        self.states = {s["name"]: s for s in fsm["states"]}
        self.initial = str(fsm["initial"])
        self.leaving: dict[str, list[dict[str, Any]]] = {name: [] for name in self.states}
        for tr in fsm["transitions"]:
            self.leaving[tr["origin"]].append(tr)
        self.max_time = max_time
        self.max_wall = WALL_FACTOR * max_time if max_wall is None else max_wall
        self.pending = list(injections)
        self.hardware = {"event": "hardware_failure", **hardware}
        self.recorder, self.gui = recorder, gui
        self.period = max(1, round(1.0 / (EVAL_RATE * world.dt)))
        self.monitor_period = max(1, round(1.0 / (MONITOR_RATE * world.dt)))
        self.next_monitor = 0
        self.probe = Probe(robot)
        self.visits: list[dict[str, Any]] = []
        self.transitions: list[dict[str, Any]] = []
        self.injected: list[dict[str, Any]] = []
        self.outcome: str | None = None
        self.reason = ""
        self.visit: Visit | None = None
        self.monitor = Condition.from_bundle(self.hardware, robot)
        self._gui_text = -1
        self._wall0 = time.perf_counter()

    # -- checks before the run -------------------------------------------------------------
    def check(self) -> None:
        """Build every detector once, so a bundle that does not fit the robot fails early."""
        for trs in self.leaving.values():
            for tr in trs:
                for event in tr["events"]:
                    Condition.from_bundle(event, self.robot)

    # -- the loop --------------------------------------------------------------------------
    def execute(self) -> None:
        """Sense, decide, act: on evaluation ticks sample the detectors (sharing that tick's
        sensor readings with the controller), maybe change state; step the controller; step
        the physics."""
        world = self.world
        self._wall0 = time.perf_counter()
        self._enter(self.initial)
        while self.outcome is None:
            visit = self.visit
            assert visit is not None and visit.controller is not None and visit.ctx is not None
            if world.tick >= visit.next_eval:
                visit.next_eval += visit.period
                self._evaluate(visit)
                if self.outcome is not None:
                    break
                visit = self.visit
                assert visit.controller is not None and visit.ctx is not None
            now = world.time
            if now >= self.max_time - 1e-9:
                self._end("failure", f"max time ({self.max_time:g} s) reached in state "
                                     f"'{visit.state['name']}'")
                break
            if visit.status is Status.RUNNING:
                visit.ctx.time = now
                status = visit.controller.tick(visit.ctx)
                if status is not Status.RUNNING:
                    self._controller_ended(visit, status)
            world.step()
            if self.recorder is not None and self.recorder.due(world.tick):
                self.recorder.capture()
            if self.gui:
                self._pace()
            # The wall clock every tick: a read costs < 0.1 µs, a tick at least 30 µs, and a
            # crowded scene's tick 0.2-0.6 s (reading every 8th overshot a 1 s limit by seconds).
            if self._out_of_wall(visit):
                break

    def _out_of_wall(self, visit: Visit) -> bool:
        if time.perf_counter() - self._wall0 < self.max_wall:
            return False
        self._end("failure", f"wall-clock limit ({self.max_wall:g} s) reached in state "
                             f"'{visit.state['name']}' at {self.world.time:.2f} s simulated")
        return True

    def _controller_ended(self, visit: Visit, status: Status) -> None:
        """The controller returned SUCCESS or FAILURE (and stopped itself: the arm holds); let
        the detectors see it on the next tick."""
        visit.status, visit.ended = status, self.world.time
        visit.next_eval = self.world.tick + 1

    def _evaluate(self, visit: Visit) -> None:
        probe = self.probe
        probe.time, probe.status = self.world.time, visit.status
        if visit.due:
            self._inject(visit)
        holding = []
        for tr, conditions in visit.conditions:
            results = [c.holds(probe) for c in conditions]  # sample all: debounce timers
            if all(results):
                holding.append(tr)
        if holding:  # the highest priority wins, then file order (min keeps the first)
            self._fire(min(holding, key=lambda tr: priority({e["event"] for e in tr["events"]})))
            return
        if self.monitor.forced or self.world.tick >= self.next_monitor:
            self.next_monitor = self.world.tick + self.monitor_period
            broken = ((self.monitor.why() or "detected") if self.monitor.holds(probe)
                      else self._physics_broken())
            if broken:
                self._end("failure", f"hardware failure in state '{visit.state['name']}': "
                                     f"{broken}")
                return
        if visit.ended is not None:
            self._unless_live(visit)

    def _unless_live(self, visit: Visit) -> None:
        """The controller has ended: end the run when no transition can fire any more."""
        assert visit.ended is not None
        due = {inj.fault for _, inj in visit.due}
        reasons = ending.blocked(visit.conditions, visit.status, self.world.time - visit.ended,
                                 due)
        if reasons:
            own = [n for n in visit.record["notes"] if " runner: " not in n]  # the controller's
            why = own[-1].split(": ", 1)[-1] if own else "no reason given"
            self._end("failure", ending.reason(visit.state, visit.status, why, reasons))

    def _physics_broken(self) -> str:
        """A NaN or exploding object (ground truth: the simulator's own sanity check)."""
        c = self.world.fast
        for name, body in self.world.objects.items():
            pos, _ = c.getBasePositionAndOrientation(body)
            lin, _ = c.getBaseVelocity(body)
            if not all(math.isfinite(v) for v in (*pos, *lin)):
                return f"object '{name}' has a non-finite pose"
            if lin[0] ** 2 + lin[1] ** 2 + lin[2] ** 2 > MAX_OBJECT_SPEED**2:
                return f"object '{name}' moves faster than {MAX_OBJECT_SPEED:g} m/s"
        return ""

    # -- injections ------------------------------------------------------------------------
    def _inject(self, visit: Visit) -> None:
        now = self.world.time
        for at, inj in [d for d in visit.due if d[0] <= now + 1e-9]:
            visit.due.remove((at, inj))
            used = False
            for _, conditions in visit.conditions:
                for c in conditions:
                    if c.event == inj.fault:
                        c.forced = used = True
                    elif c.event in SUPPRESSES[inj.fault]:
                        c.suppressed = True
            if inj.fault == "hardware_failure":
                self.monitor.forced = True
            entry = {"fault": inj.fault, "state": inj.state, "time": rounded(now)}
            self.injected.append(entry)
            visit.record["injected"].append(entry)
            if not used:
                visit.record["notes"].append(
                    f"{now:.3f} runner: injected {inj.fault}, which no transition of "
                    f"'{inj.state}' waits for")

    # -- states ----------------------------------------------------------------------------
    def _enter(self, name: str) -> None:
        state = self.states[name]
        now = self.world.time
        visit = Visit(state, now)
        visit.record = {"state": name, "asm_state": state.get("asm_state", name),
                        "primitive": state.get("primitive"), "terminal": state.get("terminal"),
                        "controller": state.get("controller"),
                        "implementation": state.get("implementation"),
                        "entered": rounded(now), "left": None, "status": None,
                        "injected": [], "notes": []}
        self.visits.append(visit.record)
        self.visit = visit
        self._show(name)
        if state.get("terminal"):
            self._end(str(state["terminal"]),
                      f"reached the {state['terminal']} state '{name}'")
            return
        self.probe.entered, self.probe.time, self.probe.status = now, now, Status.RUNNING
        visit.conditions = [(tr, [Condition.from_bundle(e, self.robot) for e in tr["events"]])
                            for tr in self.leaving[name]]
        if state.get("primitive") == "grasp":
            # A grasp that has not ended has lost nothing: fingers closing on nothing, or a
            # grip the pads felt and then lost, are the grasp's own cues (it re-closes, searches
            # or retries, Fig. 4) until it ends; then they are grasp_lost, and its FAILURE
            # (`failure`) holds with them, which takes priority (DESIGN.md, "Runner notes").
            for _, conditions in visit.conditions:
                for c in conditions:
                    c.after_end = c.event == "grasp_lost"
        for _, conditions in visit.conditions:
            for c in conditions:
                c.start(self.probe)
        self.monitor.start(self.probe)
        for inj in [i for i in self.pending if i.state == state.get("asm_state", name)]:
            self.pending.remove(inj)
            visit.due.append((now + inj.delay, inj))
        visit.controller = make_controller(str(state["implementation"]), state["params"])
        visit.ctx = Context(robot=self.robot, time=now, dt=self.world.dt,
                            log=visit.record["notes"])
        visit.controller.begin(visit.ctx)  # its start, before this tick's injections
        # Evaluate on the controller's control ticks (it samples the sensors then), at most at
        # EVAL_RATE: a multiple of its period.
        ctl_period = visit.controller.period_ticks(self.world.dt)
        visit.period = ctl_period * max(1, math.ceil(self.period / ctl_period))
        visit.next_eval = self.world.tick + visit.period
        if visit.due:
            self._inject(visit)  # a delay of 0: before the first tick

    def _fire(self, tr: Mapping[str, Any]) -> None:
        now = self.world.time
        self.transitions.append({"index": tr.get("index"), "origin": tr["origin"],
                                 "destination": tr["destination"],
                                 "events": [e["event"] for e in tr["events"]],
                                 "time": rounded(now)})
        self._leave()
        self._enter(str(tr["destination"]))

    def _leave(self) -> None:
        visit = self.visit
        if visit is None or visit.record["left"] is not None:
            return
        if visit.controller is not None and visit.ctx is not None:
            visit.ctx.time = self.world.time
            visit.controller.end(visit.ctx)  # stops it unless it ended by itself
            visit.record["status"] = visit.status.value
        visit.record["left"] = rounded(self.world.time)

    def _end(self, outcome: str, reason: str) -> None:
        self.outcome, self.reason = outcome, reason
        self._leave()

    # -- GUI -------------------------------------------------------------------------------
    def _show(self, name: str) -> None:
        if self.recorder is not None:
            self.recorder.caption = name
        if not self.gui:
            return
        c = self.world.client
        self._gui_text = c.addUserDebugText(
            f"{self.world.time:6.2f} s  {name}", [0.0, 0.3, 0.55], textColorRGB=[0, 0, 0.6],
            textSize=1.6, replaceItemUniqueId=self._gui_text)

    def _pace(self) -> None:
        """GUI only: keep the simulation at real-time speed (wall clock, never in control)."""
        if self.world.tick % 8:
            return
        ahead = self.world.time - (time.perf_counter() - self._wall0)
        if ahead > 0:
            time.sleep(ahead)


# --- setup ------------------------------------------------------------------------------------


def _object_poses(world: World, names: Iterable[str]) -> dict[str, dict[str, list[float]]]:
    return {name: pose_data(world.object_pose(name)) for name in names}


def _tracked(world: World, scene: Mapping[str, Any]) -> list[str]:
    """Objects, and obstacles with a mass (the ones that can move)."""
    movable = [o["name"] for o in scene.get("obstacles", []) if o.get("mass")]
    return [*world.objects, *movable]


def _injections(fsm: Mapping[str, Any],
                inject: str | Injection | Iterable[str | Injection]) -> list[Injection]:
    names = [s.get("asm_state", s["name"]) for s in fsm["states"] if not s["terminal"]]
    items = [inject] if isinstance(inject, str | Injection) else list(inject)
    return [parse_injection(i, names) for i in items]


def hardware_failure(description: Mapping[str, Any]) -> Mapping[str, Any]:
    """The embodiment's hardware_failure detectors (DEFAULT_HARDWARE when it names none): what
    `Execution(hardware=...)` watches in every state."""
    return (description.get("events") or {}).get("hardware_failure") or DEFAULT_HARDWARE


def _setup(world: World, data: Mapping[str, Any], world_scene: Mapping[str, Any],
           levels: Mapping[str, float], base: Path, **options: Any) -> Execution:
    """The robot, recorder and execution for `data` in `world`; RunError when they don't fit."""
    description = data["embodiment"]["description"]
    robot = make_robot(world, description, base)
    add_noise(robot, levels)
    camera = scenes.camera_of(world_scene)
    recorder = None
    if options["record"] is not None:
        from mpc.sim.world.record import Recorder

        recorder = Recorder(world, options["record"], camera)
    if options["gui"]:
        gui_camera(world, camera)
    hardware = hardware_failure(description)
    execution = Execution(world, robot, data["fsm"], max_time=float(options["max_time"]),
                          injections=options["injections"], hardware=hardware,
                          max_wall=options["max_wall"],
                          recorder=recorder, gui=options["gui"])
    try:
        execution.check()
    except (KeyError, ValueError) as err:
        raise RunError.of(ROBOT_MISMATCH, "the bundle does not fit its robot: "
                          f"{err.args[0] if err.args else err}",
                          hint="recompile the task for this robot (mpc compile TASK --target "
                               "NAME) rather than editing the bundle") from None
    return execution


def run(bundle: dict[str, Any], *, seed: int = 0,
        scene: str | Path | Mapping[str, Any] | None = None, max_time: float = 120.0,
        inject: str | Iterable[str | Injection] = (), record: str | Path | None = None,
        gui: bool = False, noise: Mapping[str, float] | None = None,
        embodiments_dir: str | Path | None = None,
        on_world: Callable[[World], None] | None = None,
        max_wall: float | None = None,
        locate: Callable[[tuple[Any, ...]], Span] | None = None) -> dict[str, Any]:
    """Execute `bundle` in the world of `scene` (a scene file, a scene mapping, or None for the
    bundle's ASM environment) and return its trace (mpc.sim.execution.trace). `inject`: FAULT@STATE[+s]
    items; `record`: a GIF path; `noise`: levels over the scene's (mpc.sim.world.scene);
    `embodiments_dir`: where the embodiment's model lives (default: the installed
    embodiments); `on_world`: called with the world once it is built, before the robot (benches
    attach step hooks or World.log_physics here); `max_wall`: wall-clock seconds before the run
    ends in failure (default WALL_FACTOR x max_time); `locate`: where a path of the bundle's
    ASM is written (the task's spans, or the bundle file's), for a diagnostic about a body of
    the ASM's own environment (MPC705). RunError for input that cannot be used,
    DiagnosticError for a bundle whose content the compiler never wrote (mpc.bundle_semantics),
    a bad limit, a scene file that cannot be read (mpc.strictload) or a recording path that
    cannot be written (mpc.fileio); the library never prints."""
    data = verify_bundle(bundle)
    check_options(seed, max_time, gui)
    check_wall(max_wall)
    if record is not None:
        check_recording(record)
    injections = _injections(data["fsm"], inject)
    world_scene, source, levels = resolve_scene(data["asm"], scene, noise, seed)
    check_scene_objects(data, world_scene, scene, source)
    if record is not None:
        from mpc.sim.world.record import check_limits

        check_limits(scenes.camera_of(world_scene), float(max_time))
    base = Path(embodiments_dir) if embodiments_dir is not None else model_root(data)
    world = World(scenes.environment(world_scene), seed=seed, gui=gui)
    execution: Execution | None = None
    try:
        check_overlaps(world, scene, source, world_scene, locate if scene is None else None)
        if on_world is not None:
            on_world(world)
        execution = _setup(world, data, world_scene, levels, base, record=record, gui=gui,
                           max_time=max_time, injections=injections, max_wall=max_wall)
        names = _tracked(world, world_scene)
        initial = _object_poses(world, [*names, *world.obstacles])
        if execution.recorder is not None:
            execution.recorder.capture()
        wall0 = time.perf_counter()
        execution.execute()
        wall = time.perf_counter() - wall0
        final = _object_poses(world, [*names, *world.obstacles])
        sim_time = world.time
    except BaseException:
        if execution is not None and execution.recorder is not None:
            execution.recorder.discard()  # no partial recording is left behind
        raise
    finally:
        world.close()
    if execution.recorder is not None:
        execution.recorder.save()
    return traces.build(data, execution, seed=seed, scene=source, noise=levels, max_time=max_time,
                        objects=traces.object_motion(initial, final, names), sim_time=sim_time,
                        wall=wall, obstacles=traces.object_motion(initial, final, world.obstacles))
