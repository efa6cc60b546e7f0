"""opening.opening is measured where a grasp holds the object (reach.held_faces): between the
pads' collision surfaces within the last PAD_REACH of the open hand along the approach, not
between the pads' axis-aligned boxes (pybullet's, a mesh's a few mm larger than its surface; a
pincer's spanning its pivot). Checked against the physics' own test: a box as deep as that
stretch, as long as the hand, centred between the faces, touches no pad when 1 mm narrower
than the opening and a pad when 1 mm wider."""

from __future__ import annotations

import math

import pybullet as pb
import pytest

from mpc.lower import geometry, opening, reach
from mpc.lower.approach import PAD_REACH
from mpc.lower.embodiment import Embodiment, list_embodiments, require


def touches(emb: Embodiment, shape: str, width: float) -> bool:
    """Whether a box `width` wide along the closing axis, centred between the pads' held
    faces, over the pads' last PAD_REACH along tool z, touches a pad of the hand in `shape`."""
    p = reach.probe(emb)
    assert p is not None
    hand, robot = p.robot.hand, p.robot
    c, body = robot.client, robot.id
    u = geometry._norm(emb.data["hand"].get("closing_axis") or (0.0, 1.0, 0.0))
    faces = reach.held_faces(emb, shape, u)
    lows = sorted(faces.values())
    centre = 0.5 * (lows[0][1] + lows[-1][0])  # midway between the outermost pair's faces
    deepest = max(high[2] for _, high in p.pad_boxes(shape).values())
    p._set_fingers(hand.joints, hand.shape_targets(shape))
    pos, orn = robot.tool_pose()
    base = c.getBasePositionAndOrientation(body)
    c.resetBasePositionAndOrientation(body, *pb.multiplyTransforms(*pb.invertTransform(pos, orn),
                                                                   *base))
    half = [0.5 * width, 0.2, 0.5 * PAD_REACH]
    yaw = pb.getQuaternionFromEuler([0.0, 0.0, math.atan2(u[1], u[0])])
    box = c.createMultiBody(0.0, c.createCollisionShape(pb.GEOM_BOX, halfExtents=half), -1,
                            [centre * u[0], centre * u[1], deepest - 0.5 * PAD_REACH], yaw)
    try:
        return any(cp[8] <= 0.0 for group in hand.pad_groups for link in group
                   for cp in c.getClosestPoints(body, box, 0.0, linkIndexA=link))
    finally:
        c.removeBody(box)
        c.resetBasePositionAndOrientation(body, *base)
        p._set_fingers(hand.joints, hand.shape_targets("open"))


def test_the_held_stretch_is_the_pads_reach() -> None:
    assert reach.HELD_STRETCH == PAD_REACH


@pytest.mark.parametrize("target", [t for t in list_embodiments() if t != "uji"])
def test_the_opening_is_the_gap_the_physics_leaves_between_the_pads(target: str) -> None:
    emb = require(target)
    span = opening.opening(emb, "parallel_preshape")
    assert span is not None
    assert not touches(emb, "parallel_preshape", span - 0.001), (target, span)
    assert touches(emb, "parallel_preshape", span + 0.001), (target, span)


def test_the_shipped_openings() -> None:
    """The figures README and opening.py quote (mm): Panda 77.7 (its finger mesh's inner faces
    are parallel; its pybullet box reached 3 mm further in a side: 71.7 then), Melfa 68.0 (box
    pads: unchanged), iiwa 115.4 (the WSG-50's tips at 0.3 rad lean out: 100.9 between their
    boxes' upper ends). (uji: 187.6 in its cylindrical preshape, 185.6 between boxes; not
    pinned here, its hand model is being replaced.)"""
    got = {t: round(1000 * (opening.opening(require(t), s) or 0.0), 1) for t, s in (
        ("panda", "parallel_preshape"), ("melfa", "parallel_preshape"),
        ("iiwa", "parallel_preshape"))}
    assert got == {"panda": 77.7, "melfa": 68.0, "iiwa": 115.4}
