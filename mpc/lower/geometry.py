"""Lowering: task-frame geometry for the factory (quaternions [x, y, z, w], pybullet order)."""

from __future__ import annotations

import math
from collections.abc import Sequence

Vec = tuple[float, float, float]


def _round(values: Sequence[float]) -> list[float]:
    # Rounded so that bundles are stable across platforms and free of -0.0.
    return [round(v, 9) + 0.0 for v in values]


def quat_from_euler_deg(rpy: Sequence[float]) -> list[float]:
    """Extrinsic XYZ roll, pitch, yaw in degrees -> [x, y, z, w] (as p.getQuaternionFromEuler)."""
    r, p, y = (math.radians(a) / 2.0 for a in rpy)
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return _round((
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ))


def _norm(v: Sequence[float]) -> Vec:
    n = math.sqrt(sum(c * c for c in v))
    if n < 1e-12:
        return (0.0, 0.0, -1.0)
    return (v[0] / n, v[1] / n, v[2] / n)


def _cross(a: Vec, b: Vec) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _yaw_axis(yaw_deg: float) -> Vec:
    return (math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg)), 0.0)


def approach_quat(approach: Sequence[float], yaw_deg: float = 0.0) -> list[float]:
    """The tool orientation whose z axis is `approach`, its x axis as near the object's yaw axis."""
    z = _norm(approach)
    for hint in (_yaw_axis(yaw_deg), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)):
        x = tuple(h - _dot(hint, z) * c for h, c in zip(hint, z, strict=True))
        if math.sqrt(_dot(x, x)) > 1e-6:  # type: ignore[arg-type]
            break
    xn = _norm(x)
    y = _cross(z, xn)
    return _round(_matrix_quat((xn, y, z)))


def _matrix_quat(cols: tuple[Vec, Vec, Vec]) -> tuple[float, float, float, float]:
    """Rotation matrix given by its columns -> [x, y, z, w] (Shepperd's method)."""
    (m00, m10, m20), (m01, m11, m21), (m02, m12, m22) = cols
    trace = m00 + m11 + m22
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = ((m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25 * s)
    elif m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        q = (0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    elif m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        q = ((m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        q = ((m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s)
    if q[3] < 0:  # one canonical sign
        q = (-q[0], -q[1], -q[2], -q[3])
    return q


def stand_off(position: Sequence[float], approach: Sequence[float], distance: float) -> list[float]:
    """The point `distance` back from `position` against the approach direction."""
    a = _norm(approach)
    return _round([position[i] - a[i] * distance for i in range(3)])


def outside(position: Sequence[float], low: Sequence[float], high: Sequence[float]) -> list[str]:
    """Why `position` lies outside the box [low, high] (empty when inside)."""
    out = []
    for axis, v, lo, hi in zip("xyz", position, low, high, strict=True):
        if v < lo - 1e-9:
            out.append(f"{axis} {v:g} < {lo:g}")
        elif v > hi + 1e-9:
            out.append(f"{axis} {v:g} > {hi:g}")
    return out


def vec(values: Sequence[float]) -> list[float]:
    return _round([float(v) for v in values])
