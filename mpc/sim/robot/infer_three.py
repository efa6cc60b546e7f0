"""Simulation stage: a starting description of a three-finger hand (the `three_finger` kind)
for `mpc embodiment init`: the fingers and their pads, the spread joint, open, closed and
preshape targets, the opposition and the tool frame, found on the model loaded alone."""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mpc.sim.robot.probe import Joint, Probe, rpy_degrees, snap_axis

PRESHAPE = 0.25  # of each curl joint's travel from open to closed: the starting preshape
SPREAD_APART = 120.0  # degrees about the approach between neighbouring fingertips (spherical)
HINT = ("write the hand by hand from embodiments/uji.yaml: kind three_finger, joints, fingers "
        "{NAME: {joints: [proximal, distal], pad: LINK}}, spread {joint, mirror}, opposition "
        "and shapes (docs/DESIGN.md, 'Embodiment description')")


class ThreeFingerError(ValueError):
    """A hand of three fingers this module cannot describe (`hint` says what to write)."""


@dataclass
class ThreeHand:
    joints: list[str]
    pads: list[str]
    fingers: dict[str, dict[str, Any]]
    spread: dict[str, str]
    shapes: dict[str, list[float]]
    opposition: list[dict[str, Any]]
    max_speed: float
    kind: str = "three_finger"
    gap: tuple[float, float] = (0.0, 0.0)  # m, the pads' spread about their centre: open, closed
    notes: dict[str, str] = field(default_factory=dict)


def _leaf(probe: Probe, link: int) -> int:
    """The deepest link fixed below `link` (a fingertip link on a fixed joint), else `link`."""
    below = [j for j in probe.children(link) if not j.movable]
    return _leaf(probe, below[0].index) if below else link


def _finger_tips(probe: Probe, names: list[str], flange: int) -> list[tuple[list[Joint], int]]:
    """Per finger branch (the first movable joint below the flange): its movable joints and its
    fingertip link, the tip farthest from the flange."""
    moved = {j.index for n in names for j in [probe.by_name[n], *probe.subtree(probe.by_name[n].index)]}
    leaves = [k for k in moved if probe.joints[k].movable
              and not any(j.movable and j.index in moved for j in probe.subtree(k))]
    origin = probe.frame(flange)[0]
    best: dict[str, tuple[float, int]] = {}
    for k in leaves:
        branch = next((j.name for j in probe.path(k, flange) if j.movable), "")
        tip = _leaf(probe, k)
        reach = float(np.linalg.norm(probe.centre(tip) - origin))
        if branch not in best or reach > best[branch][0]:
            best[branch] = (reach, tip)
    return [([j for j in probe.path(tip, flange) if j.movable and j.name in names], tip)
            for _, tip in best.values()]


def infer_three(probe: Probe, names: list[str], flange: int) -> ThreeHand:
    """The description of a hand with three fingers of two curl joints each (proximal,
    distal), two of them turned by a spread joint (and its <mimic>): ThreeFingerError else."""
    found = _finger_tips(probe, names, flange)
    mimic = {m["joint"]: m["follows"] for m in probe.mimics}
    spread = [j.name for joints, _ in found for j in joints[:-2] if j.name not in mimic]
    mirror = [j.name for joints, _ in found for j in joints[:-2] if j.name in mimic]
    bad = [probe.joints[tip].child for joints, tip in found if len(joints) < 2 or len(joints) > 3]
    if len(found) != 3 or bad or len(set(spread)) > 1:
        raise ThreeFingerError(
            f"a hand of {len(found)} fingers ({', '.join(probe.joints[t].child for _, t in found)})"
            " that is not three fingers of a proximal and a distal joint with one spread joint",
            HINT)
    # the spread fingers first (F1, F2), the finger opposing them last (F3), as on the BH8-282
    found.sort(key=lambda f: (len(f[0]) < 3, f[1]))
    fingers = {f"F{k + 1}": {"joints": [j.name for j in joints[-2:]], "pad": probe.joints[tip].child}
               for k, (joints, tip) in enumerate(found)}
    joints = ([spread[0]] if spread else []) + [n for f in fingers.values() for n in f["joints"]]
    hand = ThreeHand(joints, [f["pad"] for f in fingers.values()], fingers,
                     {"joint": spread[0], **({"mirror": mirror[0]} if mirror else {})} if spread else {},
                     {}, [{"sides": [["F3"], ["F1", "F2"]]}] if spread else [],
                     float(min(probe.by_name[n].velocity for n in joints) or 1.0))
    if not spread:
        raise ThreeFingerError("the three fingers have no spread joint", HINT)
    hand.shapes = _shapes(probe, hand, flange)
    return hand


