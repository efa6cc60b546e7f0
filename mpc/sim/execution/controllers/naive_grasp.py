"""Simulation stage: Sec. 5.1's naive grasp: forward to contact, close to contact, squeeze."""

from __future__ import annotations

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import to_tool, tool_twist


@register("naive_grasp")
class NaiveGrasp(Controller):
    """The baseline the paper compares with: it "does not react to tactile and force data".
    Move forward (tool z) up to `max_approach` or until a contact (wrist force or a pad), close
    stopping each finger at contact, raise the force to `grip_force` and end: success once the
    squeeze settled with any pad touching (the object is in the hand; whether the grip holds
    is for what follows, a lift, to find out: no stability check, unlike the robust grasp),
    failure when no pad touches (closed on nothing). The preshape opens to `pregrasp_size` (m
    between opposing pads) when one is given.

    `approach_to` (task frame, the factory's grasp point; null in Sec. 5.1's campaign): the
    forward move also ends where the tool point reaches that point's depth along the approach
    (at once when the state is entered there or beyond). A compiled task's guarded move has
    already brought the tool to the grasp point: from the side, the BH8-282's knuckles were
    the first to touch a 5 x 5 x 16 cm box, 7.6 cm further on, with the box against the palm
    and behind the pads' sweep (the cylindrical close meets on the axis 3.7 cm beyond the
    palm's 10 cm): the fingers closed on nothing beyond it."""

    def start(self, ctx: Context) -> None:
        robot = ctx.robot
        self.hold_quat = robot.tool_pose()[1].copy()
        self.origin = robot.tool_pose()[0].copy()
        self.preshape, self.grasp = robot.hand.grasp_shapes(str(self.p("hand_shape")))
        size = self.p("pregrasp_size")
        robot.hand.command_preshape(self.preshape, None if size is None else float(size))
        self.phase, self.phase_start = "preshape", ctx.time

    def _next(self, ctx: Context, phase: str) -> None:
        self.phase, self.phase_start = phase, ctx.time

    def update(self, ctx: Context) -> Status:
        t = ctx.time - self.phase_start
        robot = ctx.robot
        if self.phase == "preshape":
            robot.stop()
            if self.preshape_settled(ctx, self.phase_start):
                robot.tare()
                self.origin = robot.tool_pose()[0].copy()
                self.reach = self._reach(ctx)
                self._next(ctx, "approach")
            return Status.RUNNING
        if self.phase == "approach":
            return self._approach(ctx)
        robot.stop()
        if self.phase == "close":
            if self.fingers_stopped(ctx, self.phase_start):
                robot.hand.set_force(float(self.p("grip_force")))
                self._next(ctx, "squeeze")
                return Status.RUNNING
            return Status.RUNNING if not self.close_timed_out(ctx, self.phase_start) else \
                self.finish(ctx, Status.FAILURE, "the fingers never stopped")
        if t < float(self.p("settle_time")):
            return Status.RUNNING
        return self._result(ctx)

    def _reach(self, ctx: Context) -> float:
        """m: how far the forward move may go, `max_approach` or less: the depth of
        `approach_to` along the approach (tool z) from where it starts, at least 0."""
        limit = float(self.p("max_approach"))
        goal = self.p("approach_to")
        if goal is None:
            return limit
        depth = float(to_tool(ctx.robot, np.asarray(goal, float))[2])   # ahead: tool +z
        return float(np.clip(depth, 0.0, limit))

    def _approach(self, ctx: Context) -> Status:
        robot = ctx.robot
        w = robot.wrist_wrench()
        force = 0.0 if w is None else float(np.linalg.norm(w[:3]))
        touch = force >= float(self.p("force_threshold")) or any(
            robot.hand.finger_contacts(float(self.p("contact_force"))))
        travelled = -float(to_tool(robot, self.origin)[2])
        if touch or travelled >= self.reach:
            end = "max_approach" if self.reach >= float(self.p("max_approach")) else \
                "the grasp point"
            self.note(ctx, f"approach: {'contact' if touch else end} after "
                           f"{travelled:.3f} m; closing")
            robot.stop()
            # closing force 2 x the stop force, as the robust grasp's: a pad feels at least
            # 1 / (1 + mu) ~ 0.5 of its finger's force (friction along the face takes the rest),
            # so a finger closing with only the stop force may stall short of feeling it
            cf = float(self.p("contact_force"))
            robot.hand.close(float(self.p("close_speed")), 2.0 * cf, stop_force=cf,
                             shape=self.grasp)
            self._next(ctx, "close")
            return Status.RUNNING
        tool_twist(robot, np.array([0.0, 0.0, float(self.p("velocity"))]), self.hold_quat)
        return Status.RUNNING

    def _result(self, ctx: Context) -> Status:
        hand = ctx.robot.hand
        shown = np.round(hand.pad_forces(), 2).tolist()
        if any(hand.finger_contacts(0.5 * float(self.p("contact_force")))):
            return self.finish(ctx, Status.SUCCESS, f"closed and squeezed, pad forces {shown} N")
        return self.finish(ctx, Status.FAILURE, f"closed on nothing, pad forces {shown} N")
