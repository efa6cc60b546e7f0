"""Lowering: the kinematic check of approach poses (MPC503) and the wrist's comfortable roll.

The factory asks, for an object's grasp and stand-off poses, whether the arm can put its tool
there and which of two rolls about the approach axis (the same grasp, the wrist half a turn
apart) is nearer the arm's home posture. Answering needs the robot's kinematics, so a probe
loads the embodiment's model in its own PyBullet DIRECT client, once per description and
process (about 0.1 s), and only for ASMs that describe objects; solutions are cached per pose.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path

from mpc.lower.embodiment import Embodiment
from mpc.resources import data_dir


class Probe:
    """One embodiment's arm in a world of its own (no table, no objects)."""

    def __init__(self, embodiment: Embodiment) -> None:
        import numpy as np

        from mpc.sim.robot.robot import Robot
        from mpc.sim.world.world import World, pb

        self._np = np
        self.world = World({}, seed=0)
        shipped = embodiment.file == f"embodiments/{embodiment.name}.yaml"
        base = data_dir("embodiments") if shipped else Path(embodiment.file).parent
        self.robot = Robot(self.world, dict(embodiment.data), base_dir=base)
        c = self.world.client  # a floor whose top is z = 0, for `clearance` only
        half = [10.0, 10.0, 0.05]
        self.floor = c.createMultiBody(0.0, c.createCollisionShape(pb.GEOM_BOX, halfExtents=half),
                                       -1, [0.0, 0.0, -half[2]])

    @lru_cache(maxsize=4096)  # noqa: B019 (the probe lives as long as the process, by design)
    def clearance(self, position: tuple[float, ...], quat: tuple[float, ...]) -> float | None:
        """How far (m) the wrist and the hand (the links from the third-last arm joint on) stay
        above a surface at z = 0 with the tool at the pose (negative: they would reach into
        it), by their collision shapes; None when the inverse kinematics finds no solution."""
        robot = self.robot
        q = robot.ik(position, quat, seed=robot.home)
        if q is None:
            return None
        c, body = robot.client, robot.id
        robot.reset(q)
        gaps = [float(cp[8]) for link in self._wrist_links()
                for cp in c.getClosestPoints(body, self.floor, SEARCH, linkIndexA=link)]
        robot.reset(robot.home)
        return min(gaps, default=SEARCH)

    def _wrist_links(self) -> list[int]:
        """The links from the third-last arm joint on: the wrist and the hand."""
        c, body = self.robot.client, self.robot.id
        links = [int(self.robot.arm[-3])]
        for k in range(links[0] + 1, c.getNumJoints(body)):
            if c.getJointInfo(body, k)[16] in links:
                links.append(k)
        return links

    @lru_cache(maxsize=4096)  # noqa: B019 (the probe lives as long as the process, by design)
    def settled_clearance(self, position: tuple[float, ...], quat: tuple[float, ...],
                          orientation_tolerance: float) -> float | None:
        """`clearance` at the pose, or where the wrist or hand reaches into the surface there,
        the most it clears at the pose the arm settles at instead. A move's waypoint counts as
        reached with the tool turned by up to `orientation_tolerance` (rad; the transport
        controller's settle), and a surface pushing up on the wrist while the settle servos
        the tool point onto the waypoint turns the hand about that point: the tool turned by
        `orientation_tolerance` about the horizontal axis through the tool point that lifts
        the deepest point (a point a horizontal distance h from it rises by about
        orientation_tolerance h), the gap there by the arm's collision shapes at its IK
        solution. Measured at run time: the Panda at a 16 cm box from +x at (0.2, 0.7)
        arrived at its stand-off with its wrist resting on the table (11.7 mm into it at the
        home-seeded solution here), the tool turned 0.040 rad and 2 mm off, and lifted the
        box; the iiwa at a 12 cm can from -x (22 mm in) stopped 18 mm short, turned 0.032 rad:
        turning alone leaves it 4 mm in, as a hand fixed to the tool with its fingers in the
        table (a 4 cm cube from the side, 15 mm) stays too."""
        gap = self.clearance(position, quat)
        if gap is None or gap >= 0.0:
            return gap
        from mpc.sim.world.world import pb

        np, robot = self._np, self.robot
        q = robot.ik(position, quat, seed=robot.home)
        robot.reset(q)
        deepest = min((cp for link in self._wrist_links() for cp in robot.client.getClosestPoints(
            robot.id, self.floor, SEARCH, linkIndexA=link)), key=lambda cp: cp[8])
        robot.reset(robot.home)
        lever = np.asarray(deepest[5], float) - np.asarray(position, float)
        lever[2] = 0.0
        if float(np.linalg.norm(lever)) < 1e-9:  # right below the tool point: no turn lifts it
            return gap
        axis = np.cross(lever, (0.0, 0.0, 1.0))  # turning about it lifts the lever's end
        axis = axis / float(np.linalg.norm(axis))
        half = 0.5 * orientation_tolerance
        turn = (*(np.sin(half) * axis).tolist(), float(np.cos(half)))
        turned = pb.multiplyTransforms((0.0, 0.0, 0.0), turn, (0.0, 0.0, 0.0), quat)[1]
        other = self.clearance(position, tuple(round(float(v), 9) for v in turned))
        return gap if other is None else max(gap, other)

    @lru_cache(maxsize=4096)  # noqa: B019 (the probe lives as long as the process, by design)
    def motion(self, position: tuple[float, ...], quat: tuple[float, ...]) -> float | None:
        """How far (rad, joint space) the arm moves from home to put its tool at the pose, or
        None when its inverse kinematics finds no solution within the joint limits."""
        q = self.robot.ik(position, quat, seed=self.robot.home)
        if q is None:
            return None
        return float(self._np.linalg.norm(q - self.robot.home))


    @lru_cache(maxsize=1024)  # noqa: B019 (the probe lives as long as the process, by design)
    def hand_boxes(self, shape: str, towards: str | None = None, fraction: float = 0.0,
                   only: tuple[int, ...] | None = None,
                   ) -> tuple[tuple[tuple[float, ...], tuple[float, ...]], ...]:
        """The hand's links (those after the last arm joint) in the hand shape `shape` (or
        `fraction` of the way from it to the shape `towards`, joint by joint), each as its
        axis-aligned bounding box (low, high) in the tool frame (m): the arm's base is moved
        so that the tool frame is the world frame, pybullet's AABBs read there (they include
        the collision margin), then everything is put back. Empty for a shape the hand lacks."""
        from mpc.sim.world.world import pb

        robot = self.robot
        c, body, hand = robot.client, robot.id, robot.hand
        try:
            targets = hand.shape_targets(shape)
            if towards is not None:
                targets = targets + fraction * (hand.shape_targets(towards) - targets)
        except KeyError:
            return ()
        before = hand.finger_state()
        hand.set_fingers(targets)
        pos, orn = robot.tool_pose()
        base = c.getBasePositionAndOrientation(body)
        c.resetBasePositionAndOrientation(body, *pb.multiplyTransforms(
            *pb.invertTransform(pos, orn), *base))
        links = ([k for k in range(c.getNumJoints(body)) if k > int(robot.arm[-1])]
                 if only is None else list(only))
        boxes = tuple(tuple(tuple(round(v, 6) for v in corner) for corner in c.getAABB(body, k))
                      for k in links)
        c.resetBasePositionAndOrientation(body, *base)
        hand.restore_fingers(before)
        return boxes  # type: ignore[return-value]

    @lru_cache(maxsize=512)  # noqa: B019 (the probe lives as long as the process, by design)
    def pad_boxes(self, shape: str, towards: str | None = None,
                  fraction: float = 0.0) -> dict[str, tuple[tuple[float, ...], tuple[float, ...]]]:
        """Each finger's tactile pad in the hand shape `shape` (or `fraction` of the way to
        `towards`) as its tool-frame box (low, high; m), by finger name (fingers without a pad
        left out; empty for an unknown shape). A pad is its rigid group (`Hand.pad_groups`:
        its link and the links fixed below it): the box spans all of them."""
        hand = self.robot.hand
        named = [(f, group) for f, group in zip(hand.finger_names, hand.pad_groups,
                                                strict=True) if group]
        links = tuple(link for _, group in named for link in group)
        boxes = iter(self.hand_boxes(shape, towards, fraction, only=links))
        out = {}
        for f, group in named:
            parts = [next(boxes) for _ in group]
            out[f] = (tuple(min(b[0][i] for b in parts) for i in range(3)),
                      tuple(max(b[1][i] for b in parts) for i in range(3)))
        return out

    def finger_links(self) -> tuple[int, ...]:
        """The fingers' links other than their pads: each finger's joints' links and the links
        below them (the model's tree), less every pad's rigid group (Hand.pad_groups)."""
        robot = self.robot
        c, body, hand = robot.client, robot.id, robot.hand
        pads = {link for group in hand.pad_groups for link in group}
        found: set[int] = set()
        for names in hand.finger_joints.values():
            for name in names:
                found.add(int(robot.joint_index(name)))
        for k in range(c.getNumJoints(body)):  # parents come before their children
            if c.getJointInfo(body, k)[16] in found:
                found.add(k)
        return tuple(sorted(found - pads))

    @lru_cache(maxsize=256)  # noqa: B019 (the probe lives as long as the process, by design)
    def fingers_clear(self, shape: str, towards: str, solid: tuple, offset: tuple[float, ...],
                      turn: tuple[float, ...], low: float, high: float,
                      margin: float) -> float | None:
        """The nearest stand-off s (m, in [low, high]: the object's grasp point s ahead of the
        tool point along tool z) at which the object could come `margin` nearer the hand along
        the approach and still no finger link other than the pads (`finger_links`) would touch
        it before both pads do (`first_touch`). Jaws whose pads stand proud of their fingers
        (the Melfa's, 4 mm) touch the object's sides with the pads first at any stand-off;
        links that come in between the pads behind them (the WSG-50's finger bases) meet its
        near face first unless it stays far enough ahead. Found by bisection to 0.1 mm,
        assuming the links stay clear farther out once they are. None when they are clear at
        `low` already (no finger link limits the grasp) or not even at `high`."""
        if not self.finger_links():
            return None

        def clear(s: float) -> bool:
            return self.first_touch(shape, towards, solid, offset, turn, s - margin) != "links"

        if clear(low) or not clear(high):
            return None
        for _ in range(30):  # bisection, to 0.1 mm
            if high - low < 1e-4:
                break
            mid = round(0.5 * (low + high), 9)
            if clear(mid):
                high = mid
            else:
                low = mid
        return round(high, 6)

    @lru_cache(maxsize=4096)  # noqa: B019 (the probe lives as long as the process, by design)
    def first_touch(self, shape: str, towards: str, solid: tuple, offset: tuple[float, ...],
                    turn: tuple[float, ...], s: float) -> str:
        """What of the hand first touches the object as it closes from `shape` towards
        `towards` (FINGER_STEPS shapes) with the object's grasp point `s` (m) ahead of the tool
        point along tool z: "pads" (every pad touches it, at a shape where no other finger
        link has touched it before), "links" (a finger link other than the pads,
        `finger_links`, touches it first) or "none" (the hand closes on nothing). The object
        is its own collision shape (`solid`: ("box", half extents), ("cylinder", radius,
        height), ("sphere", radius) or ("mesh", URDF path, scale): pybullet's, the convex hull
        the physics uses for a movable mesh), put in the tool frame with its origin at `offset`
        from the grasp point and turned by `turn` (quaternion); contacts by pybullet's
        closest points."""
        from mpc.sim.world.world import _quiet_stdout, pb

        robot = self.robot
        c, body, hand = robot.client, robot.id, robot.hand
        links = self.finger_links()
        pads = [g for g in hand.pad_groups if g]
        kind = solid[0]
        at = [float(offset[0]), float(offset[1]), float(offset[2]) + s]
        if kind == "mesh":
            with _quiet_stdout():
                other = int(c.loadURDF(str(solid[1]), at, list(turn),
                                       globalScaling=float(solid[2])))
        else:
            if kind == "box":
                made = c.createCollisionShape(pb.GEOM_BOX, halfExtents=list(solid[1:4]))
            elif kind == "cylinder":
                made = c.createCollisionShape(pb.GEOM_CYLINDER, radius=solid[1], height=solid[2])
            else:
                made = c.createCollisionShape(pb.GEOM_SPHERE, radius=solid[1])
            other = int(c.createMultiBody(0.0, made, -1, at, list(turn)))
        start, end = hand.shape_targets(shape), hand.shape_targets(towards)
        before = hand.finger_state()
        pos, orn = robot.tool_pose()
        base = c.getBasePositionAndOrientation(body)
        c.resetBasePositionAndOrientation(body, *pb.multiplyTransforms(
            *pb.invertTransform(pos, orn), *base))

        def touches(group: Sequence[int]) -> bool:
            return any(float(cp[8]) <= 0.0 for link in group for cp in c.getClosestPoints(
                body, other, 0.0, linkIndexA=int(link)))

        try:
            for k in range(FINGER_STEPS + 1):
                hand.set_fingers(start + (k / FINGER_STEPS) * (end - start))
                if pads and all(touches(g) for g in pads):
                    return "pads"
                if links and touches(links):
                    return "links"
            return "none"
        finally:
            c.removeBody(other)
            c.resetBasePositionAndOrientation(body, *base)
            hand.restore_fingers(before)

    @lru_cache(maxsize=512)  # noqa: B019 (the probe lives as long as the process, by design)
    def held_faces(self, shape: str, axis: tuple[float, ...], towards: str | None = None,
                   fraction: float = 0.0) -> dict[str, tuple[float, float]]:
        """Each finger's pad (its rigid group) as its extent (low, high; m) along the tool-frame
        unit `axis` (normal to tool z), of its collision shapes within the stretch of the
        approach where a grasp holds the object: tool z from the pads' deepest point in `shape`
        back by the pads' reach on the object's side (HELD_STRETCH, approach.PAD_REACH: 1.5 cm, or
        a shorter pad's length), the stretch `approach.tips_in` puts on the object's faces; the
        hand in `shape`, or `fraction` of the way to `towards` (the stretch stays the one
        `shape` sets: the tool does not move while the hand closes). Each bound is found by
        bisection on pybullet's closest points (the collision shapes physics uses, a mesh's
        convex hull) between the pad's links and a half-space box bounded by that stretch, to
        0.1 um. A pincer's pad spans from its pivot to its tip, so its box says nothing of
        where it meets the object. A pad with no part in the stretch (shallower than the
        object's near face) is left out: it cannot land on the object. Empty for a shape the
        hand lacks."""
        import math

        from mpc.sim.world.world import pb

        start = self.pad_boxes(shape)
        boxes = self.pad_boxes(shape, towards, fraction) if towards is not None else start
        if not start or not boxes:
            return {}
        deepest = max(float(high[2]) for _, high in start.values())
        reach = min([HELD_STRETCH, *(float(h[2]) - float(lo[2]) for lo, h in start.values())])
        u = self._np.array([float(axis[0]), float(axis[1]), 0.0])
        u /= float(self._np.linalg.norm(u))
        robot = self.robot
        c, body, hand = robot.client, robot.id, robot.hand
        big = 0.5  # m: the half-space box's half size, beyond any hand
        half = [big, big, 0.5 * reach]
        shape_id = c.createCollisionShape(pb.GEOM_BOX, halfExtents=half)
        box = c.createMultiBody(0.0, shape_id, -1, [0.0, 0.0, 10.0])
        quat = pb.getQuaternionFromEuler([0.0, 0.0, math.atan2(float(u[1]), float(u[0]))])
        targets = hand.shape_targets(shape)
        if towards is not None:
            targets = targets + fraction * (hand.shape_targets(towards) - targets)
        before = hand.finger_state()
        hand.set_fingers(targets)
        pos, orn = robot.tool_pose()
        base = c.getBasePositionAndOrientation(body)
        c.resetBasePositionAndOrientation(body, *pb.multiplyTransforms(
            *pb.invertTransform(pos, orn), *base))
        centre_z = deepest - 0.5 * reach

        def touches(links: list[int], s: float, side: float) -> bool:
            # the box fills the stretch on the `side` (-1: below s along u, +1: above)
            at = s * u + side * big * u
            c.resetBasePositionAndOrientation(box, [float(at[0]), float(at[1]), centre_z], quat)
            return any(cp[8] <= 0.0 for link in links
                       for cp in c.getClosestPoints(body, box, 0.0, linkIndexA=link))

        out = {}
        named = {f: g for f, g in zip(hand.finger_names, hand.pad_groups, strict=True) if g}
        for f, (low, high) in boxes.items():
            lo_u = sum(min(a * x, b * x) for a, b, x in zip(low, high, u, strict=True))
            hi_u = sum(max(a * x, b * x) for a, b, x in zip(low, high, u, strict=True))
            bounds = []
            for side in (-1.0, 1.0):
                # side -1: the pad's low bound (the box below s first touches it there)
                free, hit = (lo_u - 0.01, hi_u + 0.01) if side < 0 else (hi_u + 0.01, lo_u - 0.01)
                if not touches(named[f], hit, side):
                    break  # no part of the pad in the stretch: it cannot land on the object
                for _ in range(24):  # (hi - lo + 2 cm) / 2^24 < 0.1 um
                    mid = 0.5 * (free + hit)
                    if touches(named[f], mid, side):
                        hit = mid
                    else:
                        free = mid
                bounds.append(round(hit, 7))
            if len(bounds) == 2:
                out[f] = (bounds[0], bounds[1])
        c.removeBody(box)
        c.resetBasePositionAndOrientation(body, *base)
        hand.restore_fingers(before)
        return out