def grasp_centre(tips: list[np.ndarray]) -> np.ndarray:
    """Midway between the opposing finger's tip (F3) and the spread fingers' (F1, F2) mean."""
    return 0.5 * (tips[2] + 0.5 * (tips[0] + tips[1]))


def _set(probe: Probe, hand: ThreeHand, q: list[float]) -> None:
    values = dict(zip(hand.joints, q, strict=True))
    if "mirror" in hand.spread:
        values[hand.spread["mirror"]] = values[hand.spread["joint"]]
    probe.set(values)


def _spread_about(probe: Probe, hand: ThreeHand, axis_point: np.ndarray, axis: np.ndarray) -> float:
    """The largest angle error (degrees) of the fingertips from SPREAD_APART about the axis."""
    tips = [probe.centre(probe.links[p]) - axis_point for p in hand.pads]
    flat = [t - np.dot(t, axis) * axis for t in tips]
    angles = [np.degrees(np.arccos(np.clip(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)
                                                                + 1e-12), -1, 1)))
              for a, b in itertools.combinations(flat, 2)]
    return max(abs(a - SPREAD_APART) for a in angles)


def _shapes(probe: Probe, hand: ThreeHand, flange: int) -> dict[str, list[float]]:
    """open: each curl joint at the end of its travel where its fingertip is farthest from the
    approach axis (flange to the fingertips' centre), closed: the other end; the preshapes
    PRESHAPE of the way; spherical: the spread that puts the fingertips SPREAD_APART apart."""
    rest = [float(np.clip(0.0, *probe.by_name[n].range)) for n in hand.joints]
    _set(probe, hand, rest)
    origin, rot = probe.frame(flange)
    centre = grasp_centre([probe.centre(probe.links[p]) for p in hand.pads])
    axis = rot @ snap_axis(rot, centre - origin)  # the palm's axis: a flange axis
    opened, closed = list(rest), list(rest)
    for k, name in enumerate(hand.joints):
        if name == hand.spread.get("joint"):
            continue
        pad = next(f["pad"] for f in hand.fingers.values() if name in f["joints"])
        ends = []
        for q in probe.by_name[name].range:
            _set(probe, hand, [q if i == k else v for i, v in enumerate(opened)])
            tip = probe.centre(probe.links[pad]) - origin
            ends.append((float(np.linalg.norm(tip - np.dot(tip, axis) * axis)), q))
        opened[k], closed[k] = max(ends)[1], min(ends)[1]
    pre = [o + PRESHAPE * (c - o) for o, c in zip(opened, closed, strict=True)]
    s = hand.joints.index(hand.spread["joint"])
    lo, hi = probe.by_name[hand.spread["joint"]].range
    errors = []
    for q in np.linspace(lo, hi, 25):
        _set(probe, hand, [float(q) if i == s else v for i, v in enumerate(pre)])
        errors.append((_spread_about(probe, hand, centre, axis), float(q)))
    wide = min(errors)[1]
    sph_pre = [wide if i == s else v for i, v in enumerate(pre)]
    sph = [wide if i == s else v for i, v in enumerate(closed)]
    shapes = {"open": opened, "closed": closed, "cylindrical_preshape": pre, "cylindrical": closed,
              "spherical_preshape": sph_pre, "spherical": sph, "pinch_grasp_preshape": pre,
              "pinch_grasp": closed, "hook": closed}
    return {k: [round(float(v), 4) + 0.0 for v in q] for k, q in shapes.items()}


def tool_frame(probe: Probe, hand: ThreeHand, flange: int) -> dict[str, Any]:
    """The tool frame on the flange: z along the flange axis nearest the way to the fingertips,
    x from the spread fingers towards the opposing one (hand.closing_axis [1, 0, 0]), the
    origin at the grasp centre (grasp_centre) with the hand in its cylindrical preshape."""
    _set(probe, hand, hand.shapes["cylindrical_preshape"])
    pos, rot = probe.frame(flange)
    tips = [probe.centre(probe.links[p]) for p in hand.pads]
    centre = grasp_centre(tips)
    z = snap_axis(rot, centre - pos)
    across = rot.T @ (tips[2] - 0.5 * (tips[0] + tips[1]))
    x = across - float(np.dot(across, z)) * z
    x = x / np.linalg.norm(x) if np.linalg.norm(x) > 1e-9 else np.roll(z, 1)
    frame = np.column_stack((x, np.cross(z, x), z))
    local = rot.T @ (centre - pos)
    return {"link": probe.joints[flange].child, "xyz": [round(float(v), 4) + 0.0 for v in local],
            "rpy": rpy_degrees(frame)}
