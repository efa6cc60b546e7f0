"""Simulation stage: the release controller (Eq. 5): open slowly, back off if the fingers jam."""

from __future__ import annotations

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import servo_twist
from mpc.sim.robot.robot import quat_to_matrix


@register("release")
class Release(Controller):
    """Open the hand to `hand_shape` over `open_time`, then retreat `retreat_distance`.

    While opening, with a wrist F/T the arm moves back along the tool -z axis at
    `retreat_velocity` whenever Fz < -force_threshold (fingers blocked by the surface, Eq. 5),
    else it holds still. Without a wrist F/T (the Melfa) it only opens, then retreats.
    SUCCESS after the retreat; FAILURE if the fingers never reach the open shape.
    """

    def start(self, ctx: Context) -> None:
        robot, hand = ctx.robot, ctx.hand
        # No tare here: the hand may still press the object onto the support, and Fz relative
        # to that load would never read the surface blocking the fingers (Eq. 5). The last
        # tare (place's, in free air) is the reference.
        target = hand.shape_targets(str(self.p("hand_shape")))
        travel = float(np.max(np.abs(target - hand.finger_positions())))
        self.open_time = float(self.p("open_time"))
        hand.command_shape(str(self.p("hand_shape")), speed=max(travel / self.open_time, 1e-3))
        self.target = target
        self.p0, self.q0 = (v.copy() for v in robot.tool_pose())
        self.back = -quat_to_matrix(self.q0)[:, 2]
        self.backed = 0.0
        self.phase = "opening"
        robot.hold_position()

    def update(self, ctx: Context) -> Status:
        if self.phase == "opening":
            return self._opening(ctx)
        return self._retreat(ctx)

    def _opening(self, ctx: Context) -> Status:
        robot, hand = ctx.robot, ctx.hand
        wrench = robot.wrist_wrench()
        limit = self.p("force_threshold")  # null: no wrist F/T to feel the surface with
        if wrench is not None and limit is not None and wrench[2] < -float(limit):
            self._move_back(ctx, float(self.p("retreat_velocity")))
        else:
            self._move_back(ctx, 0.0)
        opened = np.all(np.abs(hand.finger_positions() - self.target)
                        <= float(self.p("open_tolerance")))
        if opened and self.elapsed(ctx) >= 0.5 * self.open_time:
            self.phase = "retreat"
            self.note(ctx, "hand open")
            return Status.RUNNING
        if self.elapsed(ctx) > 3.0 * self.open_time + 1.0:
            return self.finish(ctx, Status.FAILURE, "hand did not open")
        return Status.RUNNING

    def _move_back(self, ctx: Context, speed: float) -> None:
        """Hold the pose reached so far, moving along tool -z at `speed`."""
        self.backed += speed * self.control_dt
        ref = self.p0 + self.back * self.backed
        v, w = servo_twist(ctx.robot, ref, self.q0, vel=self.back * speed)
        ctx.robot.set_tool_velocity(v, w)

    def _retreat(self, ctx: Context) -> Status:
        distance = float(self.p("retreat_distance"))
        if self.backed >= distance:
            err = np.linalg.norm(ctx.robot.tool_pose()[0] - (self.p0 + self.back * distance))
            if err < 0.005:
                ctx.robot.hold_position()
                return self.finish(ctx, Status.SUCCESS)
            self._move_back(ctx, 0.0)
            return Status.RUNNING
        self._move_back(ctx, float(self.p("retreat_velocity")))
        return Status.RUNNING
