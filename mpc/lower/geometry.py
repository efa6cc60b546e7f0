"""Lowering: task-frame geometry for the factory (quaternions [x, y, z, w], pybullet order)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from mpc.frames import object_axes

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


# --- the grasp frame: the hand's roll about the approach axis (docs/DESIGN.md, Frames) ---------

# the four horizontal approaches and the one from above (the compiler's hints name them)
SIDES = ((1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0))
TOP = (0.0, 0.0, -1.0)
TOP_APPROACH = 0.7  # |approach z| at or above this: a grasp from above (within about 45 degrees)
VERTICAL = 0.999  # |a_z| of a vertical approach (cos 2.6 degrees)
TIE = 1e-3  # m: horizontal extents closer than this are equal (a square box, a cylinder)


def from_above(approach: Sequence[float]) -> bool:
    """Whether `approach` is a grasp from above (|z| >= TOP_APPROACH)."""
    return abs(_norm(approach)[2]) >= TOP_APPROACH


def vertical(approach: Sequence[float]) -> bool:
    """Whether `approach` is straight down or up (within about 2.6 degrees): the tool-down
    reach the workspace boxes describe. Any other approach, tilted from above included, needs
    the arm's kinematics to know it reaches and clears the surface."""
    return abs(_norm(approach)[2]) >= VERTICAL


def _unit(v: Sequence[float]) -> Vec:
    n = math.sqrt(sum(c * c for c in v))
    return (v[0] / n, v[1] / n, v[2] / n)


def _frame_quat(approach: Vec, closing: Vec, axis: Vec) -> list[float]:
    """The tool orientation whose z axis is `approach` and whose tool-frame `axis` (the hand's
    closing axis, in the tool's xy plane) lies along the task-frame `closing` direction."""
    side = _cross(approach, closing)  # the task direction of the tool axis z x `axis`
    tool_side = _cross((0.0, 0.0, 1.0), axis)
    cols = []
    for e in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)):  # R e = sum of images
        a, b, c = _dot(e, axis), _dot(e, tool_side), e[2]
        cols.append(tuple(a * closing[i] + b * side[i] + c * approach[i] for i in range(3)))
    return _round(_matrix_quat((cols[0], cols[1], cols[2])))  # type: ignore[arg-type]


