"""Simulation stage: the place controller (Eq. 4): move down until the support is felt."""

from __future__ import annotations

from typing import Any

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import servo_twist
from mpc.sim.execution.controllers.transport import GripWatch

# N: the least change of the wrist force the F/T resolves, where its noise is lower: the JR3's
# 0.1 N, a thousandth of its 100 N full scale (as mpc.lower.params.FT_RESOLUTION; the simulated
# sensor does not quantise). Two readings SETTLE_WINDOW apart within it (or within 3 sigma
# of the difference of two noisy readings, 3 sqrt(2) sigma) are a reading that is not moving.
FT_RESOLUTION = 0.1
# s: the longest the place waits for a moving reading to settle before it tares. Measured: the
# slowest settle, uji's wrist after a transport stopped at 10 m/s^2 holding a 0.2 kg brick
# (tests/sim/test_place_settle.py), moved under 0.1 N in 1/30 s about 0.4 s after the stop
# (its descent began 0.43 s into the place); 2.5 times that. A reading still moving then is a
# vibration that does not decay (the Panda's brick rocked +-3.7 N across the jaws for 3 s): it
# is tared as it is, and only the force along the motion counts (below), which that rocking
# does not move.
SETTLE_MAX = 1.0
# s: the window the reading must stay within that resolution over: 1/30 s, the place's control
# period in every shipped catalogue (control_rate 30), at any control rate. A reading moving
# less is drifting under 3 N/s (0.1 N / (1/30 s)): uji's, settled so, drifted 0.9 N more.
SETTLE_WINDOW = 1.0 / 30.0
RAMP_TIME = 0.2  # s: the descent's speed ramps up over this (0.03 m/s: 0.15 m/s^2, no shake)


@register("place")
class Place(Controller):
    """Lower the held object along `direction` at `velocity` until contact, then stop (Eq. 4).

    Contact sensing: the **support's push against the motion**: the tared force, in the world
    frame, along `-direction` reaching `force_threshold` (Eq. 4 on the force the support exerts,
    not on the norm). With a wrist F/T it is the F/T's force; without one (the Melfa), the
    **tactile pads' load change**: the pads carry the object's weight as shear while it hangs;
    when the object lands, the support takes the weight and then pushes the object back into the
    jaws, so the summed pad contact force (normal + friction, tared at start) changes by
    `force_threshold` against the motion. A joint-velocity stall (the tool moving at under a
    third of the commanded speed for `stall_time`) is the backstop on both. FAILURE after
    `max_distance` without contact.

    **Settled tare.** The reading is tared where it is not moving: the place tares at its start
    and compares that reading with the one SETTLE_WINDOW later; while they differ by more than
    the sensor resolves (FT_RESOLUTION or 3 sqrt(2) sigma of its noise; the pads' `threshold`),
    the arm holds the start pose and the place tares again, for at most SETTLE_MAX (then a note
    says the reading still moved). A start whose reading is still costs nothing: it descends
    from its first tick while the check runs, with the same commands and the same tare. A brick
    lifted at 10 m/s^2 (user10's edge_params) had stopped the place in mid air: on the Panda the
    brick rocked between the jaws, +-3.7 N across them (tool y), a norm of 8.4 N at once; on uji
    the wrist, tared 0.03 s after the stop, relaxed by 4 N (along the motion: the tare had
    caught the stop's transient) within 1 s.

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
        self.settled_at: float | None = None   # elapsed time the descent ramps from
        self.tared_at = 0.0                    # elapsed time of the last tare
        self.retared = False                   # the reading moved: hold still until it settles
        self.last_reading: float | None = None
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
        self._settle(ctx)
        contact = self._contact(ctx) if self.settled_at is not None else None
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
        # a still start descends from its first tick while the check runs; a moving reading
        # holds the start pose (the servo, no speed along the motion) until it settles
        start = self.tared_at if self.settled_at is None else self.settled_at
        ramp = (0.0 if self.settled_at is None and self.retared
                else min(1.0, (self.elapsed(ctx) - start) / RAMP_TIME))
        depth = max(travelled, 0.0)
        ref = self.p0 + self.direction * depth
        v, w = servo_twist(robot, ref, self.q0)
        v = v - (v @ self.direction) * self.direction + self.direction * self.speed * ramp
        robot.set_tool_velocity(v, w)
        return Status.RUNNING

    def _settle(self, ctx: Context) -> None:
        """Tare on a reading that has stopped moving (or after SETTLE_MAX): see the class."""
        if self.settled_at is not None:
            return
        reading = self._against(ctx.robot)
        elapsed = self.elapsed(ctx)
        if self.last_reading is None:
            self.last_reading = reading
            return
        if elapsed - self.tared_at < SETTLE_WINDOW - 1e-9 and reading is not None:
            return
        if reading is None or abs(reading - self.last_reading) <= self._resolution(ctx.robot):
            # still since the last tare: it stands. A still start keeps its first tare and its
            # timing (the descent ramps from the first tick, as it did without the check); after
            # a re-tare the descent ramps from now.
            self.settled_at = elapsed if self.retared else self.tared_at
            return
        ctx.robot.tare()
        self.retared = True
        self.tared_at = elapsed
        self.last_reading = self._against(ctx.robot)
        if elapsed >= SETTLE_MAX:
            self.settled_at = elapsed
            sensor = "wrist force" if ctx.robot.has_wrist_ft else "pads' load"
            ctx.log.append(f"place: the {sensor} still moved after {SETTLE_MAX:g} s; "
                           "tared as it was")

    def _against(self, robot: Any) -> float | None:
        """The tared force against the motion (N, world frame, the support's push on the
        object): the wrist F/T's, else the pads' load change; None without either."""
        if robot.has_wrist_ft:
            w = robot.wrist_wrench()
            if w is None:
                return None
            force = robot.tool_rotation() @ np.asarray(w[:3], dtype=float)
        elif robot.tactile is not None:
            force = np.asarray(robot.tactile.load_change(), dtype=float)
        else:
            return None
        return float(-(force @ self.direction))

    def _resolution(self, robot: Any) -> float:
        """The least change of the reading that is not the sensor's own (see FT_RESOLUTION)."""
        if robot.has_wrist_ft:
            ft = robot.wrist_ft
            sigma = float(np.max(ft.noise[:3])) if ft is not None else 0.0
            return max(FT_RESOLUTION, 3.0 * np.sqrt(2.0) * sigma)
        # the pads' load (contact forces summed, noise-free in the model): the pads' threshold,
        # under which a pad reads 0
        return float(robot.tactile.threshold)

    def _contact(self, ctx: Context) -> str | None:
        """Which sensor detected the support, or None."""
        robot = ctx.robot
        threshold = float(self.p("force_threshold"))
        against = self._against(robot)
        if against is not None and against >= threshold:
            return "wrist force" if robot.has_wrist_ft else "tactile load"
        return self._stalled(ctx)

    def _stalled(self, ctx: Context) -> str | None:
        assert self.settled_at is not None
        if self.elapsed(ctx) - self.settled_at < 0.4:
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
