"""Simulation stage: the parallel-gripper grasp (Melfa, Sec. 5.3): close to contact, adapt force."""

from __future__ import annotations

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register


@register("grasp")
class Grasp(Controller):
    """Close the jaws until both tactile pads feel `contact_force`, then adapt the jaw force so
    the pads read `grip_force` (tactile force adaptation, the only correction the Melfa can do).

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
        self.phase = "closing"
        self.correction = 0.0
        self.settled_since: float | None = None
        approach_force = max(3.0 * self.contact, 0.3 * self.grip)
        hand.close(float(self.p("close_velocity")), min(approach_force, hand.max_force))

    def update(self, ctx: Context) -> Status:
        forces = ctx.hand.pad_forces()
        if self.elapsed(ctx) > float(self.p("timeout")):
            return self.finish(ctx, Status.FAILURE, f"no stable grasp in {self.p('timeout')} s")
        if self.phase == "closing":
            return self._closing(ctx, forces)
        return self._adapt(ctx, forces)

    def _closing(self, ctx: Context, forces: np.ndarray) -> Status:
        hand = ctx.hand
        if np.all(forces >= self.contact):
            self.phase = "adapting"
            self.note(ctx, f"contact on all pads ({np.round(forces, 2).tolist()} N)")
            hand.set_force(self.grip)
            return Status.RUNNING
        if hand.is_fully_closed() and self.elapsed(ctx) > 0.1:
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
