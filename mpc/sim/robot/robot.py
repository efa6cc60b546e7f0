"""Simulation stage: a Robot loads an embodiment's URDF and offers the common arm interface."""

from __future__ import annotations

import hashlib
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mpc.resources import data_dir
from mpc.sim.robot.hands import make_hand
from mpc.sim.robot.kinematics import (  # re-exported: controllers use them through robot
    Chain,
    cross3,
    quat_multiply,
    quat_to_matrix,
    rotation_error,
)
from mpc.sim.robot.sensors import TactilePads, WristFT
from mpc.sim.robot.urdf import mimic_joints
from mpc.sim.world.world import World, load_model, pb, quat_from_degrees

__all__ = ["Robot", "quat_multiply", "quat_to_matrix", "resolve_urdf", "rotation_error"]

Pose = tuple[np.ndarray, np.ndarray]
# s: how far ahead a velocity command is checked against the joint limits: the longest control
# period of the shipped catalogues (30 Hz). A command persists in the motors until the next
# control tick replaces it, so a joint must not reach its limit before then.
LIMIT_HORIZON = 1.0 / 30.0
# Bullet's collision filter groups (btBroadphaseProxy): pybullet's static group, and one of
# the robot's own for its moving links (Robot._filter_own_pairs)
STATIC_GROUP = 2
ROBOT_GROUP = 64
IK_SEEDS = 12  # fixed postures IK retries from when the current one and home find no solution


def resolve_urdf(urdf: str, base_dir: Path) -> str:
    """A loadable path for a model: `pybullet_data:NAME`, or a URDF relative to `base_dir`,
    inside the allowed model roots (mpc.sim.world.models: refused elsewhere); `package://`
    meshes rewritten in a private, hash-checked cache."""
    from mpc.sim.world import models

    return models.loadable(urdf, base_dir)


def tool_frame(tool: str | Mapping[str, Any]) -> dict[str, Any]:
    """The description's `arm.tool` (a link name, or `{link, xyz: m, rpy: degrees}`) as
    `{link, xyz, rpy}`; `rpy` is None for a bare link (no offset to apply)."""
    if isinstance(tool, str):
        return {"link": tool, "xyz": [0.0, 0.0, 0.0], "rpy": None}
    return {"link": tool["link"], "xyz": [float(v) for v in tool.get("xyz", (0, 0, 0))],
            "rpy": [float(v) for v in tool.get("rpy", (0, 0, 0))]}


