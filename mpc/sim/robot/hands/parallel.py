"""Simulation stage: grippers whose fingers close together to contact (the PG-70 and the
Panda's two jaws, the WSG-50's four-joint linkage): any number of joints, described as data."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from mpc.sim.robot.hands.base import Hand
from mpc.sim.robot.interface import RobotModel
from mpc.sim.world.world import pb

# m at the pads: an object displaced this far from where the released gear would hold it has
# the jaw it moved towards push with twice the set force (`_centring`): the arms' 5 mm position
# tolerance, so a grip drifts far less than the arm may miss a waypoint by (0.1 mm under a 1 N
# side load at 20 N grip)
CENTRE_SPAN = 0.005
# A squeezing joint whose closing speed stays under STALL_FRACTION of its target speed for
# STALL_TICKS physics ticks is blocked (its pad is on the object) and pushes with the set force
# as a joint torque from then on; over RESUME_FRACTION of the target it moves again (the object
# slipped out) and closes at the set speed. The velocity motor alone does not press with its
# force limit on a pad with soft contact (the pads' <contact> stiffness and damping): the
# contact gives at the velocity level, so the motor meets its target speed at a force in
# proportion to it (the Melfa's PG-70 pressed 18.3 N at 0.03 m/s, 25.4 N at 0.0415 and about
# 31 N at its 0.05 m/s close_velocity whatever the grip asked: 60 N, 100 N). The drive reaches
# its target speed within one 240 Hz tick at any set force (the jaws weigh 50 g: 2 N gives
# them 40 m/s^2, 0.17 m/s in a tick), so three ticks (12.5 ms) under a tenth of it is a stall,
# not the start of a close; half the target speed is well above the jitter of a pressing jaw.
STALL_FRACTION = 0.1
STALL_TICKS = 3
RESUME_FRACTION = 0.5
DEFAULT_LEVER = 0.05      # m, a revolute joint's lever when its finger has no pad to measure to
LEVER_STEP = 0.02         # of the open -> closed path: the finite difference the lever is taken over

PadPoints = Callable[[float], tuple[np.ndarray, np.ndarray]]


def path_lever(points: PadPoints, s: float, travel: float, step: float = LEVER_STEP) -> float:
    """The lever (m) of a joint through the hand's linkage: how fast its finger's pad closes on
    the opposing pad per unit of the joint's speed, with the whole hand moving along its
    open -> closed path (couplings and mimics keep it on that path; `travel` = the joint's
    closed - open). `points(s)` is (this pad's point, the opposing pad's point) at s on the
    path (0 open, 1 closed). By virtual work a torque of F x lever at the joint then pushes the
    pad with F: for a finger on one revolute joint it is the distance from the axis to the
    pad (square to the closing line), for a parallelogram linkage the crank's length."""
    lo, hi = max(0.0, s - step), min(1.0, s + step)
    (p0, o0), (p1, o1) = points(lo), points(hi)
    towards = (o0 + o1) - (p0 + p1)
    towards /= max(float(np.linalg.norm(towards)), 1e-9)
    closing = float(np.dot(p1 - p0, towards)) / (hi - lo)
    return max(abs(closing / travel), 1e-3)