# the close from the preshape to the grasp shape is followed at this many hand shapes where the
# fingers' links are checked against the object (as approach.CLOSE_STEPS, which imports this)
FINGER_STEPS = 20
SEARCH = 0.1  # m: clearances beyond this are not measured (reported as SEARCH)
# m: how far back from the pads' deepest point a grasp holds the object, where `held_faces`
# measures the opening: approach.PAD_REACH, the overlap of pad and object side the close
# stand-off gives (approach.tips_in); its own name here because approach imports this module
# (tests/test_opening_where_held.py keeps the two equal)
HELD_STRETCH = 0.015
_PROBES: dict[tuple[str, str, str], Probe | None] = {}


def probe(embodiment: Embodiment) -> Probe | None:
    """The cached probe of `embodiment` (one per description and process); None when its model
    cannot be loaded (no kinematic check then: running the bundle reports the model)."""
    key = (embodiment.name, embodiment.file, embodiment.sha256)
    if key not in _PROBES:
        from mpc.sim.world.world import pb

        try:
            _PROBES[key] = Probe(embodiment)
        except (OSError, ValueError, KeyError, pb.error):  # a missing or unloadable model
            _PROBES[key] = None
    return _PROBES[key]


def comfortable(embodiment: Embodiment, position: Sequence[float],
                candidates: list[list[float]]) -> list[float]:
    """Of the candidate orientations at `position`, the one the arm reaches with the least joint
    motion from home (the wrist's comfortable half turn); the first when none is reachable."""
    p = probe(embodiment)
    if len(candidates) == 1 or p is None:
        return candidates[0]
    scored = [(p.motion(tuple(position), tuple(q)), k) for k, q in enumerate(candidates)]
    reachable = [(m, k) for m, k in scored if m is not None]
    return candidates[min(reachable)[1]] if reachable else candidates[0]


