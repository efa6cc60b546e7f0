"""Simulation stage: motion helpers shared by arm controllers (profiles, ramps, Cartesian servo,
twists in the task and tool frames)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mpc.sim.robot.kinematics import quat_to_matrix, rotation_error
from mpc.sim.robot.robot import Robot

AXES = {"x": 0, "y": 1, "z": 2}


def min_jerk(tau: float) -> tuple[float, float]:
    """Minimum-jerk time scaling s(tau) and ds/dtau for tau in [0, 1]."""
    t = min(max(tau, 0.0), 1.0)
    return 10 * t**3 - 15 * t**4 + 6 * t**5, 30 * t**2 - 60 * t**3 + 30 * t**4


def min_jerk_duration(distance: float, v_max: float, a_max: float, floor: float = 0.1) -> float:
    """Shortest minimum-jerk duration respecting peak speed and acceleration limits."""
    d = abs(distance)
    if d <= 0:
        return floor
    t_v = 1.875 * d / max(v_max, 1e-6)
    t_a = np.sqrt(5.7735 * d / max(a_max, 1e-6))
    return float(max(t_v, t_a, floor))


@dataclass
class CartesianLine:
    """A straight tool line with a min-jerk profile; orientation by slerp."""

    p0: np.ndarray
    p1: np.ndarray
    q0: np.ndarray
    q1: np.ndarray
    duration: float

    @classmethod
    def plan(cls, p0: Sequence[float], p1: Sequence[float], q0: Sequence[float],
             q1: Sequence[float], *, v_max: float, w_max: float, a_max: float) -> CartesianLine:
        """The line from pose 0 to pose 1 under the speed and acceleration limits."""
        p0a, p1a = np.asarray(p0, float), np.asarray(p1, float)
        angle = float(np.linalg.norm(rotation_error(q1, q0)))
        t = max(min_jerk_duration(float(np.linalg.norm(p1a - p0a)), v_max, a_max),
                min_jerk_duration(angle, w_max, 4 * w_max))
        return cls(p0a, p1a, np.asarray(q0, float), np.asarray(q1, float), t)

    def __post_init__(self) -> None:
        self.rotation = rotation_error(self.q1, self.q0)
        self.delta = self.p1 - self.p0
        q0, q1 = self.q0, self.q1
        if float(q0 @ q1) < 0:
            q1 = -q1
        self._theta = float(np.arccos(min(1.0, float(q0 @ q1))))
        self._q1 = q1

    def _slerp(self, s: float) -> np.ndarray:
        th = self._theta
        if th < 1e-3:
            return self.q1
        return (np.sin((1 - s) * th) * self.q0 + np.sin(s * th) * self._q1) / np.sin(th)

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Reference position, quaternion, linear and angular feed-forward velocity at t."""
        s, ds = min_jerk(t / self.duration)
        ds /= self.duration
        return self.p0 + s * self.delta, self._slerp(s), ds * self.delta, ds * self.rotation


@dataclass
class JointPath:
    """A synchronised min-jerk joint-space move."""

    q0: np.ndarray
    q1: np.ndarray
    duration: float

    @classmethod
    def plan(cls, q0: np.ndarray, q1: np.ndarray, qd_max: np.ndarray,
             floor: float = 0.2) -> JointPath:
        """Duration set by the slowest joint (peak speed qd_max, peak accel 4 qd_max / s)."""
        t = max(min_jerk_duration(float(d), float(v), 4 * float(v), floor)
                for d, v in zip(q1 - q0, qd_max, strict=True))
        return cls(q0.copy(), q1.copy(), t)

    def __post_init__(self) -> None:
        self.delta = self.q1 - self.q0

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Reference joint positions and velocities at t."""
        s, ds = min_jerk(t / self.duration)
        return self.q0 + s * self.delta, (ds / self.duration) * self.delta

    def velocity_command(self, t: float, q: np.ndarray, lead: float, gain: float) -> np.ndarray:
        """Feed-forward velocity `lead` s ahead plus P feedback on the position at t."""
        s, _ = min_jerk(t / self.duration)
        _, ds = min_jerk((t + lead) / self.duration)
        return (ds / self.duration + gain * s) * self.delta + gain * (self.q0 - q)


def servo_twist(robot: Robot, pos: np.ndarray, quat: np.ndarray, *,
                vel: np.ndarray | None = None, omega: np.ndarray | None = None,
                kp: float = 6.0, kr: float = 6.0,
                fixed_axes: Sequence[str] = (), hold_quat: np.ndarray | None = None,
                v_max: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The tool twist that tracks a Cartesian reference (feed-forward plus P feedback).

    Rotation about each of `fixed_axes` (task frame) is servoed to `hold_quat` instead."""
    p, q = robot.tool_pose()
    v = kp * (pos - p) + (0 if vel is None else vel)
    w = kr * rotation_error(quat, q) + (0 if omega is None else omega)
    if fixed_axes and hold_quat is not None:
        hold = rotation_error(hold_quat, q)
        for name in fixed_axes:
            k = AXES[name]
            w[k] = kr * hold[k]
    if v_max is not None:
        n = float(np.linalg.norm(v))
        if n > v_max:
            v = v * (v_max / n)
    return v, w


def pose_error(robot: Robot, pos: np.ndarray, quat: np.ndarray | None) -> tuple[float, float]:
    """Position (m) and orientation (rad) distance of the tool from a pose."""
    p, q = robot.tool_pose()
    angle = 0.0 if quat is None else float(np.linalg.norm(rotation_error(quat, q)))
    return float(np.linalg.norm(pos - p)), angle


def force_norm(robot: Robot) -> float:
    """Norm of the tared wrist force (0 without a wrist F/T)."""
    w = robot.wrist_wrench()
    return 0.0 if w is None else float(np.linalg.norm(w[:3]))


class Ramp:
    """Acceleration-limited linear velocity: a velocity step would shake the hand and the wrist
    F/T would read its inertia (1.3 kg at 7 m/s^2 is 9 N) as a contact."""

    def __init__(self, accel: float, dt: float) -> None:
        self.dv = float(accel) * dt
        self.v = np.zeros(3)

    def __call__(self, target: np.ndarray) -> np.ndarray:
        """The next command, at most `accel` m/s^2 away from the last one."""
        self.v = self.v + np.clip(np.asarray(target, float) - self.v, -self.dv, self.dv)
        return self.v


def task_twist(robot: Robot, v_task: np.ndarray, hold_quat: np.ndarray, kr: float = 4.0) -> None:
    """Command a task-frame linear velocity while servoing the orientation to `hold_quat`."""
    _, quat = robot.tool_pose()
    robot.set_tool_velocity(v_task, kr * rotation_error(hold_quat, quat))


def tool_twist(robot: Robot, v_tool: np.ndarray, hold_quat: np.ndarray, kr: float = 4.0) -> None:
    """Command a tool-frame linear velocity while servoing the orientation to `hold_quat`."""
    _, quat = robot.tool_pose()
    robot.set_tool_velocity(quat_to_matrix(quat) @ v_tool, kr * rotation_error(hold_quat, quat))


def to_tool(robot: Robot, point: np.ndarray) -> np.ndarray:
    """A task-frame point in tool coordinates."""
    pos, quat = robot.tool_pose()
    return quat_to_matrix(quat).T @ (np.asarray(point, float) - pos)
