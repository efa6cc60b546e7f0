"""Simulation stage: a robot model loaded alone in a headless client, to read what a description
needs from it (the joint tree, link frames and boxes at a configuration) and to solve inverse
kinematics for a chain; `mpc embodiment init` and `check` use it, never a run."""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from mpc.sim.robot.kinematics import Chain, quat_to_matrix
from mpc.sim.robot.urdf import mimic_joints
from mpc.sim.world.world import _quiet_stdout, load_model, pb, pybullet_data, quat_from_degrees


@dataclass(frozen=True)
class Joint:
    """One joint of the loaded body (pybullet's view: fixed joints included)."""

    index: int
    name: str
    type: int
    parent: int  # the parent link's index, -1 for the base link
    child: str  # the child link's name (its index is the joint's)
    lower: float
    upper: float
    effort: float
    velocity: float

    @property
    def movable(self) -> bool:
        return self.type != pb.JOINT_FIXED

    @property
    def limited(self) -> bool:
        return self.upper > self.lower

    @property
    def range(self) -> tuple[float, float]:
        """The travel (rad or m); +-pi for an unlimited revolute joint."""
        return (self.lower, self.upper) if self.limited else (-np.pi, np.pi)


def rotation_from_axes(x: Sequence[float], z: Sequence[float]) -> np.ndarray:
    """The rotation matrix with z along `z` and x along `x` made orthogonal to it."""
    zv = np.asarray(z, float) / np.linalg.norm(z)
    xv = np.asarray(x, float) - np.dot(x, zv) * zv
    xv /= np.linalg.norm(xv)
    return np.column_stack((xv, np.cross(zv, xv), zv))


# Tool orientations (task frame): pointing down with x along +y (the shipped robots' home), and a
# side approach along a horizontal direction with x pointing down.
STALL = 15  # IK iterations without progress after which a seed is given up
SEEDS = 4  # random IK seeds after the zero and middle poses (a seed is about 10 ms)
TOP_DOWN = rotation_from_axes((0.0, 1.0, 0.0), (0.0, 0.0, -1.0))


def side_approach(direction: Sequence[float]) -> np.ndarray:
    d = np.array([direction[0], direction[1], 0.0])
    if np.linalg.norm(d) < 1e-9:
        d = np.array([0.0, 1.0, 0.0])
    return rotation_from_axes((0.0, 0.0, -1.0), d)


