"""Simulation stage: a pure-numpy kinematic chain (FK, Jacobian, damped least-squares IK).

pybullet's calculateInverseKinematics converges poorly for large moves and cannot be iterated
from a seed without resetting the simulated state, so the arm carries its own kinematic model,
read once from the loaded body (joint frames relative to the parent's inertial frame, as pybullet
stores them).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from mpc.sim.world.world import pb


def quat_to_matrix(q: Sequence[float]) -> np.ndarray:
    """3x3 rotation matrix of a quaternion [x, y, z, w]."""
    x, y, z, w = (float(v) for v in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _qmul(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float, float]:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def quat_multiply(a: Sequence[float], b: Sequence[float]) -> np.ndarray:
    """Hamilton product a * b of quaternions [x, y, z, w]."""
    return np.array(_qmul([float(v) for v in a], [float(v) for v in b]))


def rotation_error(target: Sequence[float], current: Sequence[float]) -> np.ndarray:
    """Rotation vector (task frame, rad) that turns `current` into `target`."""
    cx, cy, cz, cw = (float(v) for v in current)
    x, y, z, w = _qmul([float(v) for v in target], (-cx, -cy, -cz, cw))
    if w < 0:
        x, y, z, w = -x, -y, -z, -w
    s = math.sqrt(x * x + y * y + z * z)
    k = 2.0 if s < 1e-9 else 2.0 * math.atan2(s, w) / s
    return np.array([x * k, y * k, z * k])


def _transform(pos: Sequence[float], orn: Sequence[float]) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = np.asarray(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
    t[:3, 3] = pos
    return t


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    x, y, z = axis
    c, s = np.cos(angle), np.sin(angle)
    v = 1 - c
    return np.array([
        [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
        [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
        [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
    ])


def rotation_vector(r_err: np.ndarray) -> np.ndarray:
    """Rotation vector of a rotation matrix."""
    cos = np.clip((np.trace(r_err) - 1) / 2, -1.0, 1.0)
    angle = np.arccos(cos)
    w = np.array([r_err[2, 1] - r_err[1, 2], r_err[0, 2] - r_err[2, 0], r_err[1, 0] - r_err[0, 1]])
    if angle < 1e-6:
        return 0.5 * w
    if np.pi - angle < 1e-4:
        d = np.sqrt(np.maximum((np.diag(r_err) + 1) / 2, 0))
        k = int(np.argmax(d))
        axis = r_err[:, k] + np.eye(3)[:, k]
        return angle * axis / np.linalg.norm(axis)
    return angle * w / (2 * np.sin(angle))


def cross3(a: np.ndarray, b: np.ndarray) -> list[float]:
    """a x b of two 3-vectors as plain floats: np.cross's own products and differences
    (a1 b2 - a2 b1, ...), so the same bits, without its ~5 us of array handling."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return [a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0]