def reachable(embodiment: Embodiment, position: Sequence[float], quat: Sequence[float]) -> bool:
    """Whether the arm can put its tool at the pose (inverse kinematics within joint limits);
    True when the model cannot be loaded (nothing to say)."""
    p = probe(embodiment)
    return p is None or p.motion(tuple(position), tuple(quat)) is not None


def hand_boxes(embodiment: Embodiment, shape: str, towards: str | None = None,
               fraction: float = 0.0) -> tuple[tuple[tuple[float, ...], tuple[float, ...]], ...]:
    """The hand's links in `shape` (or `fraction` of the way to `towards`) as tool-frame boxes
    (Probe.hand_boxes); empty when the model cannot be loaded or the hand lacks the shape."""
    p = probe(embodiment)
    return () if p is None else p.hand_boxes(shape, towards, fraction)


def finger_boxes(embodiment: Embodiment, shape: str, towards: str | None = None,
                 fraction: float = 0.0) -> tuple[tuple[tuple[float, ...], tuple[float, ...]], ...]:
    """The fingers' links other than their pads (Probe.finger_links) in `shape` (or `fraction`
    of the way to `towards`) as tool-frame boxes; empty without the model."""
    p = probe(embodiment)
    if p is None:
        return ()
    links = p.finger_links()
    return p.hand_boxes(shape, towards, fraction, only=links) if links else ()


