"""Simulation stage: UJI's robust grasp (Fig. 4): alignment, sliding grasp, force adaptation."""

from __future__ import annotations

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import Ramp, to_tool, tool_twist


@register("robust_grasp")
class RobustGrasp(Controller):
    """Fig. 4. Phases: preshape, align (Eq. 1), slide (Eq. 2, fingers closing), adapt; a lost
    finger (the hand closed but a finger missed) opens the hand, shifts towards the contacts and
    retries. Sensors only: wrist F/T (tool axes, external wrench), pads, joint encoders."""

    def start(self, ctx: Context) -> None:
        robot = ctx.robot
        self.hold_quat = robot.tool_pose()[1].copy()
        self.ramp = Ramp(float(self.p("accel")), self.control_dt)
        self.preshape, self.grasp = robot.hand.grasp_shapes(str(self.p("hand_shape")))
        self.retries = 0
        self.corrections = 0
        self._enter(ctx, "preshape")
        robot.hand.command_shape(self.preshape)
        self.note(ctx, f"preshape {self.preshape}, grasp {self.grasp}")

    def _enter(self, ctx: Context, phase: str) -> None:
        self.phase = phase
        self.phase_start = ctx.time
        self.phase_origin = ctx.robot.tool_pose()[0].copy()
        self.debounce = 0.0
        self.align_sign = 0
        self.correct_until = -1.0
        self.reversals = 0

    def _move(self, ctx: Context, v_tool: np.ndarray) -> None:
        tool_twist(ctx.robot, self.ramp(v_tool), self.hold_quat)

    def _in_phase(self, ctx: Context) -> float:
        return ctx.time - self.phase_start

    def update(self, ctx: Context) -> Status:
        handler = getattr(self, f"_{self.phase}")
        status: Status = handler(ctx)
        return status

    # -- phases ----------------------------------------------------------------------------
    def _preshape(self, ctx: Context) -> Status:
        self._move(ctx, np.zeros(3))
        if self.preshape_settled(ctx, self.phase_start):
            ctx.robot.tare()
            self._enter(ctx, "align")
        return Status.RUNNING

    def _align(self, ctx: Context) -> Status:
        """Eq. 1: forward until contact; an off-centre contact moves sideways and back.

        Ty is compared at the contact-detection force (Ty * fz_threshold / |Fz|): the torque
        threshold then bounds the estimated contact point, |x_c| = |Ty / Fz| <= T / Fz_t, so a
        centred hand resting harder on the support does not read as off-centre. A correction
        lasts at least `correction_time` (hysteresis against chattering on an edge)."""
        robot = ctx.robot
        w = robot.wrist_wrench()
        fz, fz_t = float(w[2]), float(self.p("fz_threshold"))
        ty = float(w[4]) * fz_t / max(-fz, fz_t)
        touch = fz <= -fz_t or any(robot.hand.finger_contacts(float(self.p("contact_force"))))
        vx, vz, thr = float(self.p("vx")), float(self.p("vz")), float(self.p("torque_threshold"))
        if touch and abs(ty) > thr and self.reversals >= int(self.p("max_reversals")):
            # the off-centre torque flips side as soon as a correction starts: contacts on both
            # sides (a tilted hand's fingertips on the support, or an edge between the fingers),
            # which Eq. 1 cannot centre; stop aligning and close (Eq. 2)
            self.note(ctx, f"align: the contact flips side ({self.reversals} quick reversals, "
                           f"{self.corrections} corrections): the support, not the object; closing")
            self._start_close(ctx)
            return Status.RUNNING
        if touch and abs(ty) > thr:
            self._correct(ctx, 1 if ty > 0 else -1, fz, float(w[4]))
        if ctx.time < self.correct_until:
            v = np.array([self.align_sign * vx, 0.0, -vz])
        elif touch:
            self.debounce += self.control_dt
            v = np.zeros(3)
            if self.debounce >= 0.05:
                self.note(ctx, f"align: contact centred (Fz={fz:+.2f} N, Ty={w[4]:+.3f} N m), "
                               f"{self.corrections} correction(s)")
                self._start_close(ctx)
                return Status.RUNNING
        else:
            self.debounce = 0.0
            v = np.array([0.0, 0.0, vz])
        if self._advance(ctx) > float(self.p("max_approach")):
            return self.finish(ctx, Status.FAILURE, "align: no contact within max_approach")
        self._move(ctx, v)
        return Status.RUNNING

    def _correct(self, ctx: Context, sign: int, fz: float, ty: float) -> None:
        """Start (or extend) Eq. 1's correction: Ty > T: v_x - v_z; Ty < -T: -v_x - v_z."""
        if sign == -self.align_sign and ctx.time < self.correct_until:
            self.reversals += 1  # reversed before the previous correction had run its course
        if ctx.time >= self.correct_until or sign != self.align_sign:
            self.corrections += 1
            self.note(ctx, f"align: Ty={ty:+.3f} N m at Fz={fz:+.2f} N (contact at "
                           f"x={-ty / min(fz, -1e-6):+.3f} m): off-centre, moving "
                           f"{'+' if sign > 0 else '-'}x")
        self.align_sign, self.debounce = sign, 0.0
        self.correct_until = ctx.time + float(self.p("correction_time"))

    def _advance(self, ctx: Context) -> float:
        """Distance moved along the approach (tool z) since the phase began."""
        return float(to_tool(ctx.robot, self.phase_origin)[2] * -1.0)

    def _start_close(self, ctx: Context) -> None:
        self._enter(ctx, "slide")
        cf = float(self.p("contact_force"))
        ctx.robot.hand.close(float(self.p("close_speed")), 2.0 * cf, stop_force=cf,
                             shape=self.grasp)

    def _slide(self, ctx: Context) -> Status:
        """Eq. 2: keep light contact with the support while the fingers close: back off at
        Fz <= -Fz_t, forward at Fz >= Fz_t and also when no contact is felt (Fz > -Fz_t / 2,
        Fig. 6b), hold in between. Ends when no finger can close further."""
        robot = ctx.robot
        fz = float(robot.wrist_wrench()[2])
        thr, vz = float(self.p("fz_threshold")), float(self.p("vz"))
        if fz <= -thr:
            v = -vz
        elif fz >= thr or fz > -0.5 * thr:
            v = vz          # no contact: forward (Fig. 6b) until the light contact band
        else:
            v = 0.0
        self._move(ctx, np.array([0.0, 0.0, v]))
        if not self.fingers_stopped(ctx, self.phase_start):
            return Status.RUNNING if not self.close_timed_out(ctx, self.phase_start) else \
                self.finish(ctx, Status.FAILURE, "slide: the fingers never stopped")
        return self._evaluate_close(ctx)

    def _evaluate_close(self, ctx: Context) -> Status:
        hand = ctx.robot.hand
        touching = hand.finger_contacts(0.5 * float(self.p("contact_force")))
        names = [n for n, t in zip(hand.finger_names, touching, strict=True) if t]
        if not any(touching):
            return self.finish(ctx, Status.FAILURE, "slide: the fingers closed on nothing")
        self.touch_y = self._contact_y(ctx, touching)
        if hand.opposed(touching):
            self.note(ctx, f"slide: fingers stopped, contacts {names}; force adaptation")
            ctx.robot.hand.set_force(float(self.p("grip_force")))
            self._enter(ctx, "adapt")
            return Status.RUNNING
        return self._finger_lost(ctx, f"only {names} touch")

    def _contact_y(self, ctx: Context, touching: list[bool]) -> float:
        """Mean tool-y of the touching pads (across the hand, normal to the opposition axis)."""
        robot = ctx.robot
        ys = [to_tool(robot, robot.link_pose(link)[0])[1]
              for link, t in zip(robot.hand.pad_links, touching, strict=True)
              if t and link is not None]
        return float(np.clip(np.mean(ys), -0.04, 0.04)) if ys else 0.0

    def _finger_lost(self, ctx: Context, why: str) -> Status:
        """Open, back off and shift across the hand towards the detected contacts."""
        if self.retries >= int(self.p("max_retries")):
            return self.finish(ctx, Status.FAILURE, f"finger lost ({why}), no retries left")
        robot = ctx.robot
        shift = self.touch_y
        self.retries += 1
        self.note(ctx, f"finger lost ({why}): open, back off, shift y {shift:+.3f} m "
                       f"(retry {self.retries})")
        robot.hand.command_shape(self.preshape)
        self.shift = np.array([0.0, shift, -float(self.p("retreat"))])
        self._enter(ctx, "lost")
        return Status.RUNNING

    def _lost(self, ctx: Context) -> Status:
        robot = ctx.robot
        moved = to_tool(robot, self.phase_origin) * -1.0
        err = self.shift - moved
        if np.linalg.norm(err) < 0.002 and self._in_phase(ctx) > 0.5:
            robot.tare()
            self._enter(ctx, "align")
            return Status.RUNNING
        speed = max(float(self.p("vx")), float(self.p("vz")))
        v = 4.0 * err
        n = float(np.linalg.norm(v))
        self._move(ctx, v if n <= speed else v * (speed / n))
        return Status.RUNNING

    def _adapt(self, ctx: Context) -> Status:
        """Force adaptation: squeeze harder, then check the object is still held."""
        self._move(ctx, np.zeros(3))
        if self._in_phase(ctx) < float(self.p("settle_time")):
            return Status.RUNNING
        hand = ctx.robot.hand
        touching = hand.finger_contacts(0.5 * float(self.p("contact_force")))
        forces = np.round(hand.pad_forces(), 2).tolist()
        if hand.opposed(touching):
            return self.finish(ctx, Status.SUCCESS, f"grasp stable, pad forces {forces} N")
        return self._finger_lost(ctx, f"grasp lost in force adaptation, pads {forces} N")
