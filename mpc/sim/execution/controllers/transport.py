"""Simulation stage: the transport controller (Eq. 3): free, guarded and constrained arm motion."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import (
    CartesianLine,
    JointPath,
    force_norm,
    pose_error,
    servo_twist,
)
from mpc.sim.robot.robot import quat_to_matrix
from mpc.sim.world.world import quat_from_degrees

# s: a held grip whose pads all feel nothing this long is lost. The grasp_lost event's
# tactile debounce (0.1 s in the catalogues): over ten time constants of the pads' 20 Hz
# low-pass (8 ms), so a sliding contact's one-tick dropouts (Bullet #2963) do not count.
LOST_TIME = 0.1
# points a free move's joint-space path is checked at for passing through the object's clearance
# (Transport._cuts_in): 2 s moves at 4 mm per sample at 0.25 m/s at most a few mm apart,
# well under the centimetres a hand's clearance spans
PATH_SAMPLES = 100
# clearance radii behind the waypoint the via point of Transport._via may lie (the first whose
# joint path stays clear): past 3 a side stand-off's via is beyond most arms' reach anyway
VIA_STEPS = 3


def waypoint_orientation(wp: Mapping[str, Any]) -> np.ndarray | None:
    """A waypoint's quaternion [x, y, z, w] (3 numbers are read as roll, pitch, yaw degrees)."""
    orn = wp.get("orientation")
    if orn is None:
        return None
    if len(orn) == 3:
        return np.asarray(quat_from_degrees(orn))
    return np.asarray(orn, dtype=float)


class GripWatch:
    """A grip held at a motion's start that must keep being felt (transport and place with
    `hold`): held when, at the start, some pad reads on every side of an opposition; `lost`
    once its pads all felt nothing for LOST_TIME; `gone` while every pad is quiet."""

    def __init__(self, ctx: Context, hold: bool) -> None:
        hand = ctx.hand
        self.held = hold and hand is not None and hand.opposed(
            [float(f) > 0 for f in hand.pad_forces()])
        self.quiet_for = 0.0

    def gone(self, ctx: Context) -> bool:
        """A grip held at the start whose pads all read nothing now."""
        return self.held and not any(float(f) > 0 for f in ctx.hand.pad_forces())

    def lost(self, ctx: Context, dt: float) -> bool:
        """A grip held at the start whose pads all felt nothing for LOST_TIME (`dt`: the
        control period since the last call)."""
        if not self.held:
            return False
        self.quiet_for = self.quiet_for + dt if self.gone(ctx) else 0.0
        return self.quiet_for >= LOST_TIME


