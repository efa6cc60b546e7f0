"""Simulation stage: the release controller (Eq. 5): open slowly, back off if the fingers jam."""

from __future__ import annotations

from typing import Any

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import servo_twist
from mpc.sim.robot.robot import quat_to_matrix

# m a side: how far the pads open past the object they hold, a finger's width; the same margin
# the pregrasp size adds to an estimated width (mpc.lower.params.PREGRASP_MARGIN; a test checks)
FINGER_CLEARANCE = 0.02


@register("release")
class Release(Controller):
    """Open the hand to `hand_shape` over `open_time`, then retreat `retreat_distance`.

    While opening, with a wrist F/T the arm moves back along the tool -z axis at
    `retreat_velocity` whenever Fz < -force_threshold (fingers blocked by the surface, Eq. 5),
    else it holds still. Without a wrist F/T (the Melfa) it only opens, then retreats.
    SUCCESS after the retreat; FAILURE if the fingers never reach the open shape.

    Opening to `open` next to walls or other objects: the fingers first open only back along
    the grasp's preshape `clear_preshape` until the pads are `clear_opening` apart (the
    object's estimated width plus a finger a side, the pregrasp size), which lets go of the
    object without sweeping the fingers through what stands beside it (a bin's walls, a fence;
    a hand fully open spans far more than the object); after the retreat the hand opens
    fully. Without either parameter, or for another `hand_shape`, it opens to it at once. A
    release never closes a finger: when the clearance would (the object is wider than its
    estimate), the pads open to FINGER_CLEARANCE a side past where they are instead.

    Fingers at their targets (or stopped) with a pad still feeling the object, while the wrist
    feels no surface below them, have not let go: the object is wedged between fingers on one side (the
    BH8-282's F1 and F2, 2.8 cm apart side by side). The hand then opens to `jammed_shape`
    (uji: its spread turns F1 and F2 apart), as a real hand's motors open against nothing but
    the object; null: no such shape (a parallel gripper has nothing beside a jaw).
    """

    def start(self, ctx: Context) -> None:
        robot, hand = ctx.robot, ctx.hand
        # No tare here: the hand may still press the object onto the support, and Fz relative
        # to that load would never read the surface blocking the fingers (Eq. 5). The last
        # tare (place's, in free air) is the reference.
        self.open_time = float(self.p("open_time"))
        self.final_shape = str(self.p("hand_shape"))
        self.clear = self._clear_targets(hand)
        target = hand.shape_targets(self.final_shape) if self.clear is None else self.clear
        travel = float(np.max(np.abs(target - hand.finger_positions())))
        speed = max(travel / self.open_time, 1e-3)
        if self.clear is None:
            hand.command_shape(self.final_shape, speed=speed)
        else:
            hand.command_preshape(str(self.p("clear_preshape")), opening=self.opening,
                                  speed=speed)
        self.target = target
        self.jammed = False
        self.p0, self.q0 = (v.copy() for v in robot.tool_pose())
        self.back = -quat_to_matrix(self.q0)[:, 2]
        self.backed = 0.0
        self.phase = "opening"
        robot.hold_position()

    def _clear_targets(self, hand: Any) -> np.ndarray | None:
        """The finger targets that clear the object (`clear_preshape` at `clear_opening`), or
        None: open to `hand_shape` at once (another shape than `open`, no estimate, no table,
        or a clearance no nearer than the open hand's)."""
        pre, opening = self.p("clear_preshape"), self.p("clear_opening")
        if pre is None or opening is None or hand.resolve_shape(self.final_shape) != "open":
            return None
        tolerance, open_q = float(self.p("open_tolerance")), hand.shape_targets("open")
        try:
            self.opening = float(opening)
            targets = np.asarray(hand.preshape_targets(str(pre), self.opening), float)
            if np.any(np.abs(targets - open_q) > np.abs(hand.finger_positions() - open_q)
                      + tolerance):
                # that would close a finger (the object is wider than its estimate): the pads
                # as far apart as they are (its width as they measure it) + a finger a side
                self.opening = hand.pad_opening() + 2 * FINGER_CLEARANCE
                targets = np.asarray(hand.preshape_targets(str(pre), self.opening), float)
        except (KeyError, ValueError):
            return None
        if np.allclose(targets, open_q, atol=tolerance):
            return None
        return targets

    def update(self, ctx: Context) -> Status:
        if self.phase == "opening":
            return self._opening(ctx)
        return self._retreat(ctx)

    def _opening(self, ctx: Context) -> Status:
        robot, hand = ctx.robot, ctx.hand
        wrench = robot.wrist_wrench()
        limit = self.p("force_threshold")  # null: no wrist F/T to feel the surface with
        surface = wrench is not None and limit is not None and wrench[2] < -float(limit)
        self._move_back(ctx, float(self.p("retreat_velocity")) if surface else 0.0)
        opened = np.all(np.abs(hand.finger_positions() - self.target)
                        <= float(self.p("open_tolerance")))
        # fingers stopped short of the shape (a wall beside them) with no pad on the object any
        # more: the object is let go, which is what the release is for; retreat
        still, touching = hand.is_still(), any(hand.finger_contacts())
        blocked = still and not touching
        due = self.elapsed(ctx) >= 0.5 * self.open_time
        if (opened or still) and touching and not surface and not self.jammed and due:
            self._open_jammed(ctx)   # the fingers got where they go, the object is still felt
            return Status.RUNNING
        if (opened or blocked) and due:
            self.phase = "retreat"
            self.note(ctx, self._opened_note(bool(opened)))
            return Status.RUNNING
        if self.elapsed(ctx) > 3.0 * self.open_time + 1.0:
            return self.finish(ctx, Status.FAILURE, "hand did not open")
        return Status.RUNNING

    def _open_jammed(self, ctx: Context) -> None:
        """The fingers stopped on the object (a pad still feels it): open to `jammed_shape`."""
        self.jammed = True
        shape = self.p("jammed_shape")
        if shape is None:
            return
        ctx.hand.command_shape(str(shape))
        self.target = ctx.hand.shape_targets(str(shape))
        self.note(ctx, f"fingers stopped with a pad on the object: opening to {shape}")

    def _opened_note(self, opened: bool) -> str:
        if not opened:
            return "fingers stopped short of the shape, no pad touching: let go"
        if self.clear is None:
            return "hand open"
        return f"hand open to {self.opening * 1000:.0f} mm between the pads"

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
                if self.clear is not None or self.jammed:  # clear of what stood beside: open fully
                    ctx.hand.command_shape(self.final_shape)
                    return self.finish(ctx, Status.SUCCESS, "retreated; opening fully")
                return self.finish(ctx, Status.SUCCESS)
            self._move_back(ctx, 0.0)
            return Status.RUNNING
        self._move_back(ctx, float(self.p("retreat_velocity")))
        return Status.RUNNING
