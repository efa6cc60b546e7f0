"""Frames shared by the stages: an object's axes in the task frame from its orientation.

Neutral ground for the check stage (`mpc.check.paths`, which must not import `mpc.lower`: it
runs in `mpc validate`) and the lowering (`mpc.lower.geometry`); the world places bodies by the
same rule (`quat_from_euler_deg`: roll, pitch, yaw in degrees, extrinsic x, y, z)."""

from __future__ import annotations

import math
from collections.abc import Sequence

Vec = tuple[float, float, float]


def object_axes(orientation: Sequence[float]) -> tuple[Vec, Vec, Vec]:
    """The task-frame directions of an object's x, y and z axes for its roll, pitch, yaw
    (degrees, extrinsic XYZ as `quat_from_euler_deg`): the columns of Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = (math.radians(float(a)) for a in orientation)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return ((cy * cp, sy * cp, -sp),
            (cy * sp * sr - sy * cr, sy * sp * sr + cy * cr, cp * sr),
            (cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr))