@register("transport")
class Transport(Controller):
    """Move the tool through waypoints; stop when the wrist force reaches the threshold (Eq. 3).

    A force stop is SUCCESS wherever along the path it happens: the state asked to move until
    contact (a place meets whatever is below the object, a push meets resistance).

    `free` moves in joint space to the IK solution of each waypoint (kept out of the object's
    clearance: `_clearance`, `_via`), `guarded` tracks a straight Cartesian line, `constrained`
    also servos the `fixed_axes` rotations to the start orientation.
    Each waypoint ends with a short Cartesian settle until within the tolerances.

    With `hold`, a hand whose pads grip at the start (an opposition with a pad reading on every
    side) must keep feeling the object: pads that all feel nothing for LOST_TIME end the motion
    with FAILURE ("grasp lost": the object slipped or was squeezed out). One side alone may
    still carry it with the links beside its pads, so a side going quiet is no loss. A force
    stop read while every pad is quiet is FAILURE too: the pads' load changes as the
    object leaves them, as it does when a support takes its weight.
    """

    def start(self, ctx: Context) -> None:
        robot = ctx.robot
        self.waypoints = list(self.p("waypoints"))
        self.mode = str(self.p("mode"))
        self.fixed_axes = list(self.p("fixed_axes"))
        self.hold_quat = robot.tool_pose()[1].copy()
        self.index = -1
        self.unreachable = False
        self.force_limit = self.p("force_threshold")
        if self.force_limit is not None:
            robot.tare()  # the wrist F/T, or the pads' load reference without one
        if not self.p("hold") and self.p("hand_shape"):
            ctx.hand.command_shape(self.p("hand_shape"))
        self.grip = GripWatch(ctx, bool(self.p("hold")))
        self._next_segment(ctx)

    def _next_segment(self, ctx: Context) -> bool:
        """Plan the motion to the next waypoint; False when there is none or it is unreachable."""
        self.index += 1
        if self.index >= len(self.waypoints):
            return False
        robot = ctx.robot
        wp = self.waypoints[self.index]
        p0, q0 = robot.tool_pose()
        orn = waypoint_orientation(wp)
        self.target_quat = q0.copy() if orn is None else orn / np.linalg.norm(orn)
        # the waypoint is for the hand's work point in its current shape (the tool point unless
        # the description names another): aim the tool point so that the work point gets there
        offset = ctx.hand.work_point() if ctx.hand is not None else np.zeros(3)
        self.target = np.asarray(wp["position"], dtype=float) - quat_to_matrix(self.target_quat) @ offset
        self.segment_start = ctx.time
        self.settling = False
        v, w = float(self.p("max_velocity")), float(self.p("max_angular_velocity"))
        a = float(self.p("max_acceleration"))
        self.then: np.ndarray | None = None
        if self.mode == "free":
            q_goal = robot.ik(self.target, self.target_quat)
            if q_goal is None:
                self.unreachable = True
                return False
            self.path = self._joint_path(robot, q_goal, p0)
            clear = self._clearance()
            if clear is not None and self._cuts_in(robot, self.path, p0, *clear):
                self._via(ctx, p0, *clear)
        else:
            self.path = CartesianLine.plan(p0, self.target, q0, self.target_quat,
                                           v_max=v, w_max=w, a_max=a)
        return True

    def _joint_path(self, robot: Any, q_goal: np.ndarray, p0: np.ndarray) -> JointPath:
        """The min-jerk joint move to `q_goal`, no faster than `max_velocity` on the straight
        line from `p0` to the target."""
        path = JointPath.plan(robot.joint_positions(), q_goal,
                              float(self.p("joint_speed_scale")) * robot.max_joint_velocity)
        v = float(self.p("max_velocity"))
        path.duration = max(path.duration, 1.875 * float(np.linalg.norm(self.target - p0)) / v)
        return path

    def _clearance(self) -> tuple[np.ndarray, float] | None:
        """The object's clearance a free move towards it keeps: the sphere about the planner's
        estimate of its centre through the waypoint, less `position_tolerance`. An approach's
        waypoint is the stand-off the planner chose for the open hand beside the object (the
        object's extent plus the hand's, along the approach), so the hand is clear of the
        object outside it. None without an estimate, and for a move holding the object (a
        carry starts at it)."""
        estimate = self.params.get("object_pose_estimate")  # factory-written; absent when a
        if not estimate or self.p("hold"):  # controller is driven directly: nothing to keep clear
            return None
        centre = np.asarray(estimate["position"], dtype=float)
        return centre, float(np.linalg.norm(self.target - centre)) - float(self.p("position_tolerance"))

    @staticmethod
    def _cuts_in(robot: Any, path: JointPath, p0: np.ndarray, centre: np.ndarray,
                 radius: float) -> bool:
        """Whether a joint path that starts outside the sphere (`centre`, `radius`) takes the
        tool point into it, by the arm's kinematic model at PATH_SAMPLES points. A wrist
        turning from pointing down to the side sweeps its tool point in an arc: uji's joint
        move to a +y stand-off went 8 cm past a can and knocked it over."""
        if float(np.linalg.norm(p0 - centre)) <= radius:
            return False
        for k in range(1, PATH_SAMPLES):
            q, _ = path.at(path.duration * k / PATH_SAMPLES)
            if float(np.linalg.norm(robot.chain.forward(q)[0][:3, 3] - centre)) < radius:
                return True
        return False

    def _via(self, ctx: Context, p0: np.ndarray, centre: np.ndarray, radius: float) -> None:
        """Replace a joint path that cuts into the object's clearance by a joint move to a point
        further back on the line from the object's centre through the waypoint, `k` clearance
        radii beyond the waypoint (k = 1 .. VIA_STEPS, the first whose joint path stays out),
        and then a straight line in along it to the waypoint, outside the sphere all the way.
        None clear (or reachable): a straight line from where the tool is (it starts outside
        the sphere and ends on it; the line of a tool point above or beside the object stays
        out unless it starts beyond the object)."""
        robot = ctx.robot
        out = self.target - centre
        out /= max(float(np.linalg.norm(out)), 1e-9)
        for k in range(1, VIA_STEPS + 1):
            via = self.target + k * radius * out
            q_via = robot.ik(via, self.target_quat)
            if q_via is None:
                continue
            path = self._joint_path(robot, q_via, p0)
            if not self._cuts_in(robot, path, p0, centre, radius):
                self.path, self.then = path, via
                self.note(ctx, f"waypoint {self.index}: the joint path passes within the "
                          f"object's clearance ({radius * 1000:.0f} mm); via "
                          f"{np.round(via, 3).tolist()}, then straight in")
                return
        self.path = CartesianLine.plan(
            p0, self.target, robot.tool_pose()[1], self.target_quat,
            v_max=float(self.p("max_velocity")), w_max=float(self.p("max_angular_velocity")),
            a_max=float(self.p("max_acceleration")))
        self.note(ctx, f"waypoint {self.index}: the joint path passes within the object's "
                  f"clearance ({radius * 1000:.0f} mm) from every point behind it: a straight "
                  "line instead")

    def update(self, ctx: Context) -> Status:
        robot = ctx.robot
        if self.p("hold"):
            ctx.hand.hold()
        if self.grip.lost(ctx, self.control_dt):
            robot.stop()
            return self.finish(ctx, Status.FAILURE, "grasp lost: the pads feel nothing")
        if self.unreachable or self.index >= len(self.waypoints):
            return self._done(ctx)
        if self.force_limit is not None and self._force(robot) >= float(self.force_limit):
            # the stop the state asked for (Eq. 3): contact, wherever along the path it comes
            robot.stop()
            if self.grip.gone(ctx):
                # a held object leaving the pads changes their load as a support does: with
                # every pad quiet, what was felt is the object lost
                return self.finish(ctx, Status.FAILURE, f"force {self._force(robot):.1f} N >= "
                                   "threshold with the grip gone: the object was lost")
            short = float(np.linalg.norm(robot.tool_pose()[0] - self.target))
            return self.finish(ctx, Status.SUCCESS, f"force {self._force(robot):.1f} N >= "
                               f"threshold, {short * 1000:.0f} mm short of waypoint {self.index}")
        t = ctx.time - self.segment_start
        if self.then is not None and t >= self.path.duration:  # at the via point: straight in
            p0, q0 = robot.tool_pose()
            self.then = None
            self.path = CartesianLine.plan(
                p0, self.target, q0, self.target_quat, v_max=float(self.p("max_velocity")),
                w_max=float(self.p("max_angular_velocity")), a_max=float(self.p("max_acceleration")))
            self.segment_start, t = ctx.time, 0.0
        if not self.settling and t >= self.path.duration:
            self.settling = True
            self.settle_start = ctx.time
        if not self.settling:
            self._track(ctx, t)
            return Status.RUNNING
        return self._settle(ctx)

    def _track(self, ctx: Context, t: float) -> None:
        robot = ctx.robot
        if isinstance(self.path, JointPath):
            robot.set_joint_velocities(self.path.velocity_command(
                t, robot.joint_positions(), 0.5 * self.control_dt, 5.0))
            return
        pos, quat, vel, omega = self.path.at(t)
        v, w = servo_twist(robot, pos, quat, vel=vel, omega=omega, fixed_axes=self._fixed(),
                           hold_quat=self.hold_quat)
        robot.set_tool_velocity(v, w)

    @staticmethod
    def _force(robot: Any) -> float:
        """Eq. 3's |F|: the wrist F/T; without one the tactile pads' load change (the Melfa)."""
        if robot.has_wrist_ft or robot.tactile is None:
            return force_norm(robot)
        return float(np.linalg.norm(robot.tactile.load_change()))

    def _fixed(self) -> list[str]:
        return self.fixed_axes if self.mode == "constrained" else []

    def _settle(self, ctx: Context) -> Status:
        robot = ctx.robot
        d_pos, d_rot = pose_error(robot, self.target, self.target_quat)
        if d_pos <= float(self.p("position_tolerance")) and (
                d_rot <= float(self.p("orientation_tolerance")) or self._fixed()):
            robot.hold_position()
            if not self._next_segment(ctx):
                return self._done(ctx)
            return Status.RUNNING
        if ctx.time - self.settle_start > float(self.p("settle_timeout")):
            robot.stop()
            return self.finish(ctx, Status.FAILURE,
                               f"waypoint {self.index} not reached ({d_pos * 1000:.1f} mm off"
                               f"{self._blocked(ctx)})")
        v, w = servo_twist(robot, self.target, self.target_quat, fixed_axes=self._fixed(),
                           hold_quat=self.hold_quat, v_max=float(self.p("max_velocity")))
        robot.set_tool_velocity(v, w)
        return Status.RUNNING

    @staticmethod
    def _blocked(ctx: Context) -> str:
        """What the sensors say about a motion that stopped short: the pads that read a contact
        (the open jaws landed on the object: it is nearer, or wider, than planned)."""
        hand = ctx.hand
        if hand is None:
            return ""
        forces = [float(f) for f in hand.pad_forces()]
        touching = [name for name, f in zip(hand.finger_names, forces, strict=False) if f > 0]
        if not touching:
            return ""
        return (f"; the pads of {', '.join(touching)} read "
                f"{', '.join(f'{f:.1f}' for f in forces if f > 0)} N: blocked by contact")

    def _done(self, ctx: Context) -> Status:
        if self.unreachable:
            ctx.robot.stop()
            return self.finish(ctx, Status.FAILURE, f"waypoint {self.index} unreachable (IK)")
        return self.finish(ctx, Status.SUCCESS)
