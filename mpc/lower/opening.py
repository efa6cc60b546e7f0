"""Lowering: an object's width across the hand against how far the hand opens (MPC350, MPC507).

A grasp closes the hand's fingers along its closing axis (`hand.closing_axis`, tool frame) at
the roll the factory chose (approach.grasp_pose). The object's extent along that direction,
from its shape, size and orientation, must pass between the opposing pads of the open hand:
the pads in the preshape the grasp arrives in (`jaws.open_shape`), measured in the robot model
where the grasp holds the object (`reach.held_faces`: their collision surfaces within the last
PAD_REACH of the pads along the approach, the stretch approach.tips_in puts on the object's
faces), give the opening between the two sides of each `hand.opposition` group along the
closing axis. For parallel jaws that is their stroke at the pads' faces (the Panda 77.7 mm
between its finger meshes' inner faces, the Melfa's PG-70 68 mm, the iiwa's WSG-50 tips
115.4 mm at 0.3 rad, where they lean out); for pincers the gap between their tips (pybullet's
PR2 gripper on the iiwa 106.0 mm, r2d2's on the xArm6 128.9 mm: their pads' boxes, which span
from the pivots, said 8.2 mm or nothing); for a three-finger hand the span between its
opposing pads in the preshape (the BH8-282's F3 and F1/F2, 187.6 mm). The pads' boxes
(`reach.pad_boxes`) are pybullet's, a mesh's ~3 mm a side larger than its surface: they gave
the Panda 71.7 mm. Wider than that is an error (MPC350:
the hand lands on the object); narrower but with less clearance a side than the approach
needs is a warning (MPC507: `clearance_needed`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from mpc.asm.model import EnvObject
from mpc.diagnostics import TIGHT_OPENING, TOO_WIDE, Diagnostic
from mpc.lower import geometry

if TYPE_CHECKING:
    from mpc.lower.params import Build

Vec = tuple[float, float, float]


def extent_across(obj: EnvObject, direction: Sequence[float]) -> float | None:
    """The object's full extent (m) along the task-frame `direction`, its orientation (roll,
    pitch, yaw) included: a box's projection, a cylinder's (its axis the object's z), a
    sphere's diameter; None for a mesh or an object without a size."""
    size = [float(v) for v in (obj.data.get("size") or ())]
    return geometry.extent_turned(obj.shape, size, obj.orientation, direction)


def opening(embodiment: Any, shape: str, towards: str | None = None,
            fraction: float = 0.0) -> float | None:
    """How far apart (m) the hand's opposing pads are along its closing axis in `shape` (or
    `fraction` of the way to `towards`), where the grasp holds the object (reach.held_faces,
    the stretch set by `shape`): of each `hand.opposition` group, the gap between its two
    sides' pads (each side the span of its pads' faces there), the widest group's; None
    without the model, pads or a separating group (a group whose sides sit side by side across
    the axis, the BH8-282's F1 and F2 at spread 0, separates nothing along it)."""
    from mpc.lower import reach

    hand = embodiment.data["hand"]
    u = geometry._norm(hand.get("closing_axis") or (0.0, 1.0, 0.0))
    faces = reach.held_faces(embodiment, shape, u, towards, fraction)
    best: float | None = None
    for group in hand.get("opposition") or ():
        spans = []
        for side in group.get("sides") or ():
            parts = [faces[f] for f in side if f in faces]
            if parts:
                spans.append((min(p[0] for p in parts), max(p[1] for p in parts)))
        if len(spans) != 2:
            continue
        (a0, a1), (b0, b1) = spans
        gap = max(b0 - a1, a0 - b1)
        if gap > 0.0 and (best is None or gap > best):
            best = gap
    return best


def clearance_needed(embodiment: Any, margin: float) -> tuple[float, str]:
    """The clearance (m) a side between the open hand's pads and the object's faces that the
    approach needs, and where it comes from. A hand whose grasp opens its preshape to a
    pregrasp size (Table 3; the three-finger grasps) opens it to the object's width plus
    `margin` a side (params.PREGRASP_MARGIN), the lowering's own margin: less opening leaves the pads less
    than a finger from the faces, where a pad landing on an edge is what the margin guards
    against. Parallel jaws have no such parameter: their stroke is fixed, and the hand comes
    down where the move put it, within the move controller's `position_tolerance` (5 mm on
    every shipped robot) of the stand-off, so a pad clear of the face by less than that may
    land on the object."""
    grasp = embodiment.primitive("grasp") or {}
    if "pregrasp_size" in (grasp.get("parameters") or ()):
        return margin, "the pregrasp margin (a finger's width, PREGRASP_MARGIN)"
    move = embodiment.primitive("move") or {}
    ctrl = (embodiment.data.get("controllers") or {}).get(move.get("controller") or "", {})
    tol = float((ctrl.get("defaults") or {}).get("position_tolerance", 0.005))
    return tol, "the move's position tolerance"


def _fits_elsewhere(obj: EnvObject, span: float) -> list[str]:
    """The approaches (from above, the four horizontal ones) across which `obj` is narrower
    than `span` (the hand's opening), as text; reach is not checked (MPC503 does)."""
    out = []
    up = (0.0, 0.0, 1.0)
    yaw = geometry._yaw_axis(obj.orientation[2])
    widths = [extent_across(obj, d) for d in (yaw, geometry._cross(up, yaw))]
    if tuple(obj.approach) != geometry.TOP and any(w is not None and w < span for w in widths):
        out.append("0 0 -1 (from above)")  # the factory closes across the narrower extent
    for a in geometry.SIDES:
        width = extent_across(obj, geometry._cross(up, a))
        if width is not None and width < span and tuple(obj.approach) != a:
            out.append(" ".join(f"{v:g}" for v in a))
    return out


def _vec(v: Sequence[float]) -> str:
    return ", ".join(f"{round(float(c), 3):g}" for c in v)


def check_opening(b: Build, obj: EnvObject | None, quat: Sequence[float] | None,
                  shape: str | None, margin: float) -> None:
    """MPC350 when `obj` is wider across the hand's closing direction (the tool orientation
    `quat`, the grasp's) than the hand opens in the grasp's preshape (`shape`,
    jaws.open_shape), MPC507 when it fits with less than `clearance_needed` a side
    (`margin`: params.PREGRASP_MARGIN); at the object's span. Nothing without the robot
    model (an ASM that describes no objects), a size (meshes) or a separating pad pair."""
    if obj is None or quat is None or shape is None or not b.kinematic:
        return
    span = opening(b.embodiment, shape)
    axis = b.embodiment.data["hand"].get("closing_axis") or (0.0, 1.0, 0.0)
    closing = geometry._closing_of(quat, geometry._unit(axis))
    width = extent_across(obj, closing)
    if span is None or width is None:
        return
    emb = b.embodiment.name
    what = (f"in {b.where}, '{obj.name}' is {width * 1000:.1f} mm across {emb}'s hand (along "
            f"{_vec(closing)}, task frame: its approach {_vec(obj.approach)} at the roll the "
            f"compiler chose) and the pads open to {span * 1000:.1f} mm in '{shape}' (the robot "
            "model)")
    if width >= span:
        others = _fits_elsewhere(obj, span)
        where = (": it is narrower across the hand with the approach " + " or ".join(others)
                 if others else "")
        b.diagnostics.append(Diagnostic(
            TOO_WIDE, what + ": the hand would land on it", obj.span,
            f"give '{obj.name}' another approach or yaw{where}; or grasp a smaller object "
            f"(under {span * 1000:.0f} mm across), or compile for a robot whose hand opens "
            "wider (`mpc targets --task FILE`)"))
        return
    need, why = clearance_needed(b.embodiment, margin)
    side = 0.5 * (span - width)
    if side < need:
        b.diagnostics.append(Diagnostic(
            TIGHT_OPENING, what + f": {side * 1000:.1f} mm a side, less than the "
            f"{need * 1000:.0f} mm the approach needs ({why})", obj.span,
            f"grasp '{obj.name}' across a narrower extent (another approach or yaw), give it "
            "its measured size and position, or compile for a robot whose hand opens wider"))
