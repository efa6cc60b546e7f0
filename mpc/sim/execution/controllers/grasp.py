"""Simulation stage: the parallel-gripper grasp (Melfa, Sec. 5.3): approach, close to contact, adapt force."""

from __future__ import annotations

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import CartesianLine, force_norm, servo_twist
from mpc.sim.robot.robot import quat_to_matrix

# m: a hand nearer than this to its grasp point along the approach is there already (the arm's
# position tolerance, the transport catalogue's `position_tolerance`): it closes at once
APPROACH_SLACK = 0.005


@register("grasp")
class Grasp(Controller):
    """Approach, then close the jaws until both tactile pads feel `contact_force`, then adapt
    the jaw force so the pads read `grip_force` (tactile force adaptation, the only correction
    the Melfa can do).

    The approach (a guarded move along the tool's z axis, the approach direction): when the
    state is entered with the tool short of `approach_to` (the factory's grasp point, the
    object's estimated centre or as deep as the palm allows) by more than APPROACH_SLACK along
    the approach, the hand first moves on towards it at `approach_velocity`, stopping early at
    contact (a pad feels `contact_force`, or the wrist F/T `approach_force`). So a grasp entered
    from a stand-off above the object goes down to it instead of closing on air.

    SUCCESS once the pad force has stayed within 15 % of `grip_force` for `settle_time`;
    FAILURE when the jaws close fully without contact (nothing to grasp) or time runs out.
    The arm holds its pose; the hand keeps squeezing after the controller ends.
    """

    def start(self, ctx: Context) -> None:
        robot, hand = ctx.robot, ctx.hand
        robot.hold_position()
        if robot.tactile is None:
            raise ValueError(f"{robot.name}: grasp needs tactile pads")
        robot.tactile.tare()
        hand.resolve_shape(str(self.p("hand_shape")))  # KeyError for a shape the hand lacks
        self.grip = float(self.p("grip_force"))
        self.contact = float(self.p("contact_force"))
        self.correction = 0.0
        self.settled_since: float | None = None
        self.line = self._approach_line(ctx)
        if self.line is None:
            self._close(ctx)
        else:
            robot.tare()
            self.phase, self.phase_start = "approaching", ctx.time
            self.note(ctx, f"approach: {np.linalg.norm(self.line.delta) * 1000:.0f} mm along "
                      "the approach to the grasp point")

    def _approach_line(self, ctx: Context) -> CartesianLine | None:
        """The straight tool line along the approach (tool z) to the grasp point's depth, or
        None when there is no grasp point or the tool is there already."""
        goal = self.p("approach_to")
        if goal is None:
            return None
        pos, quat = ctx.robot.tool_pose()
        axis = quat_to_matrix(quat)[:, 2]
        depth = float((np.asarray(goal, float) - pos) @ axis)
        if depth <= APPROACH_SLACK:
            return None
        v = float(self.p("approach_velocity"))
        return CartesianLine.plan(pos, pos + depth * axis, quat, quat, v_max=v, w_max=1.0,
                                  a_max=4.0 * v)

    def _close(self, ctx: Context) -> None:
        self.phase, self.phase_start = "closing", ctx.time
        approach_force = max(3.0 * self.contact, 0.3 * self.grip)
        ctx.hand.close(float(self.p("close_velocity")), min(approach_force, ctx.hand.max_force))

    def update(self, ctx: Context) -> Status:
        forces = ctx.hand.pad_forces()
        if self.phase == "approaching":
            return self._approaching(ctx, forces)
        if ctx.time - self.phase_start > float(self.p("timeout")):
            return self.finish(ctx, Status.FAILURE, f"no stable grasp in {self.p('timeout')} s")
        if self.phase == "closing":
            return self._closing(ctx, forces)
        return self._adapt(ctx, forces)

    def _approaching(self, ctx: Context, forces: np.ndarray) -> Status:
        robot, line = ctx.robot, self.line
        assert line is not None
        t = ctx.time - self.phase_start
        touched = bool(np.any(forces >= self.contact)) or (
            robot.has_wrist_ft and force_norm(robot) >= float(self.p("approach_force")))
        if touched or t >= line.duration + 0.5:
            robot.hold_position()
            gone = float(np.linalg.norm(robot.tool_pose()[0] - line.p0))
            self.note(ctx, f"approach: {'contact' if touched else 'at the grasp point'} after "
                      f"{gone * 1000:.0f} mm; closing")
            self._close(ctx)
            return Status.RUNNING
        pos, quat, vel, omega = line.at(min(t, line.duration))
        robot.set_tool_velocity(*servo_twist(robot, pos, quat, vel=vel, omega=omega))
        return Status.RUNNING

    def _closing(self, ctx: Context, forces: np.ndarray) -> Status:
        hand = ctx.hand
        if np.all(forces >= self.contact):
            self.phase = "adapting"
            self.note(ctx, f"contact on all pads ({np.round(forces, 2).tolist()} N)")
            hand.set_force(self.grip)
            return Status.RUNNING
        if hand.is_fully_closed() and ctx.time - self.phase_start > 0.1:
            return self.finish(ctx, Status.FAILURE, "jaws closed fully: nothing grasped")
        return Status.RUNNING

    def _adapt(self, ctx: Context, forces: np.ndarray) -> Status:
        hand = ctx.hand
        if hand.is_fully_closed():
            return self.finish(ctx, Status.FAILURE, "object lost during force adaptation")
        measured = float(np.mean(forces))
        error = self.grip - measured
        self.correction += float(self.p("adapt_gain")) * error * self.control_dt
        self.correction = float(np.clip(self.correction, -0.5 * self.grip, 0.5 * self.grip))
        hand.set_force(self.grip + self.correction)
        if abs(error) <= 0.15 * self.grip and np.all(forces >= self.contact):
            if self.settled_since is None:
                self.settled_since = ctx.time
            if ctx.time - self.settled_since >= float(self.p("settle_time")):
                return self.finish(ctx, Status.SUCCESS, f"grip {measured:.1f} N")
        else:
            self.settled_since = None
        return Status.RUNNING