class Robot:
    """An arm + hand from an embodiment description, placed at its task-frame base pose.

    Hands and sensors see it as a `RobotModel` (mpc.sim.robot.interface).

    Readings (joints, tool pose, wrist F/T, pads) are taken lazily, at most once per physics
    tick; commands go straight to pybullet's joint motors and persist until replaced.
    `visuals=False` loads the model without its visual shapes (pybullet's
    URDF_IGNORE_VISUAL_SHAPES: 5 of the 8.5 ms uji's model takes to load), for a world that
    never renders the robot; collisions, masses and inertias are the same.
    """

    def __init__(
        self,
        world: World,
        description: Mapping[str, Any],
        base_dir: str | Path | None = None,
        seed: int | None = None,
        visuals: bool = True,
    ) -> None:
        self.world = world
        self._visuals = visuals
        self.clock = world  # the clock hands and sensors see (RobotModel)
        self.client = world.fast  # the BulletClient's API, bound once per function
        self.description = description
        self.name = str(description.get("name", "robot"))
        self.id = self._load(base_dir)
        self._index_joints()
        self._filter_own_pairs()
        arm = description["arm"]
        self.arm = np.array([self.joint_index(n) for n in arm["joints"]])
        tool = tool_frame(arm["tool"])
        self.tool_link = self.link_index(tool["link"])
        self._tool_offset: tuple[list[float], list[float] | None] = (
            tool["xyz"], None if tool["rpy"] is None else quat_from_degrees(tool["rpy"]))
        self.flange_link = self.link_index(arm.get("flange", tool["link"]))
        self.home = np.array(arm.get("home", [0.0] * len(self.arm)), dtype=float)
        self.max_joint_velocity = np.array(
            arm.get("max_joint_velocity", self.joint_velocity_limits[self._arm_dof]), dtype=float)
        self.arm_forces = self.joint_efforts[self._arm_dof].copy()
        self._arm_list = self.arm.tolist()
        self._arm_force_list = self.arm_forces.tolist()
        cols = self._arm_dof
        contiguous = np.array_equal(cols, np.arange(cols[0], cols[0] + len(cols)))
        self._arm_cols: slice | np.ndarray = (
            slice(int(cols[0]), int(cols[0]) + len(cols)) if contiguous else cols)
        self._vel_limits = self.max_joint_velocity.tolist()
        self._eye6 = np.eye(6)
        self._ik_seeds: list[np.ndarray] | None = None
        self._zeros_all = [0.0] * len(self.movable)
        self._jac = np.zeros((6, len(self.movable)))
        self._inv_vel_list = (1.0 / self.max_joint_velocity).tolist()
        self._eye_arm = np.eye(len(self.arm))
        self._arm_lower = self.lower[self._arm_dof]
        self._arm_upper = self.upper[self._arm_dof]
        self._bounded = self._arm_lower < self._arm_upper  # pybullet: lower >= upper is unlimited
        self._lower_list, self._upper_list = self._arm_lower.tolist(), self._arm_upper.tolist()
        self._bounded_list = self._bounded.tolist()
        self.dls_damping = 0.02
        self.dls_max_age = 24  # ticks (0.1 s): the Jacobian changes little in that time
        self._init_readings()
        self._tool_local = self._local_position(self.tool_link, self._tool_offset[0])
        self._base_rotation = quat_to_matrix(self.client.getBasePositionAndOrientation(self.id)[1])
        self.chain = Chain(self.client, self.id, self.tool_link, self.arm.tolist(),
                           tool=self._tool_offset)
        self.reset(self.home)
        rng = np.random.default_rng([world.seed if seed is None else seed, 7])
        sensors = description.get("sensors") or {}
        self.wrist_ft = WristFT.from_description(self, sensors.get("wrist_ft"), rng)
        self.tactile = TactilePads.from_description(self, sensors.get("tactile"), rng)
        if self.wrist_ft is not None:
            self._read_list = [*self.movable, self.wrist_ft.joint]
        self.hand = make_hand(self, description.get("hand") or {})

    # -- loading ---------------------------------------------------------------------------
    def _load(self, base_dir: str | Path | None) -> int:
        if base_dir is None:
            base_dir = data_dir("embodiments")
        model = self.description["model"]
        urdf = resolve_urdf(str(model["urdf"]), Path(base_dir))
        tf = self.description.get("task_frame") or {}
        pos = list(tf.get("base_position", [0.0, 0.0, 0.0]))
        orn = quat_from_degrees(tf.get("base_orientation", [0, 0, 0]))
        flags = pb.URDF_USE_INERTIA_FROM_FILE if model.get("inertia_from_file") else 0
        self.mimics = mimic_joints(urdf)
        digest = hashlib.sha256(Path(urdf).read_bytes())
        digest.update(repr((pos, orn, flags)).encode())
        self.model_key = digest.hexdigest()
        if not self._visuals:  # no effect on collisions, masses or inertias (the same key)
            flags |= pb.URDF_IGNORE_VISUAL_SHAPES
        return load_model(self.client, urdf, pos, orn, flags=flags)

    def _index_joints(self) -> None:
        c = self.client
        self.joints: dict[str, int] = {}
        self.links: dict[str, int] = {c.getBodyInfo(self.id)[0].decode(): -1}
        movable, lower, upper, effort, vel = [], [], [], [], []
        for j in range(c.getNumJoints(self.id)):
            info = c.getJointInfo(self.id, j)
            self.joints[info[1].decode()] = j
            self.links[info[12].decode()] = j
            if info[2] != pb.JOINT_FIXED:
                movable.append(j)
                lower.append(info[8])
                upper.append(info[9])
                effort.append(info[10] if info[10] > 0 else 100.0)
                vel.append(info[11] if info[11] > 0 else 2.0)
        self.movable = movable
        self._dof_of = {j: k for k, j in enumerate(movable)}
        self.lower, self.upper = np.array(lower), np.array(upper)
        self.joint_efforts, self.joint_velocity_limits = np.array(effort), np.array(vel)
        self._read_list = list(movable)
        self._reaction: tuple[float, ...] = (0.0,) * 6
        self._q = np.zeros(len(movable))
        self._qd: np.ndarray | None = np.zeros(len(movable))
        self._states: tuple[Any, ...] = ()

    def _filter_own_pairs(self) -> None:
        """Keep pairs of the robot's own links out of Bullet's broadphase.

        They never touch: the model is loaded without URDF_USE_SELF_COLLISION, so the
        narrowphase refuses every such pair (btMultiBodyLinkCollider::checkCollideWithOverride),
        yet the broadphase still finds each pair whose boxes overlap (a hand's links, a wrist's,
        every joint's two neighbours), adds it to the pair cache, sorts it with the others
        (deterministicOverlappingPairs) and dispatches it, every step. A pair is kept only if
        each collider's group is in the other's mask; pybullet puts a moving link in group 1
        (mask: all) and a fixed base or a static body in group 2 (mask: all but 2). Here the
        moving links take group ROBOT_GROUP with a mask of all but it, and the fixed base (and
        a massless link, static too) keeps group 2 with a mask of all but 2 and ROBOT_GROUP:
        the robot's links still meet every object, obstacle and the table (whose groups are 1
        and 2) and nothing of its own. Every World builds one Robot; a second one in the same
        world would need a group of its own (with this one they would not meet).
        Not byte for byte the same in every trial: bench/identity.py --ignore
        setCollisionFilterGroupMask gives equal digests on its 30 runs, but of the grasp
        campaign's 680 trials (seed 0) one differs (robust nominal blob 3: lifted 0.164
        instead of 0.1645 m, the pads' forces at the judged grasp [0.0, 8.04, 7.86] instead of
        [0.75, 8.02, 7.27] N, the same outcome): with fewer pairs in the cache Bullet meets the
        remaining contacts in another order, as valid a solution of the same contact problem."""
        c = self.client
        everything = -1
        for link in (-1, *range(c.getNumJoints(self.id))):
            if not c.getCollisionShapeData(self.id, link):
                continue  # no collider (a tool frame, a flange without geometry)
            if link < 0 or c.getDynamicsInfo(self.id, link)[0] <= 0:  # fixed base, massless
                c.setCollisionFilterGroupMask(self.id, link, STATIC_GROUP,
                                              everything & ~STATIC_GROUP & ~ROBOT_GROUP)
            else:
                c.setCollisionFilterGroupMask(self.id, link, ROBOT_GROUP,
                                              everything & ~ROBOT_GROUP)

    def joint_index(self, name: str) -> int:
        """Joint index by URDF name."""
        if name not in self.joints:
            raise KeyError(f"{self.name}: no joint {name!r} (have {sorted(self.joints)})")
        return self.joints[name]

    def link_index(self, name: str) -> int:
        """Link index by URDF name (-1 for the base link)."""
        if name not in self.links:
            raise KeyError(f"{self.name}: no link {name!r} (have {sorted(self.links)})")
        return self.links[name]

    def dof(self, joints: Sequence[int]) -> np.ndarray:
        """Positions of the given joint indices within the movable-DOF vector."""
        return np.array([self._dof_of[j] for j in joints], dtype=int)

    @property
    def _arm_dof(self) -> np.ndarray:
        return self.dof(self.arm)

    def _local_position(self, link: int, point: Sequence[float] = (0.0, 0.0, 0.0)) -> list[float]:
        """A point of the link frame (m) expressed in the link's inertial frame (for
        calculateJacobian)."""
        if link < 0:
            return [float(v) for v in point]
        st = self.client.getLinkState(self.id, link)
        inv_p, inv_q = pb.invertTransform(st[2], st[3])
        local, _ = pb.multiplyTransforms(inv_p, inv_q, list(point), [0.0, 0.0, 0.0, 1.0])
        return list(local)

    def reset(self, q: Sequence[float]) -> None:
        """Set the arm joints (setup only, never during a run) and hold them there."""
        for j, v in zip(self.arm, q, strict=True):
            self.client.resetJointState(self.id, int(j), float(v))
        self.invalidate()
        self.set_joint_targets(np.asarray(q, dtype=float))

    # -- state -----------------------------------------------------------------------------
    def _init_readings(self) -> None:
        """The readings kept for one tick (joints, tool pose and axes, link states, contacts)
        and the damped pseudo-inverse, none taken yet."""
        self._dls: tuple[int, np.ndarray, np.ndarray | None] | None = None
        self._tick = -1
        self._pose_tick = -1
        self._contacts_tick = -1
        self._links_tick = -1
        self._link_states: dict[int, tuple[Any, ...]] = {}
        self._rotation: np.ndarray | None = None
        self._contacts: tuple[Any, ...] = ()
        self._by_link: dict[int, list[Any]] = {}
        self._pose: Pose = (np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))
        self._orn: Sequence[float] = (0.0, 0.0, 0.0, 1.0)

    def invalidate(self) -> None:
        """Forget cached readings (after resetJointState during setup)."""
        self._tick = -1
        self._pose_tick = -1
        self._contacts_tick = -1
        self._links_tick = -1
        self._dls = None

    def _read_joints(self) -> None:
        states = self.client.getJointStates(self.id, self._read_list)
        n = len(self.movable)
        if len(states) > n:
            self._reaction = states[-1][2]
        self._states = states
        self._q = np.array([st[0] for st in states[:n]])
        self._qd = None  # built when asked: most ticks read positions only
        self._tick = self.world.tick

    def _fresh(self) -> None:
        if self._tick != self.world.tick:
            self._read_joints()

    @property
    def q_all(self) -> np.ndarray:
        """Positions of every movable joint (this tick)."""
        if self._tick != self.world.tick:
            self._read_joints()
        return self._q

    @property
    def qd_all(self) -> np.ndarray:
        """Velocities of every movable joint (this tick)."""
        if self._tick != self.world.tick:
            self._read_joints()
        if self._qd is None:
            self._qd = np.array([st[1] for st in self._states[:len(self.movable)]])
        return self._qd

    def reaction(self) -> tuple[float, ...]:
        """The wrist sensor joint's reaction wrench of the last step (raw pybullet order)."""
        self._fresh()
        return self._reaction

    def joint_positions(self) -> np.ndarray:
        """Arm joint positions (rad)."""
        return self.q_all[self._arm_cols]

    def tool_pose(self) -> Pose:
        """Tool frame position and quaternion [x, y, z, w] in the task frame."""
        if self._pose_tick != self.world.tick:
            st = self.link_state(self.tool_link)
            pos, orn = st[4], st[5]
            if self._tool_offset[1] is not None:
                pos, orn = pb.multiplyTransforms(pos, orn, *self._tool_offset)
            self._pose = (np.array(pos), np.array(orn))
            self._orn = orn  # pybullet's tuple: tool_rotation passes it back as it came
            self._rotation = None
            self._pose_tick = self.world.tick
        return self._pose

    def tool_rotation(self) -> np.ndarray:
        """The tool frame's axes (columns, task frame): pybullet's matrix of the `tool_pose`
        quaternion, computed once a tick for the sensors and the hand (read-only)."""
        self.tool_pose()
        if self._rotation is None:
            # the quaternion as pybullet gave it (a tuple of the same floats as the pose's
            # array: pybullet reads a tuple in 1 us, a numpy array element by element in 2)
            rot = np.array(self.client.getMatrixFromQuaternion(self._orn)).reshape(3, 3)
            rot.flags.writeable = False
            self._rotation = rot
        return self._rotation

    def link_state(self, link: int) -> tuple[Any, ...]:
        """`getLinkState(link, computeForwardKinematics=1)` of this tick, kept until the tick
        moves on (or `invalidate`): the joint encoders and the forward kinematics give it, and
        they change only in a step."""
        if self._links_tick != self.world.tick:
            self._link_states = {}
            self._links_tick = self.world.tick
        st = self._link_states.get(link)
        if st is None:
            st = self._link_states[link] = self.client.getLinkState(
                self.id, link, computeForwardKinematics=1)
        return st

    def link_states(self, links: Sequence[int]) -> list[tuple[Any, ...]]:
        """`link_state` of several links; those not read this tick in one getLinkStates call
        (one forward-kinematics pass instead of one per link; the same numbers, bit for bit)."""
        if self._links_tick != self.world.tick:
            self._link_states = {}
            self._links_tick = self.world.tick
        cache = self._link_states
        missing = [link for link in dict.fromkeys(links) if link not in cache]
        if len(missing) > 1:
            read = self.client.getLinkStates(self.id, missing, computeForwardKinematics=1)
            cache.update(zip(missing, read, strict=True))
        elif missing:
            cache[missing[0]] = self.client.getLinkState(
                self.id, missing[0], computeForwardKinematics=1)
        return [cache[link] for link in links]

    def tool_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Tool linear (m/s) and angular (rad/s) velocity in the task frame."""
        st = self.client.getLinkState(self.id, self.tool_link, computeLinkVelocity=1,
                                      computeForwardKinematics=1)
        v, w = np.array(st[6]), np.array(st[7])
        if self._tool_offset[1] is not None:  # the tool point's velocity: v + w x r
            v = v + np.array(cross3(w, self.tool_pose()[0] - np.array(st[4])))
        return v, w

    def contacts(self) -> tuple[Any, ...]:
        """Every contact point of the last physics step with the robot as body A
        (`getContactPoints(bodyA=robot)`: pybullet's tuples), read once per step and shared by
        the pads, the wrist sensor and the hand. Contacts change only in a step, so a reading
        is kept until the world's tick moves on (or `invalidate`)."""
        if self._contacts_tick != self.world.tick:
            self._contacts = self.client.getContactPoints(bodyA=self.id)
            self._by_link = {}
            for pt in self._contacts:
                self._by_link.setdefault(pt[3], []).append(pt)
            self._contacts_tick = self.world.tick
        return self._contacts

    def contacts_by_link(self) -> dict[int, list[Any]]:
        """`contacts` by the robot's link (field 3), each in pybullet's order: what
        `getContactPoints(bodyA=robot, linkIndexA=link)` answers, from one query a step."""
        self.contacts()
        return self._by_link

    def link_pose(self, link: int) -> Pose:
        """World pose of a link frame: this tick's `link_state` (the same query, kept for the
        tick: the controllers ask for the pads' poses the firmware's lever pass read)."""
        st = self.link_state(link)
        return np.array(st[4]), np.array(st[5])

    # -- commands --------------------------------------------------------------------------
    def set_joint_targets(
        self,
        q: Sequence[float],
        velocities: Sequence[float] | None = None,
    ) -> None:
        """Position-control the arm joints to `q` (optionally with feed-forward velocities)."""
        n = len(self.arm)
        self.client.setJointMotorControlArray(
            self.id, self.arm.tolist(), pb.POSITION_CONTROL,
            targetPositions=[float(v) for v in q],
            targetVelocities=[0.0] * n if velocities is None else [float(v) for v in velocities],
            forces=self.arm_forces.tolist(),
            positionGains=[0.2] * n,
            velocityGains=[1.0] * n,
        )

    def jacobian(self) -> np.ndarray:
        """6 x n_arm geometric Jacobian of the tool frame origin (task frame)."""
        jl, ja = self.client.calculateJacobian(
            self.id, self.tool_link, self._tool_local, self.q_all.tolist(), self._zeros_all,
            self._zeros_all)
        jac = self._jac
        jac[:3], jac[3:] = jl, ja
        rb = self._base_rotation  # calculateJacobian answers in the base frame
        return np.vstack((rb @ jac[:3, self._arm_cols], rb @ jac[3:, self._arm_cols]))

    def set_tool_velocity(
        self,
        v_lin: Sequence[float],
        w_ang: Sequence[float] = (0.0, 0.0, 0.0),
        nullspace_gain: float = 0.5,
    ) -> np.ndarray:
        """Track a tool twist (task frame) by damped least squares; returns the joint velocities.

        The damped pseudo-inverse is recomputed when older than `dls_max_age` ticks (the
        Jacobian changes little between control ticks; position feedback absorbs the rest).
        Redundant arms also pull towards `home` in the Jacobian's null space."""
        pinv, null = self._damped_pinv()
        twist = np.concatenate((v_lin, w_ang))
        qd = pinv @ twist
        if null is not None and nullspace_gain > 0:
            qd += null @ (nullspace_gain * (self.home - self.joint_positions()))
        qd = self._respect_limits(qd, twist, nullspace_gain)
        values = qd.tolist()  # plain floats: the same products and quotients, no numpy calls
        scale = max([abs(v) * inv for v, inv in zip(values, self._inv_vel_list, strict=True)])
        if scale > 1.0 and not any(map(math.isnan, values)):  # numpy's max is NaN with a NaN
            values = [v / scale for v in values]
            qd = np.array(values)
        self._command_velocity_list(values)
        return qd

    def _respect_limits(self, qd: np.ndarray, twist: np.ndarray, gain: float) -> np.ndarray:
        """`qd` with no joint driven past its limit within LIMIT_HORIZON: a joint that would be
        is slowed to arrive at the limit (stopped when there) and the twist re-solved by damped
        least squares over the other joints (clamping and re-solving, repeated while another
        joint would pass its limit). pybullet stops a joint at its URDF limit whatever the
        motor asks, so without this the twist loses that joint's share and the tool drifts off
        its line (the Panda's side grasp along +y, joint 5 at -170 degrees). Commands that keep
        every joint inside its range are returned unchanged (the same array)."""
        q = self.joint_positions()
        # the check first in plain floats (the same product and sum per joint as numpy's
        # elementwise q + qd * LIMIT_HORIZON, so the same bits; ~2 us against numpy's ~7):
        # most commands keep every joint inside its range
        for qi, vi, low, high, bounded in zip(q.tolist(), qd.tolist(), self._lower_list,
                                              self._upper_list, self._bounded_list,
                                              strict=True):
            r = qi + vi * LIMIT_HORIZON
            if bounded and (r > high or r < low):
                break
        else:
            return qd
        lo, hi = self._arm_lower, self._arm_upper
        reach = q + qd * LIMIT_HORIZON
        over = self._bounded & ((reach > hi) | (reach < lo))
        jac = self.jacobian()
        fixed = np.zeros(len(qd), dtype=bool)
        out = qd.copy()
        while over.any():
            fixed |= over
            # the fastest speed that arrives at the limit at the horizon (0 at or past it)
            out[fixed] = np.where(out[fixed] > 0, np.maximum(hi[fixed] - q[fixed], 0.0),
                                  np.minimum(lo[fixed] - q[fixed], 0.0)) / LIMIT_HORIZON
            free = ~fixed
            if not free.any():
                break
            jf = jac[:, free]
            rest = twist - jac[:, fixed] @ out[fixed]
            pinv = np.linalg.solve(jf @ jf.T + (self.dls_damping**2) * self._eye6, jf).T
            sol = pinv @ rest
            if free.sum() > 6 and gain > 0:
                sol += (np.eye(int(free.sum())) - pinv @ jf) @ (gain * (self.home - q)[free])
            out[free] = sol
            reach = q + out * LIMIT_HORIZON
            over = free & self._bounded & ((reach > hi) | (reach < lo))
        return out

    def _damped_pinv(self) -> tuple[np.ndarray, np.ndarray | None]:
        tick = self.world.tick
        if self._dls is not None and 0 <= tick - self._dls[0] < self.dls_max_age:
            return self._dls[1], self._dls[2]
        jac = self.jacobian()
        jjt = jac @ jac.T + (self.dls_damping**2) * self._eye6
        pinv = np.linalg.solve(jjt, jac).T
        null = self._eye_arm - pinv @ jac if len(self.arm) > 6 else None
        self._dls = (tick, pinv, null)
        return pinv, null

    def set_joint_velocities(self, qd: Sequence[float]) -> None:
        """Velocity-control the arm joints (rad/s, clipped to the description's limits)."""
        values = qd.tolist() if isinstance(qd, np.ndarray) else [float(v) for v in qd]
        self.client.setJointMotorControlArray(
            self.id, self._arm_list, pb.VELOCITY_CONTROL,
            targetVelocities=[min(max(v, -lim), lim)
                              for v, lim in zip(values, self._vel_limits, strict=True)],
            forces=self._arm_force_list)

    def _command_velocity_list(self, qd: list[float]) -> None:
        self.client.setJointMotorControlArray(
            self.id, self._arm_list, pb.VELOCITY_CONTROL,
            targetVelocities=qd, forces=self._arm_force_list)

    def stop(self) -> None:
        """Stop the arm: zero joint velocities (Eq. 3-5's v = 0)."""
        self.set_joint_velocities(np.zeros(len(self.arm)))

    def hold_position(self) -> None:
        """Servo the arm to stay at its current joint positions."""
        self.set_joint_targets(self.joint_positions())

    def ik(self, position: Sequence[float], orientation: Sequence[float] | None = None,
           seed: Sequence[float] | None = None, tolerance: float = 1e-4) -> np.ndarray | None:
        """Arm joint positions putting the tool at the pose, or None if unreachable.

        Damped least squares on the numpy kinematic model, seeded from `seed` (default: the
        current joints), retried from home, half-way between, and then from IK_SEEDS fixed
        postures spread over the joint ranges (the same ones every run: deterministic); the
        solution closest to the seed wins. Local DLS from home alone misses poses that need
        the wrist turned far from it (a side approach on the Melfa)."""
        rot = None if orientation is None else quat_to_matrix(orientation)
        lo, hi = self.lower[self._arm_dof], self.upper[self._arm_dof]
        start = self.joint_positions() if seed is None else np.asarray(seed, float)
        best: np.ndarray | None = None
        seeds = (start, self.home, 0.5 * (start + self.home), *self._spread_seeds(lo, hi))
        for k, s0 in enumerate(seeds):
            if k >= 3 and best is not None:
                break  # the fixed postures only when neither start nor home found one
            q, err = self.chain.ik(position, rot, s0, lo, hi)
            if err <= tolerance and (
                    best is None or np.linalg.norm(q - start) < np.linalg.norm(best - start)):
                best = q
            if best is not None and k == 0:
                break
        return best

    def _spread_seeds(self, lo: np.ndarray, hi: np.ndarray) -> list[np.ndarray]:
        """IK_SEEDS postures from a fixed-seed RNG over the (finite part of the) joint ranges."""
        if self._ik_seeds is None:
            rng = np.random.default_rng(0)
            low, high = np.maximum(lo, -np.pi), np.minimum(hi, np.pi)
            self._ik_seeds = [rng.uniform(low, high) for _ in range(IK_SEEDS)]
        return self._ik_seeds

    # -- sensors ---------------------------------------------------------------------------
    @property
    def has_wrist_ft(self) -> bool:
        """Whether the embodiment has a wrist force-torque sensor."""
        return self.wrist_ft is not None

    def wrist_wrench(self) -> np.ndarray | None:
        """Tared, filtered wrist wrench [Fx, Fy, Fz, Tx, Ty, Tz] in tool axes, or None."""
        return None if self.wrist_ft is None else self.wrist_ft.wrench()

    def tare(self) -> None:
        """Zero the wrist F/T at the current load (and the pads' load reference)."""
        if self.wrist_ft is not None:
            self.wrist_ft.tare()
        if self.tactile is not None:
            self.tactile.tare()

    def pad_forces(self) -> dict[str, float]:
        """Filtered normal force (N) on each tactile pad, by link name."""
        return {} if self.tactile is None else self.tactile.forces()

    def pad_force_vectors(self) -> dict[str, np.ndarray]:
        """Filtered normal force (world frame, N) on each tactile pad, by link name."""
        return {} if self.tactile is None else self.tactile.vectors()
