"""Simulation stage: the place controller (Eq. 4): move down until the support is felt."""

from __future__ import annotations

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import force_norm, servo_twist
from mpc.sim.execution.controllers.transport import GripWatch


@register("place")
class Place(Controller):
    """Lower the held object along `direction` at `velocity` until contact, then stop (Eq. 4).

    Contact sensing: with a wrist F/T, the tared force norm reaching `force_threshold` (Eq. 4 as
    in the paper). Without one (the Melfa), the **tactile pads' load change**: the pads carry the
    object's weight as shear while it hangs; when the object lands, the support takes the weight
    and then pushes the object back into the jaws, so the summed pad contact force (normal +
    friction, tared at start) changes by `force_threshold`. A joint-velocity stall (the tool
    moving at under a third of the commanded speed for `stall_time`) is the backstop on both.
    FAILURE after `max_distance` without contact.

    With `hold`, a grip held at the start (a pad reading on every side of an opposition, as the
    transport's) must still be felt: pads that all feel nothing for LOST_TIME end the place
    with FAILURE ("grasp lost"), and a contact read while every pad is quiet is no support but
    the object gone (FAILURE too; one side quiet is no loss, as in the transport). The iiwa
    dropped a mug as its place began; the wrist then read the jaws meeting the shelf 19 cm
    lower as the support, and the release that followed "succeeded" with the mug fallen onto
    the table, tilted 64 degrees.
    """

    def start(self, ctx: Context) -> None:
        robot = ctx.robot
        robot.tare()
        d = np.asarray(self.p("direction"), dtype=float)
        self.direction = d / np.linalg.norm(d)
        self.p0, self.q0 = (v.copy() for v in robot.tool_pose())
        self.speed = float(self.p("velocity"))
        self.stalled_since: float | None = None
        self.grip = GripWatch(ctx, bool(self.p("hold")))

    def update(self, ctx: Context) -> Status:
        robot = ctx.robot
        if self.p("hold"):
            ctx.hand.hold()
        travelled = float((robot.tool_pose()[0] - self.p0) @ self.direction)
        if self.grip.lost(ctx, self.control_dt):
            robot.hold_position()
            return self.finish(ctx, Status.FAILURE, f"grasp lost: the pads feel nothing after "
                                                    f"{travelled * 1000:.0f} mm")
        contact = self._contact(ctx)
        if contact and self.grip.gone(ctx):
            # what was felt is not the held object meeting a support: every pad is quiet
            robot.hold_position()
            return self.finish(ctx, Status.FAILURE, f"{contact} after {travelled * 1000:.0f} mm "
                                                    "with the grip gone: the object was lost")
        if contact:
            robot.hold_position()
            return self.finish(ctx, Status.SUCCESS, f"support felt ({contact}) after "
                                                    f"{travelled * 1000:.0f} mm")
        if travelled > float(self.p("max_distance")):
            robot.hold_position()
            return self.finish(ctx, Status.FAILURE, "no support within max_distance")
        ramp = min(1.0, self.elapsed(ctx) / 0.2)
        depth = max(travelled, 0.0)
        ref = self.p0 + self.direction * depth
        v, w = servo_twist(robot, ref, self.q0)
        v = v - (v @ self.direction) * self.direction + self.direction * self.speed * ramp
        robot.set_tool_velocity(v, w)
        return Status.RUNNING

    def _contact(self, ctx: Context) -> str | None:
        """Which sensor detected the support, or None."""
        robot = ctx.robot
        threshold = float(self.p("force_threshold"))
        if robot.has_wrist_ft and force_norm(robot) >= threshold:
            return "wrist force"
        if (not robot.has_wrist_ft and robot.tactile is not None
                and float(np.linalg.norm(robot.tactile.load_change())) >= threshold):
            return "tactile load"
        return self._stalled(ctx)

    def _stalled(self, ctx: Context) -> str | None:
        if self.elapsed(ctx) < 0.4:
            return None
        speed = float(ctx.robot.tool_velocity()[0] @ self.direction)
        if speed < self.speed / 3:
            if self.stalled_since is None:
                self.stalled_since = ctx.time
            if ctx.time - self.stalled_since >= float(self.p("stall_time")):
                return "arm stall"
        else:
            self.stalled_since = None
        return None