def _closing_of(quat: Sequence[float], axis: Vec) -> Vec:
    """The task-frame direction of the tool-frame `axis` for the orientation `quat`."""
    x, y, z, w = quat
    rot = ((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
           (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
           (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)))
    return (_dot(rot[0], axis), _dot(rot[1], axis), _dot(rot[2], axis))


def grasp_orientations(approach: Sequence[float], yaw_deg: float,
                       extents: tuple[float, float] | None,
                       closing_axis: Sequence[float]) -> list[list[float]]:
    """The tool orientations for approaching an object along `approach`, best first.

    The roll about the approach axis puts the hand's closing axis (`closing_axis`, tool frame)
    along the direction the object is to be grasped across:
    - straight down (|approach z| >= VERTICAL): across the narrower of the object's horizontal
      extents (`extents`: along its yaw axis and across it; None or equal: today's roll, the
      tool x axis along the object's yaw axis, the one candidate);
    - from the side or tilted (tilted from above included: |approach z| < VERTICAL):
      horizontally, across the approach (z x approach): a jaw below the object would meet the
      surface it stands on, and a vertical object's faces push back horizontally, so jaws
      closing along a tilted direction squeeze it down into the surface on one side and slide
      up it on the other (at 45 degrees the closing direction of a grasp from above lay in the
      approach's vertical plane, 45 degrees from the horizontal: the Panda's lower jaw reached
      8 mm into the table beside a 4.5 cm cube).
    The closing direction and its opposite give the same grasp with the wrist turned half a
    turn: both are returned and the caller keeps the one nearer the arm's home posture."""
    a = _norm(approach)
    axis = _unit(closing_axis)
    if vertical(a):
        current = approach_quat(a, yaw_deg)
        if extents is None or abs(extents[0] - extents[1]) <= TIE:
            return [current]
        along_yaw = _yaw_axis(yaw_deg)
        across_yaw = _cross((0.0, 0.0, 1.0), along_yaw)
        narrow = along_yaw if extents[0] < extents[1] else across_yaw
        wanted = tuple(n - _dot(narrow, a) * c for n, c in zip(narrow, a, strict=True))
        if abs(_dot(_unit(wanted), _closing_of(current, axis))) > 0.5:
            return [current]  # today's roll already closes across the narrower extent
        closing = _unit(wanted)
    else:
        closing = _unit(_cross((0.0, 0.0, 1.0), a))
    flipped = (-closing[0], -closing[1], -closing[2])
    return [_frame_quat(a, closing, axis), _frame_quat(a, flipped, axis)]


def horizontal_extents(shape: str, size: Sequence[float],
                       orientation: Sequence[float] | None = None) -> tuple[float, float] | None:
    """An object's extents along its yaw axis and across it (None when unknown: meshes).

    `orientation` (roll, pitch, yaw degrees) for an object lying tilted: its extents along
    those two horizontal directions are then its rotated shape's (`extent_along`), so a
    cylinder lying on its side is as long as its height along its axis and 2 r across it."""
    if orientation is not None and any(orientation[:2]):
        yaw = float(orientation[2])
        along, across = _yaw_axis(yaw), _cross((0.0, 0.0, 1.0), _yaw_axis(yaw))
        halves = [extent_along(shape, size, yaw, d, orientation) for d in (along, across)]
        if halves[0] is None or halves[1] is None:
            return None
        return 2.0 * halves[0], 2.0 * halves[1]
    if shape == "box" and len(size) >= 2:
        return float(size[0]), float(size[1])
    if shape in ("cylinder", "sphere") and size:
        return 2.0 * float(size[0]), 2.0 * float(size[0])
    return None


def extent_turned(shape: str, size: Sequence[float], orientation: Sequence[float],
                  direction: Sequence[float]) -> float | None:
    """The object's full extent (m) along the task-frame `direction` at its roll, pitch, yaw
    (degrees, `object_axes`): a box's sizes projected along its own axes, a cylinder's height
    along its axis (the object's z) plus its diameter across it, a sphere's diameter; None for
    a mesh or a size too short for the shape."""
    d = _norm(direction)
    ax, ay, az = object_axes(orientation)
    if shape == "box" and len(size) >= 3:
        return sum(abs(_dot(d, e)) * float(s) for e, s in zip((ax, ay, az), size[:3], strict=True))
    if shape == "cylinder" and len(size) >= 2:
        c = _dot(d, az)
        return abs(c) * float(size[1]) + 2.0 * math.sqrt(max(1.0 - c * c, 0.0)) * float(size[0])
    if shape == "sphere" and size:
        return 2.0 * float(size[0])
    return None


def extent_along(shape: str, size: Sequence[float], yaw_deg: float,
                 direction: Sequence[float],
                 orientation: Sequence[float] | None = None) -> float | None:
    """Half the object's extent along `direction` (m) for a box, cylinder or sphere of yaw
    `yaw_deg`, upright, or turned by `orientation` (roll, pitch, yaw degrees; it overrides
    `yaw_deg` where it tilts the object): a box's half sizes projected on `direction` along
    its own axes, a cylinder's half height along its axis plus its radius across it. A
    cylinder lying on its side (roll 90) is r high, not half its length: the lowering planned
    the jaws' descent 2.5 cm above a lying 10 cm can and they met it there. None when
    unknown (meshes)."""
    d = _norm(direction)
    if orientation is not None and any(orientation[:2]) and shape in ("box", "cylinder"):
        full = extent_turned(shape, size, orientation, d)
        return None if full is None else 0.5 * full
    if shape == "box" and len(size) >= 3:
        u, v = _yaw_axis(yaw_deg), _cross((0.0, 0.0, 1.0), _yaw_axis(yaw_deg))
        return 0.5 * (abs(_dot(d, u)) * size[0] + abs(_dot(d, v)) * size[1] + abs(d[2]) * size[2])
    if shape == "cylinder" and len(size) >= 2:
        return abs(d[2]) * 0.5 * float(size[1]) + math.sqrt(max(1.0 - d[2] * d[2], 0.0)) * size[0]
    if shape == "sphere" and size:
        return float(size[0])
    return None