class Probe:
    """A model loaded in its own DIRECT client at a base pose (task frame); `close()` when done.

    pb.error (with pybullet's own message) when the model does not load."""

    def __init__(self, urdf: str, base_position: Sequence[float] = (0.0, 0.0, 0.0),
                 base_orientation: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        from pybullet_utils.bullet_client import BulletClient

        with _quiet_stdout():
            self._bullet = BulletClient(connection_mode=pb.DIRECT)
        self.client = self._bullet
        self.client.setAdditionalSearchPath(pybullet_data.getDataPath())
        try:
            self.body = load_model(self.client, urdf, base_position,
                                   quat_from_degrees(base_orientation))
        except pb.error:
            self.close()
            raise
        self.base_position = np.asarray(base_position, float)
        self.mimics = mimic_joints(urdf)
        self.joints = [self._joint(j) for j in range(self.client.getNumJoints(self.body))]
        self.by_name = {j.name: j for j in self.joints}
        self.base_link = self.client.getBodyInfo(self.body)[0].decode()
        self.links = {self.base_link: -1, **{j.child: j.index for j in self.joints}}

    def _joint(self, j: int) -> Joint:
        info = self.client.getJointInfo(self.body, j)
        return Joint(j, info[1].decode(), int(info[2]), int(info[16]), info[12].decode(),
                     float(info[8]), float(info[9]), float(info[10]), float(info[11]))

    def close(self) -> None:
        self._bullet.disconnect()

    def __enter__(self) -> Probe:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- the tree --------------------------------------------------------------------------
    def children(self, link: int) -> list[Joint]:
        """The joints whose parent is `link` (index; -1 the base)."""
        return [j for j in self.joints if j.parent == link]

    def subtree(self, link: int) -> Iterator[Joint]:
        """Every joint below `link`, depth first."""
        for joint in self.children(link):
            yield joint
            yield from self.subtree(joint.index)

    def path(self, link: int, above: int = -1) -> list[Joint]:
        """The joints from `above` (exclusive) down to `link`, top first."""
        out = []
        while link >= 0 and link != above:
            joint = self.joints[link]
            out.append(joint)
            link = joint.parent
        return out[::-1]

    def move_base(self, position: Sequence[float], orientation: Sequence[float]) -> None:
        """Put the base link's frame at a task-frame pose (m, degrees); chains made later start
        there. (pybullet places a base by its centre of mass: the link's inertial offset is
        applied here, as loadURDF does.)"""
        dyn = self.client.getDynamicsInfo(self.body, -1)
        pos, orn = pb.multiplyTransforms(list(position), quat_from_degrees(orientation),
                                         dyn[3], dyn[4])
        self.client.resetBasePositionAndOrientation(self.body, pos, orn)
        self.base_position = np.asarray(position, float)

    def has_inertia(self, link: int) -> bool:
        return float(self.client.getDynamicsInfo(self.body, link)[0]) > 0.0

    # -- configurations --------------------------------------------------------------------
    def set(self, q: Mapping[str, float]) -> None:
        """Put joints (by name) at positions; mimic joints follow their leaders."""
        for name, value in q.items():
            self.client.resetJointState(self.body, self.by_name[name].index, float(value))
        for m in self.mimics:
            if m["follows"] in q and m["joint"] in self.by_name:
                value = m["ratio"] * float(q[m["follows"]]) + m["offset"]
                self.client.resetJointState(self.body, self.by_name[m["joint"]].index, value)

    def frame(self, link: int) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix of a link's URDF frame."""
        if link < 0:
            pos, orn = self.client.getBasePositionAndOrientation(self.body)
        else:
            st = self.client.getLinkState(self.body, link, computeForwardKinematics=1)
            pos, orn = st[4], st[5]
        return np.asarray(pos, float), quat_to_matrix(orn)

    def box(self, link: int) -> tuple[np.ndarray, np.ndarray]:
        """The link's axis-aligned bounding box (world, m)."""
        lo, hi = self.client.getAABB(self.body, link)
        return np.asarray(lo, float), np.asarray(hi, float)

    def centre(self, link: int) -> np.ndarray:
        lo, hi = self.box(link)
        return 0.5 * (lo + hi)

    def group(self, link: int) -> list[int]:
        """The link and every link fixed below it (sensors.rigid_group: what its pad reads)."""
        from mpc.sim.robot.sensors import rigid_group

        return rigid_group(self.client, self.body, link)

    def group_box(self, link: int) -> tuple[np.ndarray, np.ndarray]:
        """The box around a link's rigid group (`group`: its links' boxes; world, m)."""
        boxes = [self.box(k) for k in self.group(link)]
        return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)

    def group_centre(self, link: int) -> np.ndarray:
        lo, hi = self.group_box(link)
        return 0.5 * (lo + hi)

    # -- kinematics ------------------------------------------------------------------------
    def chain(self, link: str, arm: Sequence[str], xyz: Sequence[float] = (0.0, 0.0, 0.0),
              rpy: Sequence[float] | None = None) -> Chain:
        """The kinematic chain of the arm joints to `link` with a tool offset (m, degrees)."""
        tool = (list(xyz), None if rpy is None else quat_from_degrees(rpy))
        if rpy is None and any(abs(v) > 0 for v in xyz):
            tool = (list(xyz), [0.0, 0.0, 0.0, 1.0])
        return Chain(self.client, self.body, self.links[link],
                     [self.by_name[n].index for n in arm], tool=tool)

    def limits(self, arm: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
        ranges = [self.by_name[n].range for n in arm]
        return np.array([r[0] for r in ranges]), np.array([r[1] for r in ranges])

    def ik(self, chain: Chain, arm: Sequence[str], position: Sequence[float],
           rotation: np.ndarray | None, seeds: Sequence[Sequence[float]],
           tolerance: float = 1e-3, free_yaw: bool = False) -> np.ndarray | None:
        """Arm joints putting the chain's end at the pose (within `tolerance`, m and rad; with
        `free_yaw` any turn about the tool axis), from the first seed that converges; None when
        none does."""
        lo, hi = self.limits(arm)
        for seed in seeds:
            q, err = chain.ik(position, rotation, seed, lo, hi, free_yaw=free_yaw, stall=STALL)
            if err <= tolerance:
                return q
        return None

    def default_seeds(self, arm: Sequence[str]) -> list[np.ndarray]:
        lo, hi = self.limits(arm)
        mid = 0.5 * (lo + hi)
        rng = np.random.default_rng(0)
        return [np.clip(np.zeros(len(arm)), lo, hi), mid,
                *(lo + (hi - lo) * rng.uniform(0.2, 0.8, len(arm)) for _ in range(SEEDS))]


def snap_axis(rotation: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """The axis of `rotation` (signed) closest to `direction`, in that frame's coordinates."""
    local = rotation.T @ direction
    k = int(np.argmax(np.abs(local)))
    axis = np.zeros(3)
    axis[k] = np.sign(local[k]) or 1.0
    return axis


def rpy_degrees(r: np.ndarray) -> list[float]:
    """Extrinsic XYZ roll, pitch, yaw (degrees) of a rotation matrix (pybullet's convention)."""
    pitch = float(np.arcsin(-np.clip(r[2, 0], -1.0, 1.0)))
    roll = float(np.arctan2(r[2, 1], r[2, 2]))
    yaw = float(np.arctan2(r[1, 0], r[0, 0]))
    return [_snap_angle(float(np.degrees(v))) for v in (roll, pitch, yaw)]


def _snap_angle(degrees: float) -> float:
    """An angle rounded to 0.001 degrees, or to the multiple of 15 degrees within 0.5 of it
    (mesh boxes give 134.987 for a hand turned by 135)."""
    nearest = 15.0 * round(degrees / 15.0)
    return (nearest if abs(degrees - nearest) < 0.5 else round(degrees, 3)) + 0.0


APPROACHES = ("top-down", "side")


def _turned(rotation: np.ndarray, degrees: float) -> np.ndarray:
    a = np.radians(degrees)
    turn = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
    return rotation @ turn


def approach(name: str, point: Sequence[float], base: Sequence[float]) -> list[np.ndarray]:
    """The tool rotations an approach may take at a point, four turns about the tool axis (any
    will do): "top-down" (the tool axis down) or "side" (horizontal, away from the base)."""
    axis = TOP_DOWN if name == "top-down" else side_approach(np.subtract(point, base))
    return [_turned(axis, a) for a in (0.0, 90.0, -90.0, 180.0)]


class Reach:
    """IK of one chain over a box: each approach is solved at the box's centre from many seeds,
    then followed in small steps to each corner (continuation: damped least squares converges
    from a nearby solution where it stalls from far away)."""

    def __init__(self, probe: Probe, chain: Chain, arm: Sequence[str], base: Sequence[float]) -> None:
        self.probe, self.chain, self.arm = probe, chain, list(arm)
        self.base = np.asarray(base, float)
        self.seeds = probe.default_seeds(self.arm)
        self._centres: dict[tuple[float, ...], dict[str, np.ndarray | None]] = {}

    def solve(self, point: Sequence[float], name: str,
              seeds: Sequence[np.ndarray] | None = None) -> np.ndarray | None:
        """IK for an approach at a point: each of its rotations from every seed; with `seeds`
        given (a nearby solution), any turn about the tool axis from those seeds only."""
        rotations = approach(name, point, self.base)
        if seeds is not None:
            return self.probe.ik(self.chain, self.arm, point, rotations[0], seeds,
                                 free_yaw=True)
        for rotation in rotations:
            q = self.probe.ik(self.chain, self.arm, point, rotation, self.seeds)
            if q is not None:
                return q
        return None

    def _centre(self, centre: np.ndarray, names: Sequence[str]) -> dict[str, np.ndarray | None]:
        solved = self._centres.setdefault(tuple(np.round(centre, 6)), {})
        for name in names:
            if name not in solved:
                solved[name] = self.solve(centre, name)
        return solved

    def missed(self, low: Sequence[float], high: Sequence[float], first: bool = False,
               names: Sequence[str] = APPROACHES) -> list[tuple[list[float], str]]:
        """(point, approach) pairs of the box's centre and corners that IK cannot reach with
        the approaches `names`; with `first`, stop at the first one."""
        points = corners(low, high)
        centre = np.asarray(points[0], float)
        start = self._centre(centre, names)
        out = []
        for point in points:
            for name in names:
                if not self._follow(start[name], centre, np.asarray(point, float), name):
                    out.append((point, name))
                    if first:
                        return out
        return out

    def _follow(self, q: np.ndarray | None, a: np.ndarray, b: np.ndarray, name: str) -> bool:
        if q is not None:
            for t in (0.25, 0.5, 0.75, 1.0):
                q = self.solve(a + t * (b - a), name, [q])
                if q is None:
                    break
            if q is not None:
                return True
        return self.solve(b, name) is not None


def corners(low: Sequence[float], high: Sequence[float]) -> list[list[float]]:
    """The centre and the eight corners of a box."""
    lo, hi = np.asarray(low, float), np.asarray(high, float)
    out = [(0.5 * (lo + hi)).tolist()]
    for k in range(8):
        out.append([float(hi[i] if (k >> i) & 1 else lo[i]) for i in range(3)])
    return out
