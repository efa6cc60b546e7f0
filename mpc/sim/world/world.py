"""Simulation stage: the World owns one headless BulletClient, the table, objects and obstacles."""

from __future__ import annotations

import contextlib
import ctypes
import functools
import os
import re
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mpc.asm.defaults import DEFAULT_FRICTION, DEFAULT_MASS


@contextlib.contextmanager
def _quiet_stdout(fds: tuple[int, ...] = (1,)) -> Iterator[None]:
    """Point file descriptors (default: 1) at /dev/null; pybullet prints from C."""
    sys.stdout.flush()
    saved = [os.dup(fd) for fd in fds]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in fds:
            os.dup2(devnull, fd)
        yield
    finally:
        sys.stdout.flush()
        with contextlib.suppress(Exception):
            ctypes.CDLL(None).fflush(None)
        for fd, copy in zip(fds, saved, strict=True):
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)


@contextlib.contextmanager
def captured_output(fds: tuple[int, ...] = (1, 2)) -> Iterator[list[str]]:
    """Point file descriptors (default: stdout and stderr) at a temporary file; the yielded list
    holds what was written there (pybullet prints its load errors from C) once the block ends."""
    import tempfile

    sys.stdout.flush()
    sys.stderr.flush()
    out: list[str] = []
    saved = [os.dup(fd) for fd in fds]
    with tempfile.TemporaryFile() as sink:
        try:
            for fd in fds:
                os.dup2(sink.fileno(), fd)
            yield out
        finally:
            with contextlib.suppress(Exception):
                ctypes.CDLL(None).fflush(None)
            for fd, copy in zip(fds, saved, strict=True):
                os.dup2(copy, fd)
                os.close(copy)
            sink.seek(0)
            out.append(sink.read(64 * 1024).decode("utf-8", "replace"))


_B3_MARK = re.compile(r"b3(?:Warning|Error|Printf)\[[^\]]*\]:")
_B3_NOISE = ("No inertial data", "pybullet build time", "argv[0]")


def load_error(output: str) -> str:
    """pybullet's own explanation of a failed load, from what it printed: its messages without
    the source-file prefixes and without the inertia notices (at most five)."""
    said: list[str] = []
    for part in _B3_MARK.sub("\n", output).splitlines():
        text = part.strip()
        if text and not text.startswith(_B3_NOISE) and text not in said:
            said.append(text)
    return "; ".join(said[:5])


def load_model(client: Any, urdf: str, position: Sequence[float] = (0.0, 0.0, 0.0),
               orientation: Sequence[float] = (0.0, 0.0, 0.0, 1.0), flags: int = 0) -> int:
    """Load a fixed-base model; pb.error carrying pybullet's own message when it fails, and what
    makes the URDF unusable (mpc.sim.robot.urdf: a negative mass, a NaN limit) when pybullet
    loads it anyway. A link with two parents (or its own parent) is refused before pybullet
    reads it: pybullet crashed on it with a segmentation fault."""
    problems: list[str] = []
    if str(urdf).lower().endswith(".urdf"):
        from mpc.sim.robot.urdf import Urdf, UrdfError

        try:
            problems = Urdf(urdf).problems
        except UrdfError:  # XML lxml refuses but pybullet reads (version="0.0"): pybullet decides
            problems = []
    unusable = _CACHED.sub(".urdf", f"{Path(urdf).name} is not a usable URDF: {'; '.join(problems[:5])}")
    if any("already has the parent" in p or "form a cycle" in p for p in problems):
        raise pb.error(unusable)
    with captured_output() as output:
        try:
            body = int(client.loadURDF(urdf, list(position), list(orientation),
                                       useFixedBase=True, flags=flags))
        except pb.error:
            body = None
    if body is not None and not problems:
        return body
    if body is not None:
        client.removeBody(body)
        raise pb.error(unusable)
    said = load_error(output[0]) if output else ""
    said = said.replace(f"{Path(urdf).resolve().parent}{os.sep}", "")  # paths as in the URDF
    raise pb.error(_CACHED.sub(".urdf", f"pybullet cannot load {Path(urdf).name}"
                               + (f": {said}" if said else " (it printed nothing)")
                               + (f"; {unusable}" if problems else "")))


