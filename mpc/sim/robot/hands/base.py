"""Simulation stage: the Hand interface every hand implements, and what hands share."""

from __future__ import annotations

import abc
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mpc.sim.robot.interface import RobotModel
from mpc.sim.world.world import pb

OPEN_SHAPES = ("open",)
Openings = dict[str, tuple[np.ndarray, np.ndarray]]
# The pregrasp-size tables by (model, hand description, joint positions): a campaign worker
# builds the same robot for every trial, and the table is its forward kinematics.
_OPENINGS: dict[tuple[str, str, bytes], Openings] = {}


@dataclass(frozen=True)
class Opposition:
    """Fingers that oppose each other (`hand.opposition`): a grasp is opposed when a finger on
    every side touches, while the spread angle exceeds `min_spread` (rad) if one is given."""

    sides: tuple[tuple[str, ...], ...]
    min_spread: float | None = None

    @classmethod
    def from_data(cls, data: Mapping[str, Any]) -> Opposition:
        """From the description's `{sides: [[F3], [F1, F2]], min_spread: rad}`."""
        spread = data.get("min_spread")
        return cls(tuple(tuple(side) for side in data["sides"]),
                   None if spread is None else float(spread))

    def holds(self, touching: Mapping[str, bool], spread: float) -> bool:
        """Whether the touching fingers (finger name -> touching) oppose each other."""
        if self.min_spread is not None and not spread > self.min_spread:
            return False
        return all(any(touching.get(f, False) for f in side) for side in self.sides)

    def side_forces(self, forces: Mapping[str, float], spread: float) -> list[float]:
        """Each side's total pad force (N); all zero while the spread rule does not hold."""
        if self.min_spread is not None and not spread > self.min_spread:
            return [0.0] * len(self.sides)
        return [float(sum(forces.get(f, 0.0) for f in side)) for side in self.sides]