def _axis_error(current: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Rotation vector turning the unit axis `current` onto `target`."""
    cross = np.array(cross3(current, target))
    s = float(np.linalg.norm(cross))
    angle = float(np.arctan2(s, float(np.dot(current, target))))
    if s < 1e-12:
        return np.zeros(3) if angle < 1.0 else np.array([np.pi, 0.0, 0.0])
    return cross * (angle / s)


_EYE = {3: np.eye(3), 6: np.eye(6)}  # the IK's damping terms (position only, full pose)


class Chain:
    """The serial chain from the robot base to one link, over the given arm joints."""

    def __init__(self, client: Any, body: int, link: int, arm_joints: Sequence[int],
                 tool: tuple[Sequence[float], Sequence[float] | None] | None = None) -> None:
        """`tool`: (xyz, quaternion or None) of the chain's end frame in the link frame."""
        self.arm = list(arm_joints)
        self.tool = None if tool is None or tool[1] is None else _transform(tool[0], tool[1])
        path = []
        j = link
        while j >= 0:
            path.append(j)
            j = client.getJointInfo(body, j)[16]
        path.reverse()
        self.steps: list[tuple[np.ndarray, int, np.ndarray, int, np.ndarray]] = []
        self._types = [pb.JOINT_REVOLUTE] * len(self.arm)
        for j in path:
            info = client.getJointInfo(body, j)
            dyn = client.getDynamicsInfo(body, j)
            var = self.arm.index(j) if j in self.arm else -1
            if var >= 0:
                self._types[var] = info[2]
            # pybullet reports the joint frame relative to the parent's inertial frame, with the
            # rotation as the conjugate of the URDF origin's (checked against getLinkState)
            orn = (-info[15][0], -info[15][1], -info[15][2], info[15][3])
            self.steps.append((_transform(info[14], orn), info[2],
                               np.asarray(info[13], float), var, _transform(dyn[3], dyn[4])))
        base_pos, base_orn = client.getBasePositionAndOrientation(body)
        self.base = _transform(base_pos, base_orn)

    def forward(self, q: Sequence[float]) -> tuple[np.ndarray, list[tuple[np.ndarray, np.ndarray]]]:
        """World transform of the chain's link frame and the arm joints' (origin, axis).

        Joints not in the arm (e.g. a fixed-value finger) are taken at 0."""
        t = self.base
        axes: list[tuple[np.ndarray, np.ndarray]] = [(np.zeros(3), np.zeros(3))] * len(self.arm)
        last = len(self.steps) - 1
        for k, (t_pf, jtype, axis, var, inertial) in enumerate(self.steps):
            t = t @ t_pf
            if var >= 0:
                axes[var] = (t[:3, 3].copy(), t[:3, :3] @ axis)
                motion = np.eye(4)
                if jtype == pb.JOINT_REVOLUTE:
                    motion[:3, :3] = _axis_rotation(axis, q[var])
                elif jtype == pb.JOINT_PRISMATIC:
                    motion[:3, 3] = axis * q[var]
                t = t @ motion
            if k < last:
                t = t @ inertial
        if self.tool is not None:
            t = t @ self.tool
        return t, axes

    def jacobian(self, q: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
        """Tool transform and 6 x n geometric Jacobian at q."""
        t, axes = self.forward(q)
        p = t[:3, 3]
        jac = np.zeros((6, len(self.arm)))
        for i, (origin, axis) in enumerate(axes):
            if self._types[i] == pb.JOINT_PRISMATIC:
                jac[:3, i] = axis
            else:
                jac[:3, i] = cross3(axis, p - origin)
                jac[3:, i] = axis
        return t, jac

    def ik(self, position: Sequence[float], rotation: np.ndarray | None, seed: Sequence[float],
           lower: np.ndarray, upper: np.ndarray, *, iterations: int = 200,
           tolerance: float = 1e-5, free_yaw: bool = False,
           stall: int | None = None) -> tuple[np.ndarray, float]:
        """Damped least-squares IK from `seed`; returns (q, residual) with q within limits.
        With `free_yaw` only the z axis of `rotation` counts (any turn about it will do); with
        `stall`, give up once the residual has not dropped by 1 % in that many iterations."""
        q = np.clip(np.asarray(seed, float), lower, upper)
        target = np.asarray(position, float)
        err = best = np.inf
        since = 0
        for _ in range(iterations):
            t, jac = self.jacobian(q)
            e = np.zeros(6)
            e[:3] = target - t[:3, 3]
            if rotation is not None and free_yaw:
                e[3:] = _axis_error(t[:3, 2], rotation[:, 2])
            elif rotation is not None:
                e[3:] = rotation_vector(rotation @ t[:3, :3].T)
            else:
                jac = jac[:3]
                e = e[:3]
            err = float(np.linalg.norm(e))
            if err < tolerance:
                break
            if stall is not None:
                if err < 0.99 * best:
                    best, since = err, 0
                else:
                    since += 1
                    if since >= stall:
                        break
            lam = 0.05 if err > 0.05 else 0.01
            dq = jac.T @ np.linalg.solve(jac @ jac.T + lam**2 * _EYE[len(e)], e)
            step = np.max(np.abs(dq))
            if step > 0.3:
                dq *= 0.3 / step
            q = np.clip(q + dq, lower, upper)
        return q, err