# the content-named copy mpc.sim.world.models writes of a URDF with package:// meshes
# (NAME-SHA256.urdf): messages name the user's file, NAME.urdf
_CACHED = re.compile(r"-[0-9a-f]{64}\.urdf")


with _quiet_stdout((1, 2)):  # the "pybullet build time" banner (stdout or stderr by build)
    import pybullet as pb
    import pybullet_data
    from pybullet_utils.bullet_client import BulletClient

__all__ = ["DT", "BoundClient", "World", "pb", "pybullet_data"]

DT = 1.0 / 240.0
TABLE_THICKNESS = 0.05
# Rolling and spinning friction are lever arms (m): Bullet limits the rolling (spinning) torque
# at a contact to coefficient x normal force, the coefficient combined as r_a mu_b + r_b mu_a
# (btManifoldResult). Against the table (mu 0.8, no rolling friction of its own) 1 mm gives a
# 0.8 mm lever, inside the textbook 0.5-1.5 mm for wood or hard plastic on wood; a lying 2.8 cm
# cylinder rolled at 0.2 m/s then stops after ~0.14 m (with 0 it rolled off the table). The
# spinning lever of a contact patch of radius a is (2/3) mu a: 1 mm for a ~2 mm patch, which a
# sphere or a lying cylinder makes on a table.
DEFAULT_ROLLING_FRICTION = 0.001
DEFAULT_SPINNING_FRICTION = 0.001
# The contact solver (sequential impulses, at most `solver_iterations` sweeps a step) stops
# early once a sweep changed no constraint's velocity by more than sqrt(SOLVER_RESIDUAL)
# (Bullet keeps the largest squared change of a sweep): 3.2 mm/s (rad/s for a joint motor),
# 13 um of motion over a 1/240 s step. pybullet's 1e-7 (0.3 mm/s) is seldom met, so every step
# ran all 50 sweeps; now a settled step stops early and an impact still gets them all. One
# step against 50 full sweeps from the same states of 16 grasp trials (bench/solver.py): the
# fingertip pads' forces differ by at most 0.01 N (they read 0 below 0.05 N), the wrist force
# by 0.02 N (99th percentile, 0.13 N at most; the detectors' thresholds are 2-4 N), joint
# velocities by 0.02 rad/s and objects' by 4 mm/s at most: under what the sensors resolve.
SOLVER_RESIDUAL = 1e-5
Pose = tuple[np.ndarray, np.ndarray]
# A closed DIRECT world's client, kept for the next World of this process (one at a time):
# connecting makes a new physics server (pybullet.connect, 3-9 ms), resetSimulation empties
# the kept one (1 ms) and _configure sets every parameter anew. Byte for byte the same (bench/
# identity.py: every command and every body's and joint's state after each step of 24 grasp
# trials and 6 `mpc run`s, fresh against kept clients). A GUI client is never kept.
_IDLE: list[Any] = []


class BoundClient:
    """pybullet's functions bound to one client id, each bound once.

    BulletClient re-binds (inspect + functools.partial) on every attribute access, a few
    microseconds per call; hot paths (robot, sensors, hands) use this instead. Same API."""

    def __init__(self, client_id: int) -> None:
        self._client = client_id

    def __getattr__(self, name: str) -> Any:
        attribute = getattr(pb, name)
        if callable(attribute):
            attribute = functools.partial(attribute, physicsClientId=self._client)
        setattr(self, name, attribute)
        return attribute


def quat_from_degrees(rpy: Any) -> list[float]:
    """Quaternion [x, y, z, w] from extrinsic XYZ roll, pitch, yaw in degrees."""
    r = np.radians(np.asarray(rpy if rpy is not None else [0, 0, 0], dtype=float))
    return list(pb.getQuaternionFromEuler(r.tolist()))