class Hand(abc.ABC):
    """A hand: finger joints, named shapes, fingers with tactile pads, and every command and
    reading a controller may use. Units: joint positions m (prismatic) or rad (revolute),
    speeds m/s or rad/s, forces N at the finger pads.

    Every name (joints, fingers, pads, links) comes from the embodiment's `hand` section:
    `joints` in shape order, `fingers: {NAME: {joints: [...], pad: LINK}}` in finger order,
    optional `spread: {joint: NAME}` and `opposition: [{sides: [[NAME...], ...]}]`.
    """

    kind = "hand"

    def __init__(self, robot: RobotModel, description: Mapping[str, Any]) -> None:
        self.robot = robot
        self.client = robot.client
        self.body = robot.id
        self.description = description
        self.names = list(description.get("joints") or [])
        self.joints = np.array([robot.joint_index(n) for n in self.names], dtype=int)
        self.dof = robot.dof(self.joints.tolist())
        shapes = description.get("shapes") or {}
        self.shapes = {k: np.asarray(v, float) for k, v in shapes.items()}
        self.fallbacks = dict(description.get("fallbacks") or {})
        efforts = robot.joint_efforts[self.dof] if len(self.dof) else np.zeros(0)
        self.max_force = float(description.get("max_force", efforts.min() if len(efforts) else 0))
        limits = robot.joint_velocity_limits[self.dof] if len(self.dof) else np.zeros(0)
        self.max_speed = float(description.get("max_speed", limits.min() if len(limits) else 1))
        self.stop_force = float(description.get("stop_force", 0.3))
        self.closed = False
        self.shape: str | None = None
        self._collision: dict[int, Any] = {}  # getCollisionShapeData by link (constant)
        points = description.get("work_points") or {}
        self.work_points = {k: np.asarray(v, float) for k, v in points.items()}
        self._read_fingers(description)
        self._measure_openings()

    def _read_fingers(self, description: Mapping[str, Any]) -> None:
        fingers = description.get("fingers") or {}
        if not fingers:
            raise ValueError(f"{self.robot.name}: the hand description names no `fingers`")
        self.finger_names = list(fingers)
        self.finger_joints = {n: list(f.get("joints") or []) for n, f in fingers.items()}
        for name, joints in self.finger_joints.items():
            unknown = [j for j in joints if j not in self.names]
            if unknown:
                raise ValueError(f"finger {name}: joint {unknown[0]!r} is not in hand.joints")
        self.pad_names: list[str | None] = [f.get("pad") for f in fingers.values()]
        self.pad_links: list[int | None] = [
            None if p is None else self.robot.link_index(p) for p in self.pad_names]
        self.pad_groups: list[list[int]] = [self._pad_group(p) for p in self.pad_names]
        spread = (description.get("spread") or {}).get("joint")
        self._spread_col = None if spread is None else self.names.index(spread)
        self.opposition = [Opposition.from_data(o) for o in description.get("opposition") or []]
        unknown = {f for o in self.opposition for side in o.sides for f in side} - set(fingers)
        if unknown:
            raise ValueError(f"hand.opposition names no finger {sorted(unknown)[0]!r}")

    # -- pregrasp size -----------------------------------------------------------------------
    def _measure_openings(self, samples: int = 24) -> None:
        """Tabulate, per preshape, the opening between opposing pads (m) along the fingers' path
        open -> preshape -> grasp shape (s = 0, 1, 2), by setting the fingers in the loaded
        model and reading the pads' link poses. Runs once, before the first physics step (the
        finger states are restored); it is the hand's forward kinematics, not a measurement, so
        a process computes it once per model, hand description and posture."""
        self._openings: Openings = {}
        if not self.opposition or "open" not in self.shapes:
            return
        key = (self.robot.model_key, json.dumps(self.description, sort_keys=True, default=str),
               self.robot.q_all.tobytes())
        if key not in _OPENINGS:
            _OPENINGS[key] = self._tabulate_openings(samples)
        self._openings = _OPENINGS[key]

    def _tabulate_openings(self, samples: int) -> Openings:
        openings: Openings = {}
        q0 = self.finger_positions().copy()
        qd0 = self.finger_velocities().copy()
        for pre in (n for n in self.shapes if n.endswith("_preshape")):
            grasp = pre.removesuffix("_preshape")
            if grasp not in self.shapes:
                continue
            s = np.linspace(0.0, 2.0, 2 * samples + 1)
            widths = np.array([self._opening_at(self._path_targets(pre, grasp, x)) for x in s])
            s.setflags(write=False)       # shared by every hand built from the same key
            widths.setflags(write=False)
            openings[pre] = (s, widths)
        for j, q, qd in zip(self.joints, q0, qd0, strict=True):
            self.client.resetJointState(self.body, int(j), float(q), float(qd))
        self.robot.invalidate()
        return openings

    def _path_targets(self, pre: str, grasp: str, s: float) -> np.ndarray:
        """Finger targets at s on open (0) -> preshape (1) -> grasp shape (2); the spread (if
        any) stays the preshape's."""
        a, b = (self.shapes["open"], self.shapes[pre]) if s <= 1.0 else \
            (self.shapes[pre], self.shapes[grasp])
        u = s if s <= 1.0 else s - 1.0
        q = a + u * (b - a)
        if self._spread_col is not None:
            q[self._spread_col] = self.shapes[pre][self._spread_col]
        return q

    def _opening_at(self, q: np.ndarray) -> float:
        for j, x in zip(self.joints, q, strict=True):
            self.client.resetJointState(self.body, int(j), float(x))
        self.robot.invalidate()
        return self.pad_opening()

    def pad_opening(self) -> float:
        """Distance (m) between the pad faces on the two sides of the opposition the spread
        angle sets (`spread_opposition`; each side's mean), in the palm plane (normal to the
        tool z axis)."""
        by_name = dict(zip(self.finger_names, self.pad_groups, strict=True))
        sides = [[by_name[f] for f in side if by_name[f]]
                 for side in self.spread_opposition().sides[:2]]
        centres = [np.mean([self.pad_point(group) for group in side], axis=0) for side in sides]
        faces = [np.mean([self._group_face(group, other) for group in side], axis=0)
                 for side, other in ((sides[0], centres[1]), (sides[1], centres[0]))]
        z = self.robot.tool_rotation()[:, 2]
        d = faces[1] - faces[0]
        return float(np.linalg.norm(d - (d @ z) * z))

    def spread_opposition(self) -> Opposition:
        """The opposition the fingers' spread sets: the last `opposition` group whose
        `min_spread` the spread angle exceeds (the BH8-282's F1 against F2 once the spread turns
        them towards each other, the two-finger pinch), else the main one (the first group)."""
        spread = self.spread_angle()
        turned = [o for o in self.opposition if o.min_spread is not None and spread > o.min_spread]
        return turned[-1] if turned else self.opposition[0]

    def _pad_group(self, pad: str | None) -> list[int]:
        """The links a finger's pad reads (TactilePads.groups: its link and the links fixed
        below it, or `sensors.tactile.links`' list); empty for a finger without a pad."""
        if pad is None:
            return []
        tactile = getattr(self.robot, "tactile", None)
        if tactile is not None and pad in tactile.names:
            return list(tactile.groups[tactile.names.index(pad)])
        from mpc.sim.robot.sensors import rigid_group

        return rigid_group(self.client, self.body, self.robot.link_index(pad))

    def _pad_pose(self, link: int) -> tuple[np.ndarray, np.ndarray]:
        st = self.robot.link_state(link)
        return np.asarray(st[4]), np.array(self.client.getMatrixFromQuaternion(st[5])).reshape(3, 3)

    def holding_link(self, group: list[int]) -> int:
        """Of a pad's rigid group, the link that meets the object: the pad's own link when it
        is alone (every shipped pad); else the link reaching furthest along the approach (tool
        z; `_far_point`), pr2_gripper.urdf's fixed `left_tip`, not the pincer `left_gripper`
        whose origin is the pivot."""
        if len(group) == 1:
            return group[0]
        z = self.robot.tool_rotation()[:, 2]
        return max(group, key=lambda link: float(self._far_point(link, z, group) @ z))

    def pad_point(self, group: list[int]) -> np.ndarray:
        """Where a pad (its rigid group) is: its link's origin when the group is that link
        alone (every shipped pad); else the centre of the holding link's collision shapes
        (`holding_link`; a box's centre, another shape's bounding box's: a pincer's link
        origin is its pivot). By the joint encoders and the hand's forward kinematics."""
        link = self.holding_link(group)
        if len(group) == 1:
            return self._pad_pose(link)[0]
        box = self._box(link)
        if box is not None:
            return box[0]
        low, high = (np.asarray(v, float) for v in self.client.getAABB(self.body, link))
        return 0.5 * (low + high)

    def _group_face(self, group: list[int], towards: np.ndarray) -> np.ndarray:
        """A pad's (rigid group's) face on the side towards `towards`: `_pad_face` of its link
        alone; else of the holding link, a box's face centre, another shape's bounding-box
        point nearest `towards` (the inner face of a pincer's tip)."""
        link = self.holding_link(group)
        if len(group) == 1 or self._box(link) is not None:
            return self._pad_face(link, towards)
        low, high = (np.asarray(v, float) for v in self.client.getAABB(self.body, link))
        return np.clip(towards, low, high)

    def _pad_face(self, link: int, towards: np.ndarray) -> np.ndarray:
        """A box pad's face centre on the side towards `towards`; other pads: the link origin."""
        box = self._box(link)
        if box is None:
            return self._pad_pose(link)[0]
        centre, rot, size = box
        k = int(np.argmin(size))
        normal = rot[:, k] * (1.0 if rot[:, k] @ (towards - centre) >= 0 else -1.0)
        return centre + normal * 0.5 * float(size[k])

    def _box(self, link: int) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """A link's box collision shape: centre, axes (columns) and full size; None otherwise."""
        shape = self._collision.get(link)
        if shape is None:  # a link's collision shapes do not change while the body exists
            shape = self._collision[link] = self.client.getCollisionShapeData(self.body, link)
        if not shape or shape[0][2] != pb.GEOM_BOX:
            return None
        st = self.robot.link_state(link)
        rot = np.array(self.client.getMatrixFromQuaternion(st[1])).reshape(3, 3)  # inertial
        return np.asarray(st[0]) + rot @ np.asarray(shape[0][5]), rot, np.asarray(shape[0][3], float)

    def fingertips(self) -> list[np.ndarray | None]:
        """Per finger, its point furthest along the approach (tool z): of the collision boxes of
        the finger's last link (its last joint's child) and of its pad's links (the pad link
        and the links fixed below it: `pad_groups`), the corner furthest
        along z (a face's centre across an axis normal to z); another shape's link origin (in a
        pad of more than one link its bounding box's corner, `_far_point`); None
        for a finger without joints. The joint encoders and the hand's forward kinematics give
        it, like `pad_opening`."""
        z = self.robot.tool_rotation()[:, 2]
        out: list[np.ndarray | None] = []
        for name, group in zip(self.finger_names, self.pad_groups, strict=True):
            joints = self.finger_joints[name]
            links = ([self.robot.joint_index(joints[-1])] if joints else []) + group
            points = [self._far_point(link, z, group) for link in links]
            out.append(max(points, key=lambda q: float(q @ z)) if points else None)
        return out

    def _far_point(self, link: int, z: np.ndarray, group: list[int] | None = None) -> np.ndarray:
        """The link's point furthest along `z`: a box's corner (a face's centre across an axis
        normal to z); another shape's link origin, or, for a link of a pad's rigid group of
        more than one link (`group`), its bounding box's corner (pr2_gripper.urdf's tips are
        meshes whose links' origins are the pincer's pivot)."""
        box = self._box(link)
        if box is None and group is not None and len(group) > 1:
            low, high = (np.asarray(v, float) for v in self.client.getAABB(self.body, link))
            return np.where(z >= 0.0, high, low)
        if box is None:
            return self._pad_pose(link)[0]
        centre, rot, size = box
        along = rot.T @ z
        side = np.where(np.abs(along) > 1e-3, np.sign(along), 0.0)
        return centre + rot @ (0.5 * size * side)

    def preshape_targets(self, name: str, opening: float) -> np.ndarray:
        """Targets of the preshape `name` whose opposing pads are `opening` m apart: the point
        of the path open -> preshape -> grasp shape with that opening (clipped to the widths the
        path reaches before the pads pass each other). ValueError for a shape with no table."""
        concrete = self.resolve_shape(name)
        if concrete not in self._openings:
            raise ValueError(f"hand has no pregrasp sizes for shape {name!r}")
        s, widths = self._openings[concrete]
        n = 1
        while n < len(widths) and widths[n] < widths[n - 1]:
            n += 1                               # the part where the pads still approach
        x = float(np.interp(opening, widths[:n][::-1], s[:n][::-1]))
        return self._path_targets(concrete, concrete.removesuffix("_preshape"), x)

    # -- shapes ----------------------------------------------------------------------------
    def work_point(self) -> np.ndarray:
        """Where, in the tool frame (m), the hand in its current shape meets what it moves
        against. The tool point is the grasp centre; a shape may name another point
        (`hand.work_points`): a three-finger fist pushes with its curled fingers, behind it."""
        return self.work_points.get(self.shape or "", np.zeros(3))

    def resolve_shape(self, name: str) -> str:
        """The concrete shape for `name`, following `hand.fallbacks` (KeyError if none)."""
        seen = set()
        while name not in self.shapes:
            if name in seen or name not in self.fallbacks:
                raise KeyError(f"hand has no shape {name!r} (have {sorted(self.shapes)})")
            seen.add(name)
            name = self.fallbacks[name]
        return name

    def shape_targets(self, name: str) -> np.ndarray:
        """Finger joint targets of a shape (m or rad, `joints` order)."""
        return self.shapes[self.resolve_shape(name)]

    def grasp_shapes(self, name: str) -> tuple[str, str]:
        """(preshape, grasp shape) for a name such as `cylindrical` or `pinch_grasp_preshape`;
        the preshape is `open` when the hand has none for that grasp."""
        grasp = self.resolve_shape(name.removesuffix("_preshape"))
        pre = f"{grasp}_preshape"
        known = pre in self.shapes or pre in self.fallbacks
        return (self.resolve_shape(pre) if known else "open"), grasp

    # -- commands --------------------------------------------------------------------------
    def command_shape(self, name: str, speed: float | None = None,
                      max_force: float | None = None) -> None:
        """Drive the fingers to a named shape: position control at `speed` (m/s or rad/s,
        default and cap `max_speed`) with at most `max_force` (N, default the hand's)."""
        concrete = self.resolve_shape(name)
        self._command_targets(concrete, self.shapes[concrete], speed, max_force)

    def _command_targets(self, concrete: str, target: np.ndarray, speed: float | None = None,
                         max_force: float | None = None) -> None:
        """Drive the fingers to `target` (a form of the shape `concrete`) in position control."""
        speed = self.max_speed if speed is None else min(speed, self.max_speed)
        force = self.max_force if max_force is None else max_force
        for j, q in zip(self.joints, target, strict=True):
            self.client.setJointMotorControl2(
                self.body, int(j), pb.POSITION_CONTROL, targetPosition=float(q),
                force=force, maxVelocity=speed)
        self.shape = concrete
        self.closed = not (self.shape in OPEN_SHAPES or self.shape.endswith("_preshape"))

    def command_preshape(self, name: str, opening: float | None = None,
                         speed: float | None = None) -> None:
        """Drive to the preshape `name` (a posture); with `opening` (m, Table 3's pregrasp size)
        its fingers are set so that the opposing pads are that far apart (`preshape_targets`)."""
        concrete = self.resolve_shape(name)
        if opening is None:
            self.command_shape(concrete, speed)
            return
        self._command_targets(concrete, self.preshape_targets(concrete, opening), speed)

    def open(self, speed: float | None = None) -> None:
        """Open the hand fully (the `open` shape)."""
        self.command_shape("open", speed)

    @abc.abstractmethod
    def close(self, speed: float, max_force: float, stop_force: float | None = None,
              shape: str | None = None) -> None:
        """Close towards the grasp `shape` (default: the hand's current grasp) at `speed`
        (m/s or rad/s): each finger stops where its pad feels `stop_force` N (default the
        description's `stop_force`), then squeezes with at most `max_force` N."""

    @abc.abstractmethod
    def set_force(self, max_force: float) -> None:
        """Change the squeezing force (N per pad) of an ongoing close()."""

    def hold(self) -> None:
        """Keep squeezing (controllers with `hold` call it); by default the motors persist."""
        return None

    # -- readings --------------------------------------------------------------------------
    def finger_positions(self) -> np.ndarray:
        """Finger joint positions in `joints` order (m or rad)."""
        return self.robot.q_all[self.dof]

    def finger_velocities(self) -> np.ndarray:
        """Finger joint velocities in `joints` order (m/s or rad/s)."""
        return self.robot.qd_all[self.dof]

    def spread_angle(self) -> float:
        """The spread joint's angle (rad; 0 for a hand without `spread`)."""
        if self._spread_col is None:
            return 0.0
        return float(self.finger_positions()[self._spread_col])

    def pad_forces(self) -> np.ndarray:
        """Filtered normal force (N) on each finger's pad, in finger order (0 without a pad)."""
        forces = self.robot.pad_forces()
        return np.array([0.0 if p is None else forces.get(p, 0.0) for p in self.pad_names])

    def finger_contacts(self, level: float | None = None) -> list[bool]:
        """Per finger: does its pad feel at least `level` N (default `stop_force`)."""
        level = self.stop_force if level is None else level
        forces = self.pad_forces()
        return [p is not None and bool(f >= level)
                for p, f in zip(self.pad_names, forces, strict=True)]

    def opposed(self, touching: Sequence[bool]) -> bool:
        """Whether the touching fingers (per finger, in finger order) oppose each other, by
        the description's `opposition` groups."""
        by_name = dict(zip(self.finger_names, touching, strict=False))
        spread = self.spread_angle()
        return any(o.holds(by_name, spread) for o in self.opposition)

    def holds(self, level: float) -> bool:
        """Whether the pads grip: for some `opposition` group, every side's pads together feel
        at least `level` N (pad_forces). A side pressing less than that cannot carry its share
        of the object's weight by friction, or its finger pushes with an unsensed part."""
        by_name = dict(zip(self.finger_names, self.pad_forces().tolist(), strict=True))
        spread = self.spread_angle()
        return any(min(o.side_forces(by_name, spread)) >= level for o in self.opposition)

    def pad_vectors(self) -> list[np.ndarray]:
        """Per finger, its pad's normal force as a vector in the tool frame (N, the force on the
        pad; zero without a pad or under the sensor's threshold)."""
        vectors = self.robot.pad_force_vectors()
        rot = self.robot.tool_rotation()
        return [np.zeros(3) if p is None or p not in vectors else rot.T @ vectors[p]
                for p in self.pad_names]

    def squeezes(self) -> list[float]:
        """Per `opposition` group, the force (N) with which it squeezes across the hand: each
        side's pads' force vectors summed, taken along the direction in the palm plane (normal
        to tool z) in which the two sums oppose (their difference), which must point from the
        side's pressed pads to the other side's (an object between them pushes each side away
        from the other); the group's squeeze is its weaker side's. A pad that
        presses an object's top (or the support) pushes along the approach, not across: it
        adds nothing. 0 for a group whose spread rule does not hold."""
        by_name = dict(zip(self.finger_names, zip(self.pad_links, self.pad_vectors(),
                                                  strict=True), strict=True))
        spread, every = self.spread_angle(), dict.fromkeys(by_name, True)
        return [self._opposition_squeeze(o, by_name) if o.holds(every, spread) else 0.0
                for o in self.opposition]

    def _opposition_squeeze(self, o: Opposition,
                            by_name: Mapping[str, tuple[int | None, np.ndarray]]) -> float:
        if len(o.sides) != 2:
            return 0.0
        centres, forces = [], []
        for side in o.sides:
            felt = [(by_name[f][0], by_name[f][1]) for f in side
                    if by_name[f][0] is not None and float(np.linalg.norm(by_name[f][1])) > 0]
            if not felt:
                return 0.0
            weights = np.array([float(np.linalg.norm(v)) for _, v in felt])
            points = np.array([self.robot.link_pose(int(k))[0] for k, _ in felt])
            centres.append(weights @ points / float(weights.sum()))
            forces.append(np.sum([v for _, v in felt], axis=0))
        rot = self.robot.tool_rotation()
        apart = rot.T @ (centres[1] - centres[0])
        axis = forces[1] - forces[0]      # the direction the two sides' forces oppose along
        apart[2] = axis[2] = 0.0
        n = float(np.linalg.norm(axis))
        if n < 1e-9 or float(axis @ apart) <= 0:
            return 0.0                     # no opposition, or the sides pushed together
        axis /= n
        return min(-float(forces[0] @ axis), float(forces[1] @ axis))

    def blocked(self) -> list[bool]:
        """Per finger: did it stop short of its grasp shape while closing with its pad feeling
        nothing (the joint encoders and the firmware's stall, not the pads: the finger touches
        something with an unsensed part). By default a hand cannot tell: none."""
        return [False] * len(self.finger_names)

    def gripping(self) -> list[bool]:
        """Per finger: did the firmware stop it on its pad's contact (the pad felt `stop_force`
        while it closed) and does it squeeze there, whatever the pad's filtered force reads
        since (a finger that presses partly with its link beside the pad reads less on the
        pad). By default a hand cannot tell: none."""
        return [False] * len(self.finger_names)

    def settled(self) -> bool:
        """True once the fingers stopped closing (by default: they stopped moving)."""
        return self.is_still()

    def is_fully_closed(self, tolerance: float = 0.002) -> bool:
        """True when every finger reached the `closed` shape (m or rad): nothing between them."""
        closed = self.shape_targets("closed")
        return bool(np.all(np.abs(self.finger_positions() - closed) <= tolerance))

    def is_still(self, tolerance: float = 0.005) -> bool:
        """True when the fingers have (almost) stopped moving (m/s or rad/s)."""
        return bool(np.all(np.abs(self.finger_velocities()) <= tolerance))
