"""Simulation stage: the approach and alignment phases of UJI's robust grasp (Fig. 4): preshape,
Eq. 1's contact location and correction, levelling on the support, repositioning."""

from __future__ import annotations

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status
from mpc.sim.execution.controllers.motion import to_tool, tool_twist
from mpc.sim.robot.kinematics import quat_multiply, quat_to_matrix, rotation_error

ARRIVED = 0.002   # m: a repositioning waypoint counts as reached this close
# s: the F/T's 15 Hz low-pass settles to 95 % of a step in three time constants (3 x 10.6 ms)
FILTER_SETTLE = 0.032
# s: a contact is judged on a hand that stood still this long: braking from vz at brake_accel
# takes vz / brake_accel (0.06 / 3.8 = 16 ms), then the filter settles: 48 ms.
HOLD_S = 0.05
# The alignment moves the hand by this fraction of the contact's offset from its axis. The
# contact is a fingertip on the object's top, and the object extends to both sides of it: moving
# by the whole offset puts the axis over the contact and the opposite fingertip onto the far
# side of any object wider than the pregrasp margin (the correction then flips side); half of it
# puts the contact midway between the axis and the finger that touched, inside the pads' span.
CORRECTION_GAIN = 0.5
# m: a blocked fingertip this far above the support's height is on something else. The
# fingertip's far point and the corner that touches differ by the distal link's 18 mm width
# times sin 15 deg (the approach's tilt) = 4.7 mm, the pad's compliance at the 2 N closing
# force (1000 N/m) adds 2 mm: 1 cm, under the thinnest shipped object (the 1.5 cm plate).
SUPPORT_CLEARANCE = 0.01
# rad: the most the hand turns about a fingertip on the support to bring the others down
# (levelling). The BH8-282's fingertips span 0.18 m across the hand and its fingers are 0.12 m
# long (A2 + A3): past atan(0.12 / 0.18) = 0.59 rad the palm's edge, not a fingertip, meets
# the support first.
LEVEL_MAX = 0.59
# rad: the hand's orientation counts as reached this close (0.03 rad tilts a fingertip 0.12 m
# from the wrist by 3.6 mm, within the 1 cm SUPPORT_CLEARANCE)
TURNED = 0.03


def within_reach(v: np.ndarray, reach: float) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v if n <= reach else v * (reach / n)


def contact_point(w: np.ndarray, lever: float, fz_min: float, reach: float) -> np.ndarray:
    """Tool-frame (x, y) of a contact from the wrist wrench [F, T] (tool axes, torque about the
    sensor): tau = r x F with the contact in the tool's plane, `lever` m beyond the sensor
    (r_z, the fingertips' plane): r_x = (r_z Fx - Ty) / Fz, r_y = (Tx + r_z Fy) / Fz. The
    fingertips' friction on a support gives lateral forces whose torque over that lever is as
    large as the normal force's. |Fz| is floored at `fz_min`; the result is kept within `reach`
    (the fingers' reach: half the pregrasp opening)."""
    fz = min(float(w[2]), -fz_min)
    r = np.array([(lever * float(w[0]) - float(w[4])) / fz, (float(w[3]) + lever * float(w[1])) / fz])
    return within_reach(r, reach)


def _cross2(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    u = 0.0 if float(ab @ ab) < 1e-12 else float(np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + u * ab)))


def hull_distance(p: np.ndarray, points: list[np.ndarray]) -> float:
    """Distance (m) from the 2-D point `p` to the convex hull of one to three 2-D points (0
    inside the triangle); infinity for no point."""
    if not points:
        return float("inf")
    if len(points) == 3:
        a, b, c = points
        signs = [_cross2(v - u, p - u) for u, v in ((a, b), (b, c), (c, a))]
        if all(x >= 0 for x in signs) or all(x <= 0 for x in signs):
            return 0.0
    pairs = [(u, v) for i, u in enumerate(points) for v in points[i:]]
    return min(_segment_distance(p, u, v) for u, v in pairs)