class ParallelHand(Hand):
    """Fingers that close together until they meet the object, then squeeze with a force.

    Everything comes from the `hand` description (docs/DESIGN.md):
    - `actuated` (default: every joint) are the motors close() drives, each in the direction
      from its `open` target to its `closed` target (the shapes say which way closes);
    - `couplings` and the URDF's `<mimic>` joints are gear constraints between the two links
      (a two-joint hand that declares none has its jaws geared together, q2 = q1); a gear
      between two actuated joints is released while the hand squeezes (`_engage_gears`);
    - `loops` close linkages with point constraints between two links;
    - joints neither actuated nor coupled hold their grasp shape's target; coupled joints that
      are not actuated are passive (no motor: the gear constraints carry the drives' torque);
    - the force model: a revolute joint pushes with torque = pad force x lever (m: `levers`,
      else measured through the linkage, `path_lever`), a prismatic joint with the force.
    """

    kind = "parallel"

    def __init__(self, robot: RobotModel, description: Mapping[str, Any]) -> None:
        super().__init__(robot, description)
        if not len(self.joints):
            raise ValueError(f"{robot.name}: the hand names no joints")
        self.squeeze_force = 0.0
        self._speed = 0.0
        actuated = list(description.get("actuated") or self.names)
        unknown = [n for n in actuated if n not in self.names]
        if unknown:
            raise ValueError(f"hand.actuated: {unknown[0]!r} is not in hand.joints")
        self.actuated_cols = [self.names.index(n) for n in actuated]
        self.direction = self._closing_directions()
        loops = list(description.get("loops") or [])
        in_loops = {n for loop in loops for n in self._loop_joints(loop)}
        couplings = self._couplings(description, in_loops)
        self.couplings = [self._gear(c) for c in couplings]
        # The joints that push their pads while the hand squeezes: the actuated ones, and a jaw
        # that only follows an actuated one through a gear (one motor driving both jaws) when
        # its shapes give it a closing direction of its own. Such a follower is passive while
        # the hand moves to a shape (the gear drives it) and, with the gear released for a
        # squeeze, pushes with the set force like a motor of its own: the force the gear would
        # carry to it (`_engage_gears`: the engaged gear stalled the arm).
        delta = self.shapes["closed"] - self.shapes["open"]
        followers = [str(c["joint"]) for c in couplings
                     if c["follows"] in actuated and c["joint"] not in actuated
                     and abs(delta[self.names.index(str(c["joint"]))]) > 1e-9]
        squeezing = actuated + list(dict.fromkeys(followers))
        self.squeeze_cols = [self.names.index(n) for n in squeezing]
        self.squeeze_direction = np.sign(delta[self.squeeze_cols])
        # gears between two joints that push while squeezing: released then (below)
        driven = [(cid, c) for cid, c in zip(self.couplings, couplings, strict=True)
                  if c["joint"] in squeezing and c["follows"] in squeezing]
        self.driven_gears = [cid for cid, _ in driven]
        self._pairs = [(squeezing.index(str(c["follows"])), squeezing.index(str(c["joint"])),
                        float(c.get("ratio", 1.0)), float(c.get("offset", 0.0)))
                       for _, c in driven]
        self._gears_engaged = True
        self._squeezing = False  # close() until the next shape: the drive runs every tick
        robot.clock.add_post_step(self._centre)
        passive = {c["joint"] for c in couplings} | in_loops
        self.held_cols = [k for k, n in enumerate(self.names)
                          if n not in actuated and n not in passive]
        self.passive_cols = [k for k, n in enumerate(self.names)
                             if n in passive and n not in actuated]
        self.loops = [self._loop(loop) for loop in loops]
        # m per squeezing joint, the actuated ones first (`levers`: theirs)
        self.squeeze_levers = self._levers(description.get("levers") or {}, self.squeeze_cols)
        self.levers = self.squeeze_levers[:len(self.actuated_cols)]
        # the per-tick drive's constants as plain lists (`_drive`, `_centring`)
        self._squeeze_joints = [int(self.joints[k]) for k in self.squeeze_cols]
        self._squeeze_direction_list = [float(d) for d in self.squeeze_direction]
        self._squeeze_lever_list = [float(v) for v in self.squeeze_levers]
        self._stalled = [0] * len(self._squeeze_joints)  # ticks under STALL_FRACTION, per joint
        self._pressing = [False] * len(self._squeeze_joints)  # in torque drive (blocked)
        self._set_pad_friction(description.get("pad_friction"))
        if "open" in self.shapes:
            self.set_fingers(self.shapes["open"])
            self.command_shape("open")

    # -- the description -------------------------------------------------------------------
    def _closing_directions(self) -> np.ndarray:
        """+1 or -1 per actuated joint: the sign of (closed - open) in the hand's shapes."""
        if "open" not in self.shapes or "closed" not in self.shapes:
            raise ValueError(f"{self.robot.name}: the hand needs `open` and `closed` shapes "
                             "(they give each joint's closing direction)")
        delta = self.shapes["closed"] - self.shapes["open"]
        for k in self.actuated_cols:
            if abs(delta[k]) < 1e-9:
                raise ValueError(f"hand joint {self.names[k]!r}: its `open` and `closed` targets "
                                 "are equal, so it has no closing direction")
        return np.sign(delta[self.actuated_cols])

    def _couplings(self, description: Mapping[str, Any],
                   in_loops: set[str]) -> list[dict[str, Any]]:
        """Declared couplings, then the URDF's mimic joints among the hand's joints (declared
        ones win) but those a loop closes (the loop moves them, a gear too would fight it); a
        two-joint hand with neither has its jaws geared: q2 = q1."""
        declared = [dict(c) for c in description.get("couplings") or []]
        mimics = [m for m in self.robot.mimics if m["joint"] in self.names
                  and m["joint"] not in in_loops]
        if not description.get("follow_mimic", True):
            mimics = []
        seen = {c["joint"] for c in declared}
        out = declared + [m for m in mimics if m["joint"] not in seen]
        if "couplings" not in description and not out and len(self.names) == 2:
            out = [{"joint": self.names[1], "follows": self.names[0], "ratio": 1.0}]
        for c in out:
            if abs(float(c.get("ratio", 1.0))) < 1e-9:
                raise ValueError(f"coupling of {c['joint']!r}: a ratio of 0 couples nothing")
        return out

    def _gear(self, coupling: Mapping[str, Any]) -> int:
        """A gear constraint keeping q_joint = ratio * q_follows + offset (pybullet's gear holds
        q_a + gearRatio q_b = relativePositionTarget between the followed joint a and the
        coupled joint b: gearRatio = -1 / ratio, the target -offset / ratio)."""
        a = self.robot.joint_index(str(coupling["follows"]))
        b = self.robot.joint_index(str(coupling["joint"]))
        cid = self.client.createConstraint(
            self.body, a, self.body, b, jointType=pb.JOINT_GEAR, jointAxis=[1, 0, 0],
            parentFramePosition=[0, 0, 0], childFramePosition=[0, 0, 0])
        ratio = float(coupling.get("ratio", 1.0))
        offset = float(coupling.get("offset", 0.0))
        self.client.changeConstraint(cid, gearRatio=-1.0 / ratio,
                                     relativePositionTarget=-offset / ratio, erp=0.1,
                                     maxForce=self.coupling_force)
        return int(cid)

    @property
    def coupling_force(self) -> float:
        """N: the gear constraints' force limit while engaged (`hand.coupling_force`, 50)."""
        return float(self.description.get("coupling_force", 50))

    def _loop_joints(self, loop: Mapping[str, Any]) -> list[str]:
        """The hand's joints a loop closes: those on the tree's path between its two links."""
        def up(link: int) -> list[int]:
            out = []
            while link >= 0:
                out.append(link)
                link = int(self.client.getJointInfo(self.body, link)[16])
            return out

        a = up(self.robot.link_index(str(loop["parent"])))
        b = up(self.robot.link_index(str(loop["child"])))
        path = set(a) ^ set(b)  # joint index = its child link's index
        return [n for n, j in zip(self.names, self.joints, strict=True) if int(j) in path]

    def _loop(self, loop: Mapping[str, Any]) -> int:
        """A point constraint joining `parent_xyz` of one link to `child_xyz` of another (link
        frames, m; pybullet wants them in the links' inertial frames)."""
        parent = self.robot.link_index(str(loop["parent"]))
        child = self.robot.link_index(str(loop["child"]))
        cid = self.client.createConstraint(
            self.body, parent, self.body, child, jointType=pb.JOINT_POINT2POINT,
            jointAxis=[0, 0, 0],
            parentFramePosition=self._in_inertial(parent, loop.get("parent_xyz", (0, 0, 0))),
            childFramePosition=self._in_inertial(child, loop.get("child_xyz", (0, 0, 0))))
        self.client.changeConstraint(cid, maxForce=float(loop.get("max_force", 100.0)))
        return int(cid)

    def _in_inertial(self, link: int, point: Any) -> list[float]:
        if link < 0:
            return [float(v) for v in point]
        st = self.client.getLinkState(self.body, link)
        inv_p, inv_q = pb.invertTransform(st[2], st[3])
        return list(pb.multiplyTransforms(inv_p, inv_q, [float(v) for v in point],
                                          [0, 0, 0, 1])[0])

    def _free(self, cols: list[int]) -> None:
        """Passive joints: pybullet's default velocity motor (target 0) switched off, so the
        coupled joints move only as the gear constraints and contacts make them."""
        for k in cols:
            self.client.setJointMotorControl2(self.body, int(self.joints[k]), pb.VELOCITY_CONTROL,
                                              targetVelocity=0.0, force=0.0)

    def _levers(self, declared: Mapping[str, float], cols: list[int] | None = None) -> np.ndarray:
        """m per actuated joint (or per joint of `cols`): the declared lever; else 1 for a
        prismatic joint (its force is the pad force) and, for a revolute one, the lever through
        the linkage (`path_lever`) halfway along the open -> closed path."""
        out = []
        for k in self.actuated_cols if cols is None else cols:
            name, joint = self.names[k], int(self.joints[k])
            if name in declared:
                out.append(float(declared[name]))
            elif self.client.getJointInfo(self.body, joint)[2] != pb.JOINT_REVOLUTE:
                out.append(1.0)
            else:
                out.append(self._measured_lever(k))
        return np.array(out)

    def _measured_lever(self, col: int) -> float:
        name = self.names[col]
        mine = [f for f in self.finger_names if name in self.finger_joints[f]]
        pads = dict(zip(self.finger_names, self.pad_links, strict=True))
        pad = next((pads[f] for f in mine if pads[f] is not None), None)
        other = next((p for f, p in pads.items() if f not in mine and p is not None), None)
        travel = float(self.shapes["closed"][col] - self.shapes["open"][col])
        if pad is None or other is None:
            return DEFAULT_LEVER
        saved = self.finger_state()

        def points(s: float) -> tuple[np.ndarray, np.ndarray]:
            self.set_fingers(self.shapes["open"] + s * (self.shapes["closed"] - self.shapes["open"]))
            a, b = (np.array(self.client.getLinkState(self.body, int(link),
                                                      computeForwardKinematics=1)[0])
                    for link in (pad, other))
            return a, b

        lever = path_lever(points, 0.5, travel)
        self.restore_fingers(saved)
        return lever

    def _set_pad_friction(self, pad_friction: float | None) -> None:
        if pad_friction is None:
            return
        for group in self.pad_groups:  # the pad's every link (its rigid group)
            for link in group:
                self.client.changeDynamics(self.body, link, lateralFriction=float(pad_friction))

    # -- commands --------------------------------------------------------------------------
    def _command_targets(self, concrete: str, target: np.ndarray, speed: float | None = None,
                         max_force: float | None = None) -> None:
        """A shape in position control for the actuated and held joints; the passive ones
        follow through their couplings."""
        self._squeezing = False
        super()._command_targets(concrete, target, speed, max_force)
        self._free(self.passive_cols)
        self._engage_gears(True)

    def _engage_gears(self, engaged: bool) -> None:
        """Engage or release the gears between two actuated joints.

        A gear between two links of one pybullet multibody is a loop inside the arm's own
        constraint system, and with both its joints' motors saturated on an object the solver
        does not converge on the arm's motors: with the iiwa's WSG-50 squeezing a box, its
        joint 6 commanded to -0.08 rad/s turned at +0.006 in 50 solver sweeps (at -0.078 with
        the gear released; 150 sweeps helped, 100 did not), so a lift that had to correct the
        tool 5 mm sideways stalled 5.2 mm short (one motor driving both jaws through the gear
        stalled it too). While the hand squeezes, each actuated joint pushes its pad with the
        set force and the hand keeps the object where the gear would (`_centring`); the gear
        keeps the jaws in step while they move to a shape, so it is engaged then and released
        for a close."""
        if engaged == self._gears_engaged or not self.driven_gears:
            return
        force = self.coupling_force if engaged else 0.0
        for cid in self.driven_gears:
            self.client.changeConstraint(cid, maxForce=force)
        self._gears_engaged = engaged

    def close(self, speed: float, max_force: float, stop_force: float | None = None,
              shape: str | None = None) -> None:
        """Close the actuated joints at `speed` (m/s at the pads); once blocked each pushes its
        pad with `max_force` (N) through its lever.

        The fingers stop at contact by themselves (velocity control saturating at the force),
        so `stop_force` only sets the level `finger_contacts()` reports by default; every grasp
        shape closes the fingers (`shape` is only checked), held joints take its targets."""
        target = self.shape_targets(shape if shape is not None else "closed")
        if stop_force is not None:
            self.stop_force = float(stop_force)
        self._speed = abs(float(speed))
        for k in self.held_cols:
            self.client.setJointMotorControl2(
                self.body, int(self.joints[k]), pb.POSITION_CONTROL,
                targetPosition=float(target[k]),
                force=self.coupling_force)
        self._engage_gears(False)
        self._stalled = [0] * len(self._squeeze_joints)
        self._pressing = [False] * len(self._squeeze_joints)
        self._squeezing = True
        self.set_force(max_force)
        self.closed = True
        self.shape = None

    def set_force(self, max_force: float) -> None:
        """Change the pad force of an ongoing close (velocity control saturates at it)."""
        self.squeeze_force = float(np.clip(max_force, 0.0, self.max_force))
        self._drive(*self._centring())

    def _drive(self, share: list[float], speeds: list[float] | None = None) -> None:
        """The joints that squeeze (the actuated ones; with the gears released also a jaw that
        follows one through a gear) close at the set speed; each saturates at the set force
        through its lever, times its `share` (1 but while released gears are kept by
        `_centring`). A joint that stalls on the object (`speeds`: the joints' velocities after
        the tick; STALL_FRACTION, STALL_TICKS) presses with that force as a joint torque, its
        velocity motor off, until it moves again (RESUME_FRACTION).

        In plain floats (it runs every physics tick while the hand squeezes): the products and
        quotients numpy made, in its order, so the same commands to the bit."""
        n = len(self._squeeze_joints) if not self._gears_engaged else len(self.actuated_cols)
        speed, top, force = self._speed, self.max_speed, self.squeeze_force
        levers = self._squeeze_lever_list[:n]
        directions = self._squeeze_direction_list[:n]
        targets = [d * min(speed / lever, top) for d, lever in zip(directions, levers, strict=True)]
        forces = [force * lever * g for lever, g in zip(levers, share[:n], strict=True)]
        if speeds is not None:
            for k in range(n):
                closing, wanted = speeds[k] * directions[k], abs(targets[k])
                if self._pressing[k]:
                    self._pressing[k] = closing <= RESUME_FRACTION * wanted
                    self._stalled[k] = 0
                elif closing < STALL_FRACTION * wanted:
                    self._stalled[k] += 1
                    self._pressing[k] = self._stalled[k] >= STALL_TICKS
                else:
                    self._stalled[k] = 0
        pressing = self._pressing[:n]
        joints = self._squeeze_joints[:n]
        self.client.setJointMotorControlArray(
            self.body, joints, pb.VELOCITY_CONTROL, targetVelocities=targets,
            forces=[0.0 if p else f for p, f in zip(pressing, forces, strict=True)])
        if any(pressing):
            pushed = [j for j, p in zip(joints, pressing, strict=True) if p]
            self.client.setJointMotorControlArray(
                self.body, pushed, pb.TORQUE_CONTROL,
                forces=[d * f for d, f, p in zip(directions, forces, pressing, strict=True) if p])

    def _centring(self) -> tuple[list[float], list[float] | None]:
        """Each actuated joint's share of the set force while the gears between them are
        released, and the squeezing joints' velocities (None with the gears engaged): a jaw
        pair whose coupled joint is off its geared position by e has the object (and the
        jaws) displaced x = -e x direction x lever / 2 towards that jaw (m, at the pads), and
        the jaw it is displaced towards pushes harder by g = x / CENTRE_SPAN (at most twice
        the force, the other jaw then none): a spring of 2 x force / CENTRE_SPAN (8000 N/m at
        20 N) that keeps the object where the gear would, instead of letting it float between
        two force-limited jaws (a box slid 13.5 mm along the Panda's jaws in a lift with the
        gear released and no centring)."""
        share = [1.0] * len(self._squeeze_joints)
        if self._gears_engaged:
            return share, None
        # the encoders of the squeezing joints alone: this runs right after each step, before
        # anything else reads the joints (a full reading costs 4x as much)
        states = self.client.getJointStates(self.body, self._squeeze_joints)
        q = [st[0] for st in states]
        for lead, follow, ratio, offset in self._pairs:
            e = q[follow] - (ratio * q[lead] + offset)
            x = -e * self._squeeze_direction_list[follow] * self._squeeze_lever_list[follow] / 2.0
            g = min(max(x / CENTRE_SPAN, -1.0), 1.0)
            share[follow] += g
            share[lead] -= g
        return share, [st[1] for st in states]

    def _centre(self) -> None:
        """Every physics tick while the hand squeezes (`_drive`, `_centring`)."""
        if self._squeezing and self.closed and self.shape is None:
            self._drive(*self._centring())

    def is_fully_closed(self, tolerance: float = 0.002) -> bool:
        """True when every actuated joint reached (or passed) its `closed` target in its
        closing direction (m or rad): nothing between the fingers."""
        q = self.finger_positions()[self.actuated_cols]
        closed = self.shape_targets("closed")[self.actuated_cols]
        return bool(np.all((q - closed) * self.direction >= -tolerance))

    def width(self) -> float:
        """Sum of the jaw openings (m) of a prismatic gripper."""
        return float(np.sum(self.finger_positions()))