def fingers_clear(embodiment: Embodiment, shape: str, towards: str, solid: tuple,
                  offset: Sequence[float], turn: Sequence[float], low: float, high: float,
                  margin: float) -> float | None:
    """The nearest stand-off at which the fingers' non-pad links clear the object while the
    hand closes onto it (Probe.fingers_clear); None without the model or a limit."""
    p = probe(embodiment)
    if p is None:
        return None
    return p.fingers_clear(shape, towards, tuple(solid), tuple(round(float(v), 9) for v in offset),
                           tuple(round(float(v), 9) for v in turn), round(float(low), 9),
                           round(float(high), 9), float(margin))


def first_touch(embodiment: Embodiment, shape: str, towards: str, solid: tuple,
                offset: Sequence[float], turn: Sequence[float], s: float) -> str | None:
    """What of the closing hand first touches the object (Probe.first_touch: "pads", "links"
    or "none"); None without the model."""
    p = probe(embodiment)
    if p is None:
        return None
    return p.first_touch(shape, towards, tuple(solid), tuple(round(float(v), 9) for v in offset),
                         tuple(round(float(v), 9) for v in turn), round(float(s), 9))


def clearance(embodiment: Embodiment, position: Sequence[float], quat: Sequence[float],
              surface: float = 0.0) -> float | None:
    """How far (m) the wrist and hand stay above a surface at height `surface` with the tool at
    the pose (Probe.clearance); None when the model cannot be loaded or the pose is out of
    reach."""
    p = probe(embodiment)
    if p is None:
        return None
    at = (float(position[0]), float(position[1]), float(position[2]) - surface)
    return p.clearance(at, tuple(quat))


