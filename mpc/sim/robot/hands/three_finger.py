"""Simulation stage: the three-finger (Barrett BH8-282-like) hand and its per-finger firmware."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from mpc.sim.robot.hands.base import Hand
from mpc.sim.robot.interface import RobotModel
from mpc.sim.world.world import pb

MIN_LEVER = 0.01        # m, floor of the pad force lever (a pad level with its finger's axis)
LEAD = 0.12             # rad, how far a closing finger's target may run ahead of the finger
STALL_TIME = 0.25       # s, a blocked finger (no pad contact) stops after this long
PROGRESS = 0.02         # rad: a closing finger that gains less in STALL_TIME is blocked (it is
                        # commanded to gain close_speed x STALL_TIME, 0.2 rad at 0.8 rad/s)
SHAPE_TORQUE = 5.0      # N m, finger motors while following a shape
HOLD_TORQUE = 5.0       # N m, distal joints holding their coupled angle
# rad: a stopped finger this far short of its grasp shape is blocked, not closed: over twice
# what the firmware counts as reached (0.01 rad) plus a stall's allowance (PROGRESS, 0.02 rad:
# a finger still gaining that much is not stalled), so a finger that reached its shape
# and then settled back by its own compliance never reads as blocked
BLOCKED = 2 * 0.01 + PROGRESS


class Finger:
    """One finger: a proximal and a distal joint driven by one motor, a fingertip pad (its
    index in the hand's finger order, -1 for none)."""

    def __init__(self, proximal: int, distal: int, dof: tuple[int, int], pad: int) -> None:
        self.proximal, self.distal, self.dof, self.pad = proximal, distal, dof, pad
        self.mode = "shape"            # shape | closing | squeeze | stopped
        self.start = np.zeros(2)       # joint targets where the close began
        self.goal = np.zeros(2)        # joint targets of the closed grasp shape
        self._path = (0.0, 0.0, 0.0, 0.0)   # the two as floats (set_path)
        self.target = 0.0              # proximal target while closing
        self.contact = False
        self.stall = 0.0               # s without progress while closing
        self.progress = 0.0            # proximal angle where the last progress was seen
        self.sent: tuple[float, float] | None = None   # last squeeze command (q, force)
        self.balances: list[Finger] = []   # fingers opposite, when alone on a side of the main grip

    def set_path(self, start: np.ndarray, goal: np.ndarray) -> None:
        """Where the close began and the grasp shape's targets (proximal, distal)."""
        self.start, self.goal = start, goal
        self._path = (float(start[0]), float(start[1]), float(goal[0]), float(goal[1]))

    def coupled(self, proximal: float) -> float:
        """Distal target for a proximal angle (linear between the start and the grasp shape).
        In plain floats (the firmware asks every tick it squeezes; np.clip costs microseconds
        on a scalar): min(max(x, 0), 1) keeps a NaN and a -0.0 as np.clip does, and the
        float64 differences, quotient and product are the same bits."""
        s0, s1, g0, g1 = self._path
        span = g0 - s0
        u = 0.0 if abs(span) < 1e-9 else min(max((proximal - s0) / span, 0.0), 1.0)
        return s1 + u * (g1 - s1)


class ThreeFingerHand(Hand):
    """A spread joint, two-joint fingers (proximal, distal) with tactile fingertip pads.

    `close()` mimics the Barrett firmware: each finger closes at `speed` until its pad feels
    `stop_force` (or it stalls, or reaches the grasp shape), then squeezes with `max_force` N at
    the pad (a torque limit on the proximal joint). The firmware runs as a World post-step hook.
    Names come from the description: `spread: {joint, mirror}`, `fingers: {NAME: {joints:
    [proximal, distal], pad}}`, `rubber_links` (palm and knuckles, high-friction like the pads).
    """

    kind = "three_finger"

    def __init__(self, robot: RobotModel, description: Mapping[str, Any]) -> None:
        super().__init__(robot, description)
        spread = description.get("spread") or {}
        if "joint" not in spread:
            raise ValueError(f"{robot.name}: a three-finger hand needs `spread: {{joint: ...}}`")
        self.spread = robot.joint_index(spread["joint"])
        self.spread_mirror = self.mirror_joint   # Hand._read_fingers: `spread.mirror`'s index
        self.max_force = float(description.get("max_force", 20.0))
        self.max_speed = float(description.get("max_speed", 2.0))
        self.fingers = [self._finger(k, name) for k, name in enumerate(self.finger_names)]
        self._lever_links = [link for f in self.fingers if f.pad >= 0
                             and self.pad_links[f.pad] is not None
                             for link in (f.proximal, int(self.pad_links[f.pad]))]
        self._lever_links.append(robot.tool_link)   # tool_rotation's pose in the same pass
        self._mark_balancing()
        self._cos = (0.0, 1.0)       # (spread angle, its cosine): see _weight
        self._levers_tick = -1       # the tick pad_lever last read the links in one pass
        self.squeeze_force = 0.0
        self.speed = 1.0
        self.grasp_shape = "closed"
        rate = float(description.get("firmware_rate", 60.0))  # Hz
        self.period = max(1, round(1.0 / (rate * robot.clock.dt)))
        self._dt = self.period * robot.clock.dt
        self._set_friction(description)
        if "open" in self.shapes:
            self.command_shape("open")
        robot.clock.add_post_step(self.update)

    def _finger(self, k: int, name: str) -> Finger:
        joints = self.finger_joints[name]
        if len(joints) != 2:
            raise ValueError(f"finger {name}: a three-finger hand's finger has two joints "
                             "(proximal, distal)")
        prox, dist = joints
        jp, jd = self.robot.joint_index(prox), self.robot.joint_index(dist)
        dof = (self.names.index(prox), self.names.index(dist))
        return Finger(jp, jd, dof, -1 if self.pad_names[k] is None else k)

    def _mark_balancing(self) -> None:
        """A finger alone on one side of the main opposition (the first `opposition` group)
        balances the fingers on the other side."""
        if not self.opposition or len(self.opposition[0].sides) != 2:
            return
        by_name = dict(zip(self.finger_names, self.fingers, strict=True))
        a, b = self.opposition[0].sides
        for side, other in ((a, b), (b, a)):
            if len(side) == 1:
                by_name[side[0]].balances = [by_name[n] for n in other]

    def _set_friction(self, description: Mapping[str, Any]) -> None:
        """Rubber-covered fingers and palm: high friction, compliant contact (the wrist F/T then
        sees a force that grows with penetration instead of a rigid-contact spike)."""
        mu = float(description.get("pad_friction", 1.2))
        k = float(description.get("contact_stiffness", 1000.0))
        d = float(description.get("contact_damping", 20.0))
        links = [f.proximal for f in self.fingers] + [f.distal for f in self.fingers]
        links += [link for group in self.pad_groups for link in group]  # each pad's links
        links += [self.robot.link_index(n) for n in description.get("rubber_links") or []]
        for link in links:
            self.client.changeDynamics(self.body, link, lateralFriction=mu,
                                       spinningFriction=0.01, frictionAnchor=True,
                                       contactStiffness=k, contactDamping=d)

    # -- commands --------------------------------------------------------------------------
    def command_shape(self, name: str, speed: float | None = None,
                      max_force: float | None = None) -> None:
        """Drive to a shape; a grasp shape (`closed`, or one with a `_preshape`) closes to
        contact, finger by finger; any other shape (open, preshapes, hook) is a posture."""
        concrete = self.resolve_shape(name)
        if self.is_grasp_shape(concrete):
            if self.closed and self.grasp_shape == concrete:
                return
            self._drive_spread(self.shapes[concrete][0], speed)
            self.grasp_shape = concrete
            self.close(speed or self.speed, max_force or self.squeeze_force or 5.0)
            self.shape = concrete
            return
        self._command_targets(concrete, self.shapes[concrete], speed)

    def _command_targets(self, concrete: str, target: np.ndarray, speed: float | None = None,
                         max_force: float | None = None) -> None:
        """A posture: every finger (and the spread) to `target`, a form of the shape `concrete`."""
        self._drive_spread(float(target[self._spread_col or 0]), speed)
        for f in self.fingers:
            f.mode, f.contact = "shape", False
            for j, q in zip((f.proximal, f.distal), target[list(f.dof)], strict=True):
                self._position(j, float(q), SHAPE_TORQUE, speed)
        grasp = concrete.removesuffix("_preshape")
        self.grasp_shape = grasp if grasp in self.shapes else "closed"
        self.shape = concrete
        self.closed = False

    def is_grasp_shape(self, name: str) -> bool:
        """Whether commanding the shape closes the hand on an object."""
        return name == "closed" or f"{name}_preshape" in self.shapes

    def _drive_spread(self, angle: float, speed: float | None = None) -> None:
        self._position(self.spread, angle, SHAPE_TORQUE, speed)
        if self.spread_mirror >= 0:
            self._position(self.spread_mirror, angle, SHAPE_TORQUE, speed)

    def _position(self, joint: int, q: float, torque: float, speed: float | None = None) -> None:
        speed = self.max_speed if speed is None else min(float(speed), self.max_speed)
        self.client.setJointMotorControl2(self.body, int(joint), pb.POSITION_CONTROL,
                                          targetPosition=q, force=torque, maxVelocity=speed)

    def close(self, speed: float, max_force: float, stop_force: float | None = None,
              shape: str | None = None) -> None:
        """Close every finger at `speed` (rad/s) towards the grasp `shape` (default: the
        current grasp shape) until its pad feels `stop_force` N, then squeeze with `max_force`."""
        if shape is not None:
            self.grasp_shape = self.resolve_shape(shape)
        self.speed = min(abs(float(speed)), self.max_speed)
        self.squeeze_force = float(np.clip(max_force, 0.0, self.max_force))
        if stop_force is not None:
            self.stop_force = float(stop_force)
        q = self.finger_positions()
        goal = self.shapes.get(self.grasp_shape, self.shapes.get("closed"))
        preshape = self.shapes.get(f"{self.grasp_shape}_preshape")
        for f in self.fingers:
            f.set_path(q[list(f.dof)], np.asarray(goal)[list(f.dof)])
            f.target, f.mode, f.contact, f.stall = float(f.start[0]), "closing", False, 0.0
            f.progress = float(f.start[0])
            if preshape is not None and np.array_equal(np.asarray(preshape)[list(f.dof)],
                                                       f.goal):
                # a finger the grasp leaves at its preshape (the two-finger pinch's F3, open):
                # not part of the close, it keeps its posture at the shape torque (closing or
                # stopped, it would be held only with the squeeze's torque, which F3's own
                # weight overcomes: lying in the palm plane it fell 0.76 rad onto the table)
                f.mode = "shape"
                for j, x in zip((f.proximal, f.distal), f.goal, strict=True):
                    self._position(j, float(x), SHAPE_TORQUE)
        self.closed = True
        self.shape = None

    def set_force(self, max_force: float) -> None:
        """Change the pad force every squeezing finger pushes with (N)."""
        self.squeeze_force = float(np.clip(max_force, 0.0, self.max_force))

    # -- firmware --------------------------------------------------------------------------
    def update(self) -> None:
        """One firmware tick (a World post-step hook, every `period` physics ticks): close,
        stop each finger at contact, squeeze."""
        if not self.closed or self.robot.clock.tick % self.period:
            return
        closing: list[Finger] = []
        squeezing: list[Finger] = []
        stopped: list[Finger] = []
        for f in self.fingers:   # one pass (the firmware runs every `period` ticks)
            if f.mode == "closing":
                closing.append(f)
            elif f.mode == "squeeze":
                squeezing.append(f)
            elif f.mode == "stopped" and f.pad >= 0:
                stopped.append(f)
        if not closing and not squeezing:
            return
        q = self.finger_positions()
        # (only closing and stopped fingers read them: a squeeze, most of a grasp, does not)
        forces = self.stop_forces() if closing or stopped else np.zeros(0)
        if closing:
            qd = self.finger_velocities()
            for f in closing:
                self._closing(f, q, qd, forces)
        for f in stopped:       # stopped short, then pressed by the object: it grips too
            if float(forces[f.pad]) >= self.stop_force:
                self._grip(f, q)
        for f in squeezing:
            self._squeeze(f, q)

    def stop_forces(self) -> np.ndarray:
        """Per pad, the force (N) the firmware stops a closing finger on: its force vector's
        part across the hand (normal to the tool z axis). The pads wrap the fingertips' ends,
        which rest on the support while the sliding grasp (Eq. 2) keeps them in light contact
        with it: the support pushes them along the approach and must not stop the fingers,
        whose closing sweeps them across, into what stands on it."""
        return np.array([float(np.hypot(v[0], v[1])) for v in self.pad_vectors()])

    def _closing(self, f: Finger, q: np.ndarray, qd: np.ndarray, forces: np.ndarray) -> None:
        qp = float(q[f.dof[0]])
        felt = float(forces[f.pad]) if f.pad >= 0 else 0.0
        if felt >= self.stop_force:
            self._grip(f, q)
            return
        f.target = min(f.target + self.speed * self._dt, qp + LEAD, float(f.goal[0]))
        if qp > f.progress + PROGRESS:       # it moved on: not blocked
            f.progress, f.stall = qp, 0.0
        else:                                # (a finger jittering on a support is blocked too)
            f.stall += self._dt
        if f.stall > STALL_TIME and felt >= 0.3 * self.stop_force:
            self._grip(f, q)     # blocked by the object it (lightly) feels
            return
        if f.stall > STALL_TIME or qp >= float(f.goal[0]) - 0.01:
            f.mode = "stopped"
            f.target = qp
        self._position(f.proximal, f.target, self._torque(f, q))
        self._position(f.distal, f.coupled(f.target), HOLD_TORQUE)

    def _grip(self, f: Finger, q: np.ndarray) -> None:
        f.mode, f.contact, f.sent = "squeeze", True, None
        f.target = float(q[f.dof[0]])
        self._squeeze(f, q)

    def _squeeze(self, f: Finger, q: np.ndarray) -> None:
        """Push with the finger's torque; re-command only when the finger or the force moved."""
        qp = float(q[f.dof[0]])
        force = self.squeeze_force * self._weight(f, q)
        key = (round(qp, 3), force)
        if key == f.sent:
            return
        f.sent = key
        push = min(qp + LEAD, f._path[2] + 0.05)     # f.goal[0]
        self._position(f.proximal, push, force * self.pad_lever(f), self.speed)  # = _torque
        self._position(f.distal, f.coupled(qp), HOLD_TORQUE)

    def force_weight(self, f: Finger) -> float:
        """Share of `squeeze_force` a finger pushes with. A finger alone on a side of the main
        opposition (the first `opposition` group: F3 against F1 and F2) balances the fingers
        opposite that squeeze (at least one), which push along directions turned by the spread
        angle s: it carries n cos(s) (at least 0.3); every other finger 1. Counting only the
        squeezing ones keeps F3 from overpowering a lone finger when the other one stopped
        short (it would push the object over that finger)."""
        return self._weight(f, self.finger_positions())

    def _weight(self, f: Finger, q: np.ndarray) -> float:
        """`force_weight` from the tick's finger positions `q` (what `spread_angle` reads);
        cos(s) is kept while s does not change (a squeeze holds the spread still)."""
        if not f.balances:
            return 1.0
        n = max(sum(o.mode == "squeeze" for o in f.balances), 1)
        spread = 0.0 if self._spread_col is None else float(q[self._spread_col])
        if spread != self._cos[0]:
            self._cos = (spread, float(np.cos(spread)))
        return max(n * self._cos[1], 0.3)

    def _torque(self, f: Finger, q: np.ndarray) -> float:
        """Proximal torque that presses the pad with the finger's share of `squeeze_force` N."""
        return self.squeeze_force * self._weight(f, q) * self.pad_lever(f)

    def pad_lever(self, f: Finger) -> float:
        """The lever (m) of a grasp force on the pad about the proximal axis. Opposing pads push
        along the opposition axis, in the palm plane (normal to the tool z axis) and normal to
        the finger's joint axis, so the lever is the pad's distance from the proximal axis along
        the approach: |(p_pad - p_axis) . z_tool|. The joint encoders give the pose (the hand's
        forward kinematics); the distal joint is held, so the finger acts as one body."""
        if f.pad < 0 or self.pad_links[f.pad] is None:
            return MIN_LEVER
        # every finger's proximal link and pad, and the tool, in one forward-kinematics pass
        # (the firmware asks for each finger's lever in the same tick): asked once a tick (a
        # link the robot forgot since, by `invalidate`, link_state reads again, the same bits)
        robot = self.robot
        if self._levers_tick != robot.clock.tick:
            robot.link_states(self._lever_links)
            self._levers_tick = robot.clock.tick
        axis = robot.link_state(f.proximal)[4]
        pad = robot.link_state(int(self.pad_links[f.pad]))[4]
        z = robot.tool_rotation()[:, 2]
        return max(abs(float(np.subtract(pad, axis) @ z)), MIN_LEVER)

    # -- state -----------------------------------------------------------------------------
    def finger_modes(self) -> list[str]:
        """Per finger firmware mode: shape, closing, squeeze or stopped."""
        return [f.mode for f in self.fingers]

    def blocked(self) -> list[bool]:
        """Per finger: the firmware stopped it (stalled) over BLOCKED rad short of its grasp
        shape's proximal angle, without its pad gripping (it touches with a link, not the pad)."""
        q = self.finger_positions()
        return [self.closed and f.mode == "stopped" and float(q[f.dof[0]]) < f.goal[0] - BLOCKED
                for f in self.fingers]

    def gripping(self) -> list[bool]:
        """Per finger: the firmware stopped it at its pad's contact and squeezes there."""
        return [self.closed and f.mode == "squeeze" for f in self.fingers]

    def settled(self) -> bool:
        """True once no finger is still closing (each stopped at contact, stalled or closed)."""
        return all(f.mode != "closing" for f in self.fingers)

    def is_fully_closed(self, tolerance: float = 0.02) -> bool:
        """True when every finger reached its grasp shape's closed angle (nothing held)."""
        q = self.finger_positions()
        return self.closed and all(q[f.dof[0]] >= f.goal[0] - tolerance for f in self.fingers)