class RobustApproach(Controller):
    """The robust grasp's phases up to the close (RobustGrasp adds the close and the stability
    judgement, `_start_close` onwards): preshape, align (Eq. 1: an off-centre contact, located
    from the wrist torque, makes the hand back off and move over it), level (a tilted hand's
    fingertip on the support) and shift (the repositioning waypoints)."""

    def _open(self, ctx: Context) -> None:
        size = self.p("pregrasp_size")
        ctx.robot.hand.command_preshape(self.preshape, None if size is None else float(size))

    def _enter(self, ctx: Context, phase: str) -> None:
        self.phase = phase
        self.phase_start = ctx.time
        self.phase_origin = ctx.robot.tool_pose()[0].copy()
        self.debounce = 0.0
        self.touched = 0.0                    # s of the hold with a touch

    def _move(self, ctx: Context, v_tool: np.ndarray, rot: np.ndarray | None = None) -> None:
        """motion.tool_twist of the ramped `v_tool`; `rot`: the tool's axes this tick
        (quat_to_matrix of tool_pose's quaternion) where the caller computed them already."""
        v = self.ramp(v_tool)
        robot = ctx.robot
        quat = robot.tool_pose()[1]
        if rot is None:
            rot = quat_to_matrix(quat)
        robot.set_tool_velocity(rot @ v, 4.0 * rotation_error(self.hold_quat, quat))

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
        """Eq. 1: forward at vz until contact, then brake (`brake_accel`) and stand still for
        HOLD_S: the contact is judged on a still hand (no inertia in the wrench, no impact
        transient) and a touch is kept through the brake (whose inertia reads as a pull).
        The contact point follows from the wrist torque, tau = r x F (contact_point). It is
        off-centre when |r| > torque_threshold / fz_threshold (the torque compared at the
        contact-detection force, so a centred hand pressing harder does not read off-centre);
        then the hand backs off along the approach and moves over the object before
        approaching again, instead of pushing the object over while it corrects."""
        robot = ctx.robot
        w = robot.wrist_wrench()
        fz, fz_t = float(w[2]), float(self.p("fz_threshold"))
        touch = fz <= -fz_t or any(robot.hand.finger_contacts(float(self.p("contact_force"))))
        # _advance and _move with the tool's axes computed once this tick
        pos, quat = robot.tool_pose()
        rot = quat_to_matrix(quat)
        advance = float((rot.T @ (np.asarray(self.phase_origin, float) - pos))[2] * -1.0)
        if advance > float(self.p("max_approach")):
            return self.finish(ctx, Status.FAILURE, "align: no contact within max_approach")
        if not touch and self.debounce == 0.0:
            self._move(ctx, np.array([0.0, 0.0, float(self.p("vz"))]), rot)
            return Status.RUNNING
        self._brake(ctx)
        self.debounce += self.control_dt
        self.touched += self.control_dt if touch else 0.0
        if self.debounce < HOLD_S:
            return Status.RUNNING
        held = self.touched > 0.0   # any touch during the hold (a light one flickers)
        self.debounce = self.touched = 0.0
        # the still hand's wrench locates the contact (tau = r x F needs the force): it must
        # still press at least Eq. 2's light-contact level (half fz_threshold, Fig. 6b) or a
        # pad feel the touching level; a touch that left nothing (the hand read Fz = +0.36 N
        # and closed in the air) is approached again
        pressed = fz <= -0.5 * fz_t or any(robot.hand.finger_contacts(
            0.5 * float(self.p("contact_force"))))
        if not held or not pressed:
            return Status.RUNNING   # the contact was lost while stopping: approach again
        return self._judge_contact(ctx, w, fz)

    def _brake(self, ctx: Context) -> None:
        """Stop at `brake_accel` (the ramp's `accel` only limits speeding up: its inertia
        would read as a contact; braking after one reads as a pull, and the touch is kept)."""
        dv = float(self.p("brake_accel")) * self.control_dt
        self.ramp.v = self.ramp.v - np.clip(self.ramp.v, -dv, dv)
        tool_twist(ctx.robot, self.ramp.v, self.hold_quat)

    def _judge_contact(self, ctx: Context, w: np.ndarray, fz: float) -> Status:
        """A still hand's contact: the support (close there), off-centre (Eq. 1's correction)
        or centred (close, Eq. 2)."""
        r = self._contact_point(ctx, w)
        torque = float(np.linalg.norm(r)) * float(self.p("fz_threshold"))
        if torque > float(self.p("torque_threshold")):
            if self._on_support(ctx, r) or self._moved_with_hand(ctx, r):
                self.note(ctx, f"align: contact at x={r[0]:+.3f}, y={r[1]:+.3f} m among the "
                               "fingertips low enough to rest on the support, or where it read "
                               f"before the last correction: the support, {self.corrections} "
                               "correction(s)")
                self._remember_support(ctx, r)
                self._level_or_close(ctx, r)
                return Status.RUNNING
            self.last_contact = self._to_task(ctx, r)
            return self._off_centre(ctx, r, fz, w)
        self.last_contact = self._to_task(ctx, r)
        self.note(ctx, f"align: contact centred (Fz={fz:+.2f} N, Tx={w[3]:+.3f}, "
                       f"Ty={w[4]:+.3f} N m), {self.corrections} correction(s)")
        self._start_close(ctx)
        return Status.RUNNING

    # -- levelling on the support ---------------------------------------------------------
    def _level_or_close(self, ctx: Context, r: np.ndarray) -> None:
        """A fingertip alone on the support off the axis (|r| over the centred tolerance) means
        the hand meets the support tilted: the others pass above it, and a close sweeps over
        any object lower than their height (a 15 deg tilt over the 0.18 m fingertip span is
        4.7 cm). Once per grasp, turn the hand about that fingertip until the wrist reads the
        contact centred (Eq. 1's condition, reached by turning instead of moving: the
        fingertips share the load), then close (Eq. 2)."""
        tolerance = self._centred()
        robot = ctx.robot
        tips = [t for t in robot.hand.fingertips() if t is not None]
        xy = [to_tool(robot, t)[:2] for t in tips]
        k = int(np.argmin([float(np.linalg.norm(p - r)) for p in xy])) if xy else 0
        alone = len(xy) >= 2 and float(np.linalg.norm(xy[k] - r)) <= tolerance
        if alone and float(np.linalg.norm(r)) > tolerance and self._raised(tips, k):
            self._on_object(ctx, r, "above another fingertip")
            return
        if self.levelled or float(np.linalg.norm(r)) <= tolerance or not alone:
            # (several fingertips on the support read at their force-weighted centroid,
            # away from every one of them: the hand already rests on it)
            self.note(ctx, "align: closing (Eq. 2)")
            self._start_close(ctx)
            return
        self.levelled = True
        rot = quat_to_matrix(robot.tool_pose()[1])
        self.pivot = np.asarray(tips[k], float)
        self.pivot_k = k                      # its index among the fingertips
        u = np.asarray(r, float) / float(np.linalg.norm(r))
        # about z x u the fingertips opposite the contact move forward (tool +z)
        self.level_axis = rot @ np.array([-u[1], u[0], 0.0])
        span = max(float(np.linalg.norm(p - xy[k])) for p in xy)
        # the farthest fingertip moves at the sliding grasp's speed (it presses the support)
        self.level_rate = float(self.p("slide_vz")) / max(span, tolerance)
        self.level_quat = robot.tool_pose()[1].copy()
        self.spin = np.zeros(3)
        self._enter(ctx, "level")
        self.note(ctx, f"align: one fingertip on the support at x={r[0]:+.3f}, y={r[1]:+.3f} m "
                       "(the hand meets it tilted); turning about it to level the fingertips")

    def _level(self, ctx: Context) -> Status:
        """Turn about the pivot fingertip at level_rate, moving forward along tool z when the
        contact is lost (under half the detection force, as Eq. 2), until the contact reads
        centred, the wrist feels twice the detection force (turning about the pivot presses a
        second contact: another fingertip met the support, or the object), or LEVEL_MAX is
        turned; then hold that orientation and close (Eq. 2)."""
        robot = ctx.robot
        w = robot.wrist_wrench()
        fz, thr = float(w[2]), float(self.p("fz_threshold"))
        tolerance = self._centred()
        turned = float(np.linalg.norm(rotation_error(self.level_quat, robot.tool_pose()[1])))
        # the turn's angular acceleration loads the wrist with the hand's inertia (it read
        # the contact 5 cm nearer the axis within 20 ms): judged once the spin is steady
        # (spin-up at the ramp's rate, slide_vz / accel) and the filter has settled
        steady = ctx.time - self.phase_start >= \
            float(self.p("slide_vz")) / float(self.p("accel")) + FILTER_SETTLE
        centred = steady and fz <= -thr and \
            float(np.linalg.norm(self._contact_point(ctx, w))) <= tolerance
        # beyond the paper: the turn brings the other fingertips down past the pivot only when
        # the pivot rests on something raised above the support (`_raised`); judged every
        # tick, not only once the turn ends: a thin box's top took a 34 deg, 3 s turn
        tips = [t for t in robot.hand.fingertips() if t is not None]
        raised = self._raised(tips, self.pivot_k)
        if centred or (steady and fz <= -2.0 * thr) or turned >= LEVEL_MAX or raised:
            pos = robot.tool_pose()[0]
            if raised:
                # the others went down past the pivot: it rests on something raised above
                # the support, the object (its top taken for the support), not on the support
                self.hold_quat = self.level_quat.copy()
                self._move(ctx, np.zeros(3))
                r = (quat_to_matrix(self.level_quat).T @ (tips[self.pivot_k] - pos))[:2]
                self._on_object(ctx, r, f"after turning {np.degrees(turned):.1f} deg about it")
                return Status.RUNNING
            self.hold_quat = robot.tool_pose()[1].copy()
            self.note(ctx, f"align: turned {np.degrees(turned):.1f} deg about the fingertip, "
                           f"contact {self._level_end(centred, fz)}, Fz={fz:+.2f} N; "
                           "closing (Eq. 2)")
            self._move(ctx, np.zeros(3))
            self._start_close(ctx)
            return Status.RUNNING
        vz = float(self.p("slide_vz"))
        along = vz if fz > -0.5 * thr else 0.0
        pos, quat = robot.tool_pose()
        rot = quat_to_matrix(quat)
        omega = self.level_rate * self.level_axis
        step = float(self.p("accel")) * self.control_dt / max(vz, 1e-6)
        self.spin = self.spin + np.clip(omega - self.spin, -step * self.level_rate,
                                        step * self.level_rate)
        v_task = np.cross(self.spin, pos - self.pivot)
        v_tool = self.ramp(rot.T @ v_task + np.array([0.0, 0.0, along]))
        robot.set_tool_velocity(rot @ v_tool, self.spin)
        return Status.RUNNING

    @staticmethod
    def _raised(tips: list[np.ndarray], k: int) -> bool:
        """Whether fingertip `k` (task positions, the encoders') is more than SUPPORT_CLEARANCE
        above another fingertip: a support is the lowest surface under the hand (a plane the
        object stands on), so no fingertip reaches below one that rests on it; `k` then rests
        on something raised above the support: the object's top."""
        z = float(tips[k][2])
        return any(float(t[2]) < z - SUPPORT_CLEARANCE for i, t in enumerate(tips) if i != k)

    def _on_object(self, ctx: Context, r: np.ndarray, why: str) -> None:
        """A contact taken for the support at a lone fingertip that is raised above another
        fingertip (`_raised`): the object's top, off the axis at `r` (tool x, y): Eq. 1's
        correction over it (or, after max_corrections, the close)."""
        self.note(ctx, f"align: the fingertip at x={r[0]:+.3f}, y={r[1]:+.3f} m is "
                       f"{why} by over {SUPPORT_CLEARANCE:.2f} m: the object, not the support")
        self.last_contact = self._to_task(ctx, r)
        w = ctx.robot.wrist_wrench()
        if self.corrections >= int(self.p("max_corrections")):
            self.note(ctx, "align: no correction left; closing (Eq. 2)")
            self._start_close(ctx)
            return
        self._off_centre(ctx, r, float(w[2]), w)

    def _moved_with_hand(self, ctx: Context, r: np.ndarray) -> bool:
        """Whether the contact after an Eq. 1 correction moved with the hand: a point of the
        object stays where it was, so it reads `shift` nearer the axis (r_before - shift); a
        fingertip meeting a plane (the support) reads where it read before, wherever the hand
        is, and at the same height. Nearer the old reading than the expected one, with the
        fingertip at that contact within SUPPORT_CLEARANCE of its height then: the support (a
        round object's shoulder also reads near the old place, but a fingertip meets it
        lower or higher as the hand moves over it: the sphere read 2 cm lower)."""
        if self.corrected is None:
            return False
        before, shift, z = self.corrected
        r = np.asarray(r, float)
        if float(np.linalg.norm(r - before)) >= float(np.linalg.norm(r - (before - shift))):
            return False
        now = self._tip_height(ctx, r)
        return z is None or now is None or abs(now - z) <= SUPPORT_CLEARANCE

    def _tip_height(self, ctx: Context, r: np.ndarray) -> float | None:
        """Task z of the fingertip nearest the contact at `r` (tool x, y); None without one."""
        tips = [t for t in ctx.robot.hand.fingertips() if t is not None]
        if not tips:
            return None
        d = [float(np.linalg.norm(to_tool(ctx.robot, t)[:2] - r)) for t in tips]
        return float(tips[int(np.argmin(d))][2])

    def _level_end(self, centred: bool, fz: float) -> str:
        if centred:
            return "centred"
        return "pressed" if fz <= -2.0 * float(self.p("fz_threshold")) else "still off the axis"

    def _on_support(self, ctx: Context, r: np.ndarray) -> bool:
        """Whether the contact located at `r` (tool x, y) is the support the object stands on,
        not the object: it lies among the fingertips (within the centred tolerance,
        torque_threshold / fz_threshold, of their convex hull) whose pads' far ends are below
        the object estimate's centre height. Coming from above, the hand meets an object's
        upper half first; a fingertip that reached below the object's centre without touching
        it stands on what the object stands on, and fingertips on a flat support load the
        wrist at their own (force-weighted) centroid: three on a table read as one contact
        a third of the way from F1 and F2 to F3, off the axis, yet no correction of Eq. 1
        moves the hand off it. Then the sliding grasp (Eq. 2) is what handles it (Fig. 6a).
        Once the fingertips met the support (a close began there), its height is known: a
        fingertip more than SUPPORT_CLEARANCE above it is on the object, whatever the
        estimate says (the estimate is off by the approach's error)."""
        estimate = self.p("object_pose_estimate") or {}
        if self.support_z is not None:
            height = self.support_z + SUPPORT_CLEARANCE
        elif estimate.get("position") is not None:
            height = float(estimate["position"][2])
        else:
            return False
        low = [to_tool(ctx.robot, tip)[:2] for tip in ctx.robot.hand.fingertips()
               if tip is not None and float(tip[2]) < height]
        tolerance = self._centred()
        return hull_distance(np.asarray(r, float), low) <= tolerance

    def _remember_support(self, ctx: Context, r: np.ndarray) -> None:
        """The support's height (task z): the lowest fingertip's, the one resting on it; and
        where the wrist located it (`r`, tool x, y), for a close that then finds nothing."""
        self.support_contact = self._to_task(ctx, r)
        tips = [tip for tip in ctx.robot.hand.fingertips() if tip is not None]
        if tips and self.support_z is None:
            self.support_z = min(float(tip[2]) for tip in tips)

    def _centred(self) -> float:
        """m: a contact this close to the hand's axis is centred, torque_threshold /
        fz_threshold (the torque the detection force gives at that lever)."""
        return float(self.p("torque_threshold")) / float(self.p("fz_threshold"))

    def _contact_point(self, ctx: Context, w: np.ndarray) -> np.ndarray:
        """The contact from the wrist wrench, within the hand's reach: the fingertips' farthest
        distance from the axis (encoders). Half the pregrasp opening is no bound: F1 and F2
        sit 25 mm off the opposition axis and their links' ends reach beyond the pad faces,
        so a contact there read 75 % of its distance off the axis."""
        tips = [to_tool(ctx.robot, tip)[:2] for tip in ctx.robot.hand.fingertips()
                if tip is not None]
        reach = max((float(np.linalg.norm(t)) for t in tips),
                    default=0.5 * float(self.p("pregrasp_size") or 0.2))
        # |Fz| floored at the pressing level a judged touch needs (half fz_threshold, `_align`):
        # a still hand's contact relaxes below the detection force, and dividing its torque
        # by the full threshold put the contact nearer the axis (1.35 N read 67 % of it)
        return contact_point(w, self.lever, 0.5 * float(self.p("fz_threshold")), reach)

    def _to_task(self, ctx: Context, r: np.ndarray) -> np.ndarray:
        pos, quat = ctx.robot.tool_pose()
        return np.asarray(pos + quat_to_matrix(quat) @ np.array([r[0], r[1], 0.0]))

    def _off_centre(self, ctx: Context, r: np.ndarray, fz: float, w: np.ndarray) -> Status:
        if self.corrections >= int(self.p("max_corrections")):
            # still off-centre after every correction: contacts on both sides or a tilted
            # hand's fingertip on the support, which Eq. 1 cannot centre; close (Eq. 2)
            self.note(ctx, f"align: still off-centre after {self.corrections} corrections "
                           f"(contact at x={r[0]:+.3f}, y={r[1]:+.3f} m): the support, not the object")
            self._remember_support(ctx, r)
            self._level_or_close(ctx, r)
            return Status.RUNNING
        self.corrections += 1
        shift = CORRECTION_GAIN * r
        self.corrected = (np.asarray(r, float).copy(), shift, self._tip_height(ctx, r))
        self.note(ctx, f"align: Tx={w[3]:+.3f}, Ty={w[4]:+.3f} N m at Fz={fz:+.2f} N: contact at "
                       f"x={r[0]:+.3f}, y={r[1]:+.3f} m, off-centre; backing off, moving "
                       f"{'+' if r[0] > 0 else '-'}x {shift[0]:+.3f}, y {shift[1]:+.3f} m")
        self._reposition(ctx, shift)
        return Status.RUNNING

    def _reposition(self, ctx: Context, shift: np.ndarray, reopen: bool = False,
                    turn: float = 0.0, clear: bool = False) -> None:
        """Back off `retreat` along the approach, then move `shift` (tool x, y) sideways. After
        a close (`reopen`) the back-off also undoes the Eq. 2 advance since the close began, and
        the fingers reopen only then: they swing out beyond the palm as they open. `turn`
        (rad) turns the hand about the approach (tool z) once backed off and reopened.
        `clear` (beyond the paper): the object stands beside the fingers, not under the palm
        (a close that lost a finger or met nothing): back off at least to the height the
        grasp's first approach started from (`approach_start`, the pre-grasp pose, clear of
        the object by the planner's standoff) before moving sideways or turning. From the
        Eq. 2 height the fingers, swinging open and then moving over the object, swept
        into its side: tall boxes, thin boxes and cylinders under the +-5 cm error were
        knocked over there, and no later close found them standing."""
        back = -float(self.p("retreat"))
        if reopen:
            back -= max(float(to_tool(ctx.robot, self.close_origin)[2]) * -1.0, 0.0)
        self.cleared = clear
        if clear:
            back = min(back, float(to_tool(ctx.robot, self.approach_start)[2]))
        self.targets = [np.array([0.0, 0.0, back]), np.array([shift[0], shift[1], back])]
        self.reopen = reopen
        self.turn = turn
        self.support_contact = None       # the next approach locates its own
        if reopen:
            self.corrected = None         # a retry's shift is no Eq. 1 correction
        self._enter(ctx, "shift")

    def _advance(self, ctx: Context) -> float:
        """Distance moved along the approach (tool z) since the phase began."""
        return float(to_tool(ctx.robot, self.phase_origin)[2] * -1.0)

    def _shift(self, ctx: Context) -> Status:
        """Through the repositioning waypoints (tool offsets from where the phase began)."""
        robot = ctx.robot
        pos, quat = robot.tool_pose()
        rot = quat_to_matrix(quat)   # to_tool's, and _move's: the pose is this tick's throughout
        moved = (rot.T @ (np.asarray(self.phase_origin, float) - pos)) * -1.0
        err = self.targets[0] - moved
        if np.linalg.norm(err) < ARRIVED:
            self.targets.pop(0)
            if self.reopen:
                self.reopen = False
                self._open(ctx)
            if self.turn:
                half = 0.5 * self.turn
                self.hold_quat = quat_multiply(self.hold_quat,
                                               [0.0, 0.0, np.sin(half), np.cos(half)])
                self.turn = 0.0
            if not self.targets and not self._turned(ctx):
                self.targets = [moved.copy()]   # hold here while the hand turns
            if not self.targets:
                self._move(ctx, np.zeros(3), rot)
                robot.tare()
                self._enter(ctx, "align")
                return Status.RUNNING
            err = self.targets[0] - moved
        # at the faster of vx and vz with a stop the ramp can follow: sqrt(accel |err|) is the
        # speed from which half the ramp's deceleration (accel) stops within the remaining
        # |err| (v^2 / (2 x accel / 2) = |err|; the other half is margin for the arm's lag);
        # the former proportional law (4 |err|) took 0.7 s over a waypoint's last 3 cm
        n = float(np.linalg.norm(err))
        cap = max(float(self.p("vx")), float(self.p("vz")))
        if len(self.targets) == 2 or self.cleared:
            # the back-off (the first waypoint, straight back along the approach) retraces the
            # column the hand came down (nothing met there on the way down): no contact to
            # stop for, only the ramp limits it (sqrt(accel |err|): 0.17 m/s for the 3 cm
            # `retreat`, 0.33 m/s for an 11 cm `clear`; at vz the 11 cm took 1.8 s). So does
            # the sideways move at the pre-grasp height after a `clear` back-off: that height
            # is above the object's top, wherever the hand is over it
            cap = np.inf
        speed = min(cap, float(np.sqrt(float(self.p("accel")) * n)))
        self._move(ctx, err * (speed / max(n, 1e-9)), rot)
        return Status.RUNNING

    def _turned(self, ctx: Context) -> bool:
        """Whether the hand's orientation is within TURNED of the one it holds."""
        error = rotation_error(self.hold_quat, ctx.robot.tool_pose()[1])
        return float(np.linalg.norm(error)) <= TURNED

    def _start_close(self, ctx: Context) -> None:
        """Begin the close (Eq. 2): the subclass's."""
        raise NotImplementedError
