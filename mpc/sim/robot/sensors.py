"""Simulation stage: the robot's sensors: a tared, filtered wrist F/T and summed tactile pads."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from mpc.sim.robot.interface import RobotModel
from mpc.sim.world.world import pb

GRAVITY = np.array([0.0, 0.0, -9.81])


def low_pass_alpha(cutoff_hz: float, dt: float) -> float:
    """Smoothing factor of a first-order low-pass filter sampled every `dt` seconds."""
    if cutoff_hz <= 0:
        return 1.0
    return float(1.0 - np.exp(-2.0 * np.pi * cutoff_hz * dt))


def _matrix(q: Sequence[float]) -> np.ndarray:
    return np.asarray(pb.getMatrixFromQuaternion(q)).reshape(3, 3)


class LowPass:
    """First-order IIR low-pass filter over a vector signal, sampled every k base periods."""

    def __init__(self, size: int, cutoff_hz: float, dt: float) -> None:
        self.alpha = low_pass_alpha(cutoff_hz, dt)
        self.value = np.zeros(size)
        self._primed = False
        self._gain: dict[int, float] = {}

    def __call__(self, x: np.ndarray, k: int = 1) -> np.ndarray:
        """Feed a sample taken `k` base periods after the previous one."""
        if not self._primed:
            self.value = np.array(x, dtype=float)
            self._primed = True
            return self.value
        gain = self._gain.get(k)
        if gain is None:
            gain = self._gain[k] = 1.0 - (1.0 - self.alpha) ** max(k, 1)
        self.value += gain * (x - self.value)
        return self.value


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """3-vector cross product (np.cross is slow for single vectors), in plain floats (numpy's
    scalars cost ~0.1 us an operation; float64 products and differences are the same bits)."""
    (ax, ay, az), (bx, by, bz) = a.tolist(), b.tolist()
    return np.array([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])


Vec3 = tuple[float, float, float]


def contact_force_on_a(pt: Sequence[Any]) -> np.ndarray:
    """The force (world, N) one point of `getContactPoints(bodyA=...)` puts on body A.

    pybullet turns the normal (field 7) towards the asked-for body A, but reports the lateral
    friction directions (11, 13) and forces (10, 12) as the contact manifold holds them, with
    dir2 = dir1 x the manifold's normal; the friction force on A is -(f1 dir1 + f2 dir2) when A
    is the manifold's first body (dir1 x normal = dir2) and +(...) when it is the second.
    (Checked against the wrist joint's reaction on the Panda and uji, whose manifolds have the
    hand first and second: the means of the two agree within 0.1 N only with this sign.)"""
    return np.array(_force_on_a(pt))


def _force_on_a(pt: Sequence[Any]) -> Vec3:
    """`contact_force_on_a` in plain floats (the sensors sum many points a tick: numpy costs
    microseconds per 3-vector); the same operations in the same order, so the same bits."""
    (nx, ny, nz), (ax, ay, az), (bx, by, bz) = pt[7], pt[11], pt[13]
    dot = (ay * nz - az * ny) * bx + (az * nx - ax * nz) * by + (ax * ny - ay * nx) * bz
    side = -1.0 if dot > 0 else 1.0  # |dot| = 1: dir2 = +-(dir1 x normal)
    fn, f1, f2 = float(pt[9]), float(pt[10]), float(pt[12])
    return (fn * nx + side * (f1 * ax + f2 * bx), fn * ny + side * (f1 * ay + f2 * by),
            fn * nz + side * (f1 * az + f2 * bz))


class Sampled:
    """A sensor read lazily: at most once per physics tick, filtered over the ticks between."""

    def __init__(self, robot: RobotModel) -> None:
        self.robot = robot
        self._tick = -1

    def _sample_if_stale(self) -> None:
        tick = self.robot.clock.tick
        if tick != self._tick:
            k = 1 if self._tick < 0 else tick - self._tick
            self._tick = tick
            self.sample(k)

    def sample(self, k: int) -> None:
        """Read the sensor once; `k` ticks passed since the previous reading."""
        raise NotImplementedError


class WristFT(Sampled):
    """A 6-axis wrist force-torque sensor on a fixed joint between flange and hand.

    Reports the **external wrench on the hand** (everything below the sensor joint): force in
    tool axes, torque about the sensor origin in tool axes; `tare()` zeroes the rest (e.g. a
    held object's weight). Two models of one quantity, picked by the hand:

    - pybullet's joint reaction of the sensor joint (`enableJointForceTorqueSensor`: the
      parent's support wrench on the hand, in the hand's inertial frame, moment about its
      centre of mass), less the weight of everything below the sensor. It includes the hand's
      inertia, but Bullet leaves the impulses of joint-space constraints out of it, and a gear
      between finger joints (`couplings`, a URDF `<mimic>`) is one: on the iiwa's WSG-50,
      whose fingers are mirrored by a gear, the reaction read 0.99 N of a 2.95 N drag along the
      closing axis (a slide along +x: the means over 756 ticks against the sum of the hand's
      contact forces); with the gear removed the two agree (3.14 and 3.16 N).
    - where a gear constraint holds a joint of the hand, the sum of the contact wrenches on the
      hand's links (from every other body, the arm's links above the sensor too): by Newton-
      Euler the wrench the arm transmits less the hand's weight and inertia (contacts are the
      only loads on a hand in a run). The inertial load is left out: it is under 1.5 N at the
      controllers' 0.5-1 m/s^2 (below the 2-4 N force thresholds) and tared out at rest; the
      links' velocities differenced between readings jump with every contact impulse, too
      noisy to add it (on uji's teddy grasp 1.3 N off the reaction at the 99th percentile).
      On the Panda (a gear between its fingers, both also driven) the two models' means
      agree within 0.1 N in a slide along x and along y.
    """

    def __init__(self, robot: RobotModel, joint: int, rng: np.random.Generator, *,
                 cutoff_hz: float = 15.0, noise_force: float = 0.0,
                 noise_torque: float = 0.0) -> None:
        super().__init__(robot)
        self.joint = joint
        self.rng = rng
        self.noise = np.array([noise_force] * 3 + [noise_torque] * 3)
        robot.client.enableJointForceTorqueSensor(robot.id, joint, True)
        self._setup_frames()
        self.from_contacts: bool | None = None   # decided at the first reading (_geared)
        self.filter = LowPass(6, cutoff_hz, robot.clock.dt)
        self.bias = np.zeros(6)
        self.raw = np.zeros(6)
        self._value = np.zeros(6)

    @property
    def noise(self) -> np.ndarray:
        """Standard deviations of the reading's noise [N x 3, N m x 3] (0: none)."""
        return self._noise

    @noise.setter
    def noise(self, value: Any) -> None:
        self._noise = np.asarray(value, dtype=float)
        self._noisy = bool(self._noise.any())

    @classmethod
    def from_description(cls, robot: RobotModel, spec: Mapping[str, Any] | None,
                         rng: np.random.Generator) -> WristFT | None:
        """The sensor named in `sensors.wrist_ft` (None when the embodiment has none)."""
        if not spec:
            return None
        return cls(robot, robot.joint_index(spec["joint"]), rng,
                   cutoff_hz=float(spec.get("cutoff_hz", 15.0)),
                   noise_force=float(spec.get("noise_force", 0.0)),
                   noise_torque=float(spec.get("noise_torque", 0.0)))

    def _setup_frames(self) -> None:
        c, body, j = self.robot.client, self.robot.id, self.joint
        st = c.getLinkState(body, j, computeForwardKinematics=1)
        s_pos, r_s = np.array(st[4]), _matrix(st[5])
        self.r_inertial = _matrix(st[3])          # inertial axes in sensor axes
        self.c_hand = np.array(st[2])             # hand COM in the sensor frame
        self.links = self._descendants(j)
        self.link_set = set(self.links)
        masses = [c.getDynamicsInfo(body, link)[0] for link in self.links]
        coms = [r_s.T @ (np.array(c.getLinkState(body, link)[0]) - s_pos) for link in self.links]
        self.mass = float(sum(masses))
        self.weight = self.mass * GRAVITY
        weights = np.array(masses) / self.mass if self.mass > 0 else np.zeros(len(masses))
        self.c_total = weights @ np.array(coms)
        self._c_hand, self._c_total = self.c_hand.tolist(), self.c_total.tolist()
        _, t_orn = self.robot.tool_pose()
        self.r_tool_sensor = _matrix(t_orn).T @ r_s  # sensor axes -> tool axes

    def _geared(self) -> bool:
        """Whether a gear constraint holds a joint below the sensor (the hand is built after
        the sensor, so this is asked at the first reading)."""
        c, body = self.robot.client, self.robot.id
        for k in range(c.getNumConstraints()):
            info = c.getConstraintInfo(c.getConstraintUniqueId(k))
            if info[4] == pb.JOINT_GEAR and (
                    (info[0] == body and info[1] in self.link_set)
                    or (info[2] == body and info[3] in self.link_set)):
                return True
        return False

    def _descendants(self, joint: int) -> list[int]:
        c, body = self.robot.client, self.robot.id
        out = [joint]
        for k in range(joint + 1, c.getNumJoints(body)):
            if c.getJointInfo(body, k)[16] in out:
                out.append(k)
        return out

    def sample(self, k: int) -> None:
        """Read the external wrench on the hand (in tool axes), add noise, filter."""
        if self.from_contacts is None:
            self.from_contacts = self._geared()
        raw = self._contact_wrench() if self.from_contacts else self._reaction_wrench()
        if self._noisy:
            raw = raw + self.rng.normal(0.0, self.noise)
        self.raw = raw
        self._value = self.filter(raw, k)

    def _reaction_wrench(self) -> np.ndarray:
        """The joint reaction less the hand's weight, in tool axes."""
        # The matrix products stay numpy's (BLAS: its own order of sums); the elementwise
        # sums, differences and cross products are plain floats, the same operations in the
        # same order as numpy's, so the same bits (~5 us less a reading).
        reaction = self.robot.reaction()
        r_i = self.r_inertial
        f_s = r_i @ np.array(reaction[:3])
        (fx, fy, fz), (mx, my, mz) = f_s.tolist(), (r_i @ np.array(reaction[3:])).tolist()
        (cx, cy, cz), (kx, ky, kz) = self._c_hand, self._c_total
        # m_s = r_i m + c_hand x f_s
        mx, my, mz = mx + (cy * fz - cz * fy), my + (cz * fx - cx * fz), mz + (cx * fy - cy * fx)
        r_s = self.robot.tool_rotation() @ self.r_tool_sensor
        gx, gy, gz = (r_s.T @ self.weight).tolist()
        # f_ext = -f_s - g_s; m_ext = -m_s - c_total x g_s
        f_ext = np.array((-fx - gx, -fy - gy, -fz - gz))
        m_ext = np.array((-mx - (ky * gz - kz * gy), -my - (kz * gx - kx * gz),
                          -mz - (kx * gy - ky * gx)))
        rt = self.r_tool_sensor
        return np.concatenate([rt @ f_ext, rt @ m_ext])

    def _contact_wrench(self) -> np.ndarray:
        """The sum of the contact wrenches on the hand's links, in tool axes."""
        body = self.robot.id
        ox, oy, oz = self.robot.link_state(self.joint)[4]
        fx = fy = fz = tx = ty = tz = 0.0
        links = self.link_set
        for pt in self.robot.contacts():
            if pt[3] not in links or (pt[2] == body and pt[4] in links):
                continue  # a contact of the arm above the sensor, or between two hand links
            x, y, z = _force_on_a(pt)
            px, py, pz = pt[5]
            rx, ry, rz = px - ox, py - oy, pz - oz
            fx, fy, fz = fx + x, fy + y, fz + z
            tx, ty, tz = tx + (ry * z - rz * y), ty + (rz * x - rx * z), tz + (rx * y - ry * x)
        r_tool = self.robot.tool_rotation().T
        return np.concatenate([r_tool @ np.array((fx, fy, fz)), r_tool @ np.array((tx, ty, tz))])

    def tare(self) -> None:
        """Zero the current (filtered) reading."""
        self._sample_if_stale()
        self.bias = self._value.copy()

    def wrench(self) -> np.ndarray:
        """Tared, filtered external wrench [Fx, Fy, Fz, Tx, Ty, Tz] (tool axes)."""
        self._sample_if_stale()
        return self._value - self.bias


def rigid_group(client: Any, body: int, link: int) -> list[int]:
    """A link and every link attached below it by fixed joints (recursively: a fixed child's
    fixed children too), the link first, then its fixed descendants in joint-index order: the
    parts that move as one body with it (pr2_gripper.urdf's `left_gripper` and the `left_tip`
    fixed to it). Links above it are not included, nor anything behind a movable joint."""
    parents: dict[int, list[int]] = {}
    for j in range(client.getNumJoints(body)):
        info = client.getJointInfo(body, j)
        if info[2] == pb.JOINT_FIXED:
            parents.setdefault(int(info[16]), []).append(j)
    group, todo = [link], [link]
    while todo:
        below = parents.get(todo.pop(), [])
        group += below
        todo += below
    return [link, *sorted(group[1:])]


class TactilePads(Sampled):
    """Tactile pads: per-pad summed contact normal force, its direction, plus the pads' total
    3-D load.

    A pad is a finger's rigid group: the link it is named by and every link fixed below it
    (`rigid_group`), or the links `sensors.tactile.links` lists for it. It reads every contact
    on those links (the robot's contact points of the step, by link: `contacts_by_link`),
    summed as one pad: a fingertip fixed to the moving finger link is the same rigid part of the
    finger, and a tactile skin on it reports it as one. Points inside the contact margin carry
    0 N, so readings below `threshold` are reported as 0. A pad also reads the sum of its
    normal forces as a vector (world frame, the force on the pad): a tactile array knows which
    of its cells are pressed and the pad's surface normal there, so a press on the pad's end (a
    fingertip resting on an object's top) reads along the finger, not across the grasp.
    """

    def __init__(self, robot: RobotModel, pads: Sequence[str], rng: np.random.Generator, *,
                 cutoff_hz: float = 20.0, noise: float = 0.0, threshold: float = 0.05,
                 links: Mapping[str, Sequence[str]] | None = None) -> None:
        super().__init__(robot)
        self.names = list(pads)
        self.links = [robot.link_index(n) for n in self.names]
        given = links or {}
        # per pad the links it reads: `links`' list for it, else its rigid group
        self.groups = [[robot.link_index(n) for n in given[name]] if name in given
                       else rigid_group(robot.client, robot.id, link)
                       for name, link in zip(self.names, self.links, strict=True)]
        self.rng = rng
        self.noise = noise
        self.threshold = threshold
        dt = robot.clock.dt
        self.filter = LowPass(len(self.links), cutoff_hz, dt)
        self.load_filter = LowPass(3, cutoff_hz, dt)
        self.vector_filter = LowPass(3 * len(self.links), cutoff_hz, dt)
        self._forces = np.zeros(len(self.links))
        self._felt = [0.0] * len(self.links)      # thresholded: what forces() reports
        self._by_name = dict(zip(self.names, self._felt, strict=True))
        self._vectors = np.zeros((len(self.links), 3))
        self._load = np.zeros(3)
        self.load_bias = np.zeros(3)

    @classmethod
    def from_description(cls, robot: RobotModel, spec: Mapping[str, Any] | None,
                         rng: np.random.Generator) -> TactilePads | None:
        """The pads named in `sensors.tactile.pads` (None when the embodiment has none)."""
        if not spec or not spec.get("pads"):
            return None
        return cls(robot, spec["pads"], rng,
                   cutoff_hz=float(spec.get("cutoff_hz", 20.0)),
                   noise=float(spec.get("noise", 0.0)),
                   threshold=float(spec.get("threshold", 0.05)),
                   links=spec.get("links"))

    def sample(self, k: int) -> None:
        """Read the contacts of every pad and filter the sums."""
        by_link = self.robot.contacts_by_link()
        totals: list[float] = []
        lx = ly = lz = 0.0
        flat: list[float] = []   # the pads' vectors, row after row (plain floats: see _force_on_a)
        for group in self.groups:
            total = vx = vy = vz = 0.0
            for link in group:
                for pt in by_link.get(link, ()):
                    # _force_on_a inlined (a call a contact point is ~0.4 us, the pads sum
                    # thousands a trial): the same operations in the same order, so the same bits
                    (nx, ny, nz), (ax, ay, az), (bx, by, bz) = pt[7], pt[11], pt[13]
                    f, f1, f2 = float(pt[9]), float(pt[10]), float(pt[12])
                    total += f
                    dot = (ay * nz - az * ny) * bx + (az * nx - ax * nz) * by + (ax * ny - ay * nx) * bz
                    side = -1.0 if dot > 0 else 1.0
                    lx = lx + (f * nx + side * (f1 * ax + f2 * bx))
                    ly = ly + (f * ny + side * (f1 * ay + f2 * by))
                    lz = lz + (f * nz + side * (f1 * az + f2 * bz))
                    vx, vy, vz = vx + f * nx, vy + f * ny, vz + f * nz
            totals.append(total)
            flat += (vx, vy, vz)
        normal = np.array(totals, dtype=float)
        if self.noise > 0:
            normal = normal + self.rng.normal(0.0, self.noise, len(normal))
        self._forces = self.filter(normal, k)
        self._load = self.load_filter(np.array((lx, ly, lz)), k)
        self._vectors = self.vector_filter(np.array(flat, dtype=float), k).reshape(-1, 3)
        self._felt = [float(f) if f >= self.threshold else 0.0 for f in self._forces.tolist()]
        self._by_name = dict(zip(self.names, self._felt, strict=True))

    def forces(self) -> dict[str, float]:
        """Filtered normal force (N) per pad; values under the threshold read 0."""
        self._sample_if_stale()
        return dict(self._by_name)

    def force_list(self) -> list[float]:
        """`force_array` as plain floats (a new list: the caller may keep it)."""
        self._sample_if_stale()
        return list(self._felt)

    def force_array(self) -> np.ndarray:
        """Filtered normal forces in pad order (thresholded)."""
        self._sample_if_stale()
        return np.array(self._felt)

    def vectors(self) -> dict[str, np.ndarray]:
        """Filtered normal force per pad as a vector (world frame, N, the force on the pad);
        zero where the pad's `forces()` reads 0."""
        self._sample_if_stale()
        return {n: (v.copy() if f >= self.threshold else np.zeros(3))
                for n, f, v in zip(self.names, self._forces, self._vectors, strict=True)}

    def load(self) -> np.ndarray:
        """Filtered total contact force on the pads (normal + friction, world frame, N)."""
        self._sample_if_stale()
        return self._load

    def tare(self) -> None:
        """Remember the current load as the reference for `load_change()`."""
        self._sample_if_stale()
        self.load_bias = self._load.copy()

    def load_change(self) -> np.ndarray:
        """Pad load minus the load at the last tare (world frame, N)."""
        self._sample_if_stale()
        return self._load - self.load_bias