def load_scene(scene: Mapping[str, Any] | str | Path | None) -> dict[str, Any]:
    """The environment mapping from an ASM environment, an ASM/scene mapping, or a YAML file."""
    if scene is None:
        return {}
    if isinstance(scene, str | Path):
        from mpc.sim.world.scene import load  # bounded, strict and validated: the one scene reader

        scene = load(scene)
    data = dict(scene)
    for key in ("statemachine", "asm"):
        if key in data and isinstance(data[key], Mapping):
            data = dict(data[key])
    if "environment" in data:
        return dict(data["environment"] or {})
    return data


PhysicsCall = tuple[str, tuple[Any, ...], dict[str, Any]]
# The calls that change the simulation (World.log_physics): motor commands, dynamics, resets.
PHYSICS_COMMANDS = ("setJointMotorControl2", "setJointMotorControlArray", "changeDynamics",
                    "changeConstraint", "resetJointState", "resetBasePositionAndOrientation")


def _logged(log: list[PhysicsCall], name: str, real: Callable[..., Any]) -> Callable[..., Any]:
    def call(*args: Any, **kwargs: Any) -> Any:
        log.append((name, args, kwargs))
        return real(*args, **kwargs)

    return call


class World:
    """One deterministic physics world (240 Hz) built from an ASM environment."""

    def __init__(
        self,
        scene: Mapping[str, Any] | str | Path | None = None,
        seed: int = 0,
        gui: bool = False,
        solver_iterations: int = 50,
    ) -> None:
        if not gui and _IDLE:
            self.client = _IDLE.pop()
            self.client.resetSimulation()
        else:
            with _quiet_stdout():
                self.client = BulletClient(connection_mode=pb.GUI if gui else pb.DIRECT)
        self.fast = BoundClient(self.client._client)
        self._gui = gui
        self._step = self.fast.stepSimulation
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.dt = DT
        self.tick = 0
        self.objects: dict[str, int] = {}
        self.obstacles: dict[str, int] = {}
        self.table_id: int | None = None
        self._pre_step: list[Callable[[], None]] = []
        self._post_step: list[Callable[[], None]] = []
        self._configure(solver_iterations)
        self.environment = load_scene(scene)
        self._build(self.environment)

    @property
    def time(self) -> float:
        """Simulated seconds since the world was built."""
        return self.tick * self.dt

    def _configure(self, solver_iterations: int) -> None:
        c = self.client
        c.setAdditionalSearchPath(pybullet_data.getDataPath())
        c.setGravity(0.0, 0.0, -9.81)
        c.setPhysicsEngineParameter(
            fixedTimeStep=self.dt,
            numSolverIterations=solver_iterations,
            solverResidualThreshold=SOLVER_RESIDUAL,
            numSubSteps=0,
            deterministicOverlappingPairs=1,
        )

    def _build(self, env: Mapping[str, Any]) -> None:
        surface = env.get("surface")
        if surface is not None or env.get("objects"):
            self.table_id = self._add_table(surface or {})
        for spec in env.get("obstacles") or []:
            self.obstacles[spec["name"]] = self.add_body(spec, static=spec.get("mass") is None)
        for spec in env.get("objects") or []:
            self.objects[spec["name"]] = self.add_body(spec, static=False)

    def _add_table(self, surface: Mapping[str, Any]) -> int:
        pos = list(surface.get("position", [0.3, 0.5]))[:2]
        size = list(surface.get("size", [1.0, 1.0]))[:2]
        height = float(surface.get("height", 0.0))
        half = [size[0] / 2, size[1] / 2, TABLE_THICKNESS / 2]
        c = self.client
        col = c.createCollisionShape(pb.GEOM_BOX, halfExtents=half)
        vis = c.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=[0.6, 0.45, 0.3, 1])
        body = c.createMultiBody(0.0, col, vis, [pos[0], pos[1], height - half[2]])
        friction = float(surface.get("friction", DEFAULT_FRICTION))
        c.changeDynamics(body, -1, lateralFriction=friction)
        return body

    def add_body(self, spec: Mapping[str, Any], static: bool = False) -> int:
        """Create an object or obstacle from its ASM description; returns the body id."""
        c = self.client
        pos = [float(v) for v in spec.get("position", [0, 0, 0])]
        orn = quat_from_degrees(spec.get("orientation"))
        mass = 0.0 if static else float(spec.get("mass", DEFAULT_MASS))
        if spec.get("shape", "box") == "mesh":
            scale = float(spec.get("scale", 1.0))
            with _quiet_stdout():  # URDF warnings are printed from C; stdout may carry JSON
                body = c.loadURDF(spec["mesh"], pos, orn, globalScaling=scale,
                                  useFixedBase=static)
            if not static and "mass" in spec:
                c.changeDynamics(body, -1, mass=mass)
        else:
            col, vis = self._primitive_shapes(spec)
            body = c.createMultiBody(mass, col, vis, pos, orn)
        c.changeDynamics(
            body,
            -1,
            lateralFriction=float(spec.get("friction", DEFAULT_FRICTION)),
            spinningFriction=float(spec.get("spinning_friction", DEFAULT_SPINNING_FRICTION)),
            rollingFriction=float(spec.get("rolling_friction", DEFAULT_ROLLING_FRICTION)),
            activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING,
        )
        return body

    def _primitive_shapes(self, spec: Mapping[str, Any]) -> tuple[int, int]:
        c = self.client
        shape = spec.get("shape", "box")
        size = [float(v) for v in spec.get("size", [0.05, 0.05, 0.05])]
        rgba = spec.get("color", [0.2, 0.4, 0.8, 1] if spec.get("mass") else [0.5, 0.5, 0.5, 1])
        if shape == "box":
            half = [s / 2 for s in size]
            col = c.createCollisionShape(pb.GEOM_BOX, halfExtents=half)
            vis = c.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=rgba)
        elif shape == "cylinder":
            col = c.createCollisionShape(pb.GEOM_CYLINDER, radius=size[0], height=size[1])
            vis = c.createVisualShape(pb.GEOM_CYLINDER, radius=size[0], length=size[1],
                                      rgbaColor=rgba)
        elif shape == "sphere":
            col = c.createCollisionShape(pb.GEOM_SPHERE, radius=size[0])
            vis = c.createVisualShape(pb.GEOM_SPHERE, radius=size[0], rgbaColor=rgba)
        else:
            raise ValueError(f"unknown object shape {shape!r}")
        return col, vis

    def add_pre_step(self, hook: Callable[[], None]) -> None:
        """Call `hook` right before every physics step (benches time or log the physics here)."""
        self._pre_step.append(hook)

    def add_post_step(self, hook: Callable[[], None]) -> None:
        """Call `hook` after every physics step, in the order added (robots refresh their
        sensors here)."""
        self._post_step.append(hook)

    def log_physics(self, commands: Sequence[str] = PHYSICS_COMMANDS) -> list[PhysicsCall]:
        """From now on, log in order every physics step and every call of `commands` made
        through `fast`, as (name, args, kwargs): replaying the log in a fresh world of the same
        scene and robot gives the same physics. Call it before the robot is built. Returns the
        log, which grows as the world runs."""
        log: list[PhysicsCall] = []
        self.add_pre_step(lambda: log.append(("stepSimulation", (), {})))
        for name in commands:
            setattr(self.fast, name, _logged(log, name, getattr(self.fast, name)))
        return log

    def step(self) -> None:
        """Advance the physics by one tick and refresh every registered sensor."""
        for hook in self._pre_step:
            hook()
        self._step()
        self.tick += 1
        for hook in self._post_step:
            hook()

    def object_pose(self, name: str) -> Pose:
        """Ground-truth pose of an object or obstacle: for traces and tests, never controllers."""
        body = self.objects.get(name, self.obstacles.get(name))
        if body is None:
            raise KeyError(f"no object named {name!r}")
        pos, orn = self.client.getBasePositionAndOrientation(body)
        return np.array(pos), np.array(orn)

    def close(self) -> None:
        """Release the physics client (a DIRECT one is kept, emptied, for the next World of
        this process; see _IDLE); the world is unusable after."""
        client, self.client = self.client, None
        if client is None:
            return
        if not self._gui and not _IDLE and client.isConnected():
            _IDLE.append(client)
            return
        with contextlib.suppress(Exception):
            client.disconnect()

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