def settled_clearance(embodiment: Embodiment, position: Sequence[float],
                      quat: Sequence[float], surface: float,
                      orientation_tolerance: float) -> float | None:
    """How far (m) the wrist and hand stay above a surface at height `surface` with the tool
    settled at the pose within `orientation_tolerance` (rad; Probe.settled_clearance); None
    when the model cannot be loaded or the pose is out of reach."""
    p = probe(embodiment)
    if p is None:
        return None
    at = (float(position[0]), float(position[1]), float(position[2]) - surface)
    return p.settled_clearance(at, tuple(float(v) for v in quat), float(orientation_tolerance))


@lru_cache(maxsize=256)
def mesh_box(mesh: str, scale: float, position: tuple[float, ...],
             orientation: tuple[float, ...]) -> tuple[list[float], list[float]] | None:
    """The axis-aligned bounding box of a mesh object (a pybullet_data URDF) placed as the ASM
    places it, as (centre, extents) in m: what the planner knows of the object from its model.
    A mesh's geometry need not sit on its URDF's origin (pybullet_data's duck at scale 0.6
    lies 2.6 cm along +y of it). None when the model does not load."""
    from mpc.sim.world.scene import SceneError, mesh_path
    from mpc.sim.world.world import _quiet_stdout, pb, quat_from_degrees

    try:
        path = mesh_path(mesh)
    except SceneError:
        return None
    client = pb.connect(pb.DIRECT)
    try:
        with _quiet_stdout():  # URDF warnings are printed from C
            body = pb.loadURDF(path, list(position), quat_from_degrees(list(orientation)),
                               globalScaling=scale, physicsClientId=client)
        low, high = pb.getAABB(body, physicsClientId=client)
        for link in range(pb.getNumJoints(body, physicsClientId=client)):
            lo, hi = pb.getAABB(body, link, physicsClientId=client)
            low = [min(a, b) for a, b in zip(low, lo, strict=True)]
            high = [max(a, b) for a, b in zip(high, hi, strict=True)]
    except pb.error:
        return None
    finally:
        pb.disconnect(client)
    centre = [round((a + b) / 2, 4) for a, b in zip(low, high, strict=True)]
    return centre, [round(b - a, 4) for a, b in zip(low, high, strict=True)]


def held_faces(embodiment: Embodiment, shape: str, axis: Sequence[float],
               towards: str | None = None, fraction: float = 0.0,
               ) -> dict[str, tuple[float, float]]:
    """Each finger's pad extent along the tool-frame `axis` where the object is held
    (Probe.held_faces); empty when the model cannot be loaded."""
    p = probe(embodiment)
    return {} if p is None else p.held_faces(shape, tuple(float(v) for v in axis), towards,
                                             fraction)


def pad_boxes(embodiment: Embodiment, shape: str, towards: str | None = None,
              fraction: float = 0.0) -> dict[str, tuple[tuple[float, ...], tuple[float, ...]]]:
    """The fingers' pads in `shape` (or `fraction` of the way to `towards`) as tool-frame boxes
    (Probe.pad_boxes); empty when the model cannot be loaded."""
    p = probe(embodiment)
    return {} if p is None else p.pad_boxes(shape, towards, fraction)
