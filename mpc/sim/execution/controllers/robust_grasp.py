"""Simulation stage: UJI's robust grasp (Fig. 4): alignment, sliding grasp, force adaptation."""

from __future__ import annotations

import numpy as np

from mpc.asm.defaults import DEFAULT_FRICTION
from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import Ramp, to_tool, tool_twist
from mpc.sim.robot.kinematics import quat_multiply, quat_to_matrix, rotation_error

ARRIVED = 0.002   # m: a repositioning waypoint counts as reached this close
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
# rad: a re-grasp after a grasp whose pads did not squeeze across the hand turns the hand this
# far about the approach, so that the fingers close across the object's other horizontal
# extent (a box's faces are a quarter turn apart). The BH8-282's fingertips reach a support
# curled by the angle their closing width asks (about 40 deg at 6 cm): the narrower a flat
# object is across the closing axis, the higher the pads' ends rise over its top.
REGRASP_TURN = 0.5 * np.pi
# rad: the hand's orientation counts as reached this close (0.03 rad tilts a fingertip 0.12 m
# from the wrist by 3.6 mm, within the 1 cm SUPPORT_CLEARANCE)
TURNED = 0.03


def _within(v: np.ndarray, reach: float) -> np.ndarray:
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
    return _within(r, reach)


def towards_contacts(points: list[np.ndarray | None], touching: list[bool], reach: float,
                     closing: np.ndarray | None = None) -> np.ndarray:
    """The finger-lost shift (tool x, y) towards the touching pads, along both hand axes, kept
    within `reach`; zero when no pad touches. Along the closing axis (`closing`, a tool-frame
    unit x, y; None: no axis is halved) the fingers opposite closed to the axis without
    touching, so the object lies between the axis and the touching pads: half their mean
    offset centres it (the full offset would put the far fingers beyond it). Across the closing
    axis no finger swept: the whole offset."""
    chosen = [p for p, t in zip(points, touching, strict=True) if t and p is not None]
    if not chosen:
        return np.zeros(2)
    mean = np.mean(chosen, axis=0)
    if closing is not None:
        mean = mean - 0.5 * float(mean @ closing) * closing
    return _within(mean, reach)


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


@register("robust_grasp")
class RobustGrasp(Controller):
    """Fig. 4. Phases: preshape (opened to `pregrasp_size`), align (Eq. 1: an off-centre contact,
    located from the wrist torque, makes the hand back off and move over it), slide (Eq. 2,
    fingers closing), adapt (force adaptation; stable only when every side of an opposition
    feels `hold_fraction` of `grip_force`, Hand.holds). A lost finger opens the hand, backs off
    and shifts it towards the detected contacts; a hand that closed on nothing after a contact reopens and
    moves over the last contact the wrist sensor located. Sensors only: wrist F/T (tool axes,
    external wrench about the sensor), pads, joint encoders (the pads' positions)."""

    def start(self, ctx: Context) -> None:
        robot = ctx.robot
        self.hold_quat = robot.tool_pose()[1].copy()
        self.ramp = Ramp(float(self.p("accel")), self.control_dt)
        self.preshape, self.grasp = robot.hand.grasp_shapes(str(self.p("hand_shape")))
        self.retries = 0
        self.corrections = 0
        self.last_contact: np.ndarray | None = None   # task frame, located by the wrist sensor
        self.support_z: float | None = None   # task z of the support the fingertips met
        self.support_contact: np.ndarray | None = None   # task frame, the support's contact
        self.pad_felt = False                 # a pad felt the object during this close
        self.levelled = False                 # the hand turned onto the support once
        self.corrected: tuple[np.ndarray, np.ndarray] | None = None  # last Eq. 1 (r, shift)
        self.targets: list[np.ndarray] = []
        self.reopen = False
        self.close_origin = robot.tool_pose()[0].copy()
        # the tool point's distance beyond the wrist sensor along the approach (the hand's
        # geometry: the sensor joint's child link is the hand)
        sensor = robot.link_pose(robot.wrist_ft.joint)[0] if robot.wrist_ft else robot.tool_pose()[0]
        self.lever = float(-to_tool(robot, sensor)[2])
        self._enter(ctx, "preshape")
        self._open(ctx)
        size = self.p("pregrasp_size")
        self.note(ctx, f"preshape {self.preshape}"
                       f"{'' if size is None else f' opened to {float(size):.3f} m'}, "
                       f"grasp {self.grasp}")

    def _open(self, ctx: Context) -> None:
        size = self.p("pregrasp_size")
        ctx.robot.hand.command_preshape(self.preshape, None if size is None else float(size))

    def _enter(self, ctx: Context, phase: str) -> None:
        self.phase = phase
        self.phase_start = ctx.time
        self.phase_origin = ctx.robot.tool_pose()[0].copy()
        self.debounce = 0.0

    def _move(self, ctx: Context, v_tool: np.ndarray) -> None:
        tool_twist(ctx.robot, self.ramp(v_tool), self.hold_quat)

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
        """Eq. 1: forward until contact. The contact point follows from the wrist torque,
        tau = r x F with F ~ (0, 0, Fz) during a slow approach: r_x = -Ty / Fz, r_y = Tx / Fz.
        It is off-centre when |r| > torque_threshold / fz_threshold (the torque compared at the
        contact-detection force, so a centred hand pressing harder does not read off-centre);
        then the hand backs off along the approach and moves sideways by r before approaching
        again, instead of pushing the object over while it corrects."""
        robot = ctx.robot
        w = robot.wrist_wrench()
        fz, fz_t = float(w[2]), float(self.p("fz_threshold"))
        touch = fz <= -fz_t or any(robot.hand.finger_contacts(float(self.p("contact_force"))))
        if self._advance(ctx) > float(self.p("max_approach")):
            return self.finish(ctx, Status.FAILURE, "align: no contact within max_approach")
        if not touch:
            self.debounce = 0.0
            self._move(ctx, np.array([0.0, 0.0, float(self.p("vz"))]))
            return Status.RUNNING
        r = self._contact_point(ctx, w)
        torque = float(np.linalg.norm(r)) * fz_t   # |r x F| at the detection force
        if torque > float(self.p("torque_threshold")):
            if self._on_support(ctx, r) or self._moved_with_hand(r):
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
        self._move(ctx, np.zeros(3))
        self.debounce += self.control_dt
        if self.debounce >= 0.05:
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
        tolerance = float(self.p("torque_threshold")) / float(self.p("fz_threshold"))
        robot = ctx.robot
        tips = [t for t in robot.hand.fingertips() if t is not None]
        xy = [to_tool(robot, t)[:2] for t in tips]
        k = int(np.argmin([float(np.linalg.norm(p - r)) for p in xy])) if xy else 0
        alone = len(xy) >= 2 and float(np.linalg.norm(xy[k] - r)) <= tolerance
        if self.levelled or float(np.linalg.norm(r)) <= tolerance or not alone:
            # (several fingertips on the support read at their force-weighted centroid,
            # away from every one of them: the hand already rests on it)
            self.note(ctx, "align: closing (Eq. 2)")
            self._start_close(ctx)
            return
        self.levelled = True
        rot = quat_to_matrix(robot.tool_pose()[1])
        self.pivot = np.asarray(tips[k], float)
        u = np.asarray(r, float) / float(np.linalg.norm(r))
        # about z x u the fingertips opposite the contact move forward (tool +z)
        self.level_axis = rot @ np.array([-u[1], u[0], 0.0])
        span = max(float(np.linalg.norm(p - xy[k])) for p in xy)
        # the farthest fingertip moves at the approach speed vz
        self.level_rate = float(self.p("vz")) / max(span, tolerance)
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
        tolerance = float(self.p("torque_threshold")) / thr
        turned = float(np.linalg.norm(rotation_error(self.level_quat, robot.tool_pose()[1])))
        centred = fz <= -thr and float(np.linalg.norm(self._contact_point(ctx, w))) <= tolerance
        if centred or fz <= -2.0 * thr or turned >= LEVEL_MAX:
            self.hold_quat = robot.tool_pose()[1].copy()
            self.note(ctx, f"align: turned {np.degrees(turned):.1f} deg about the fingertip, "
                           f"contact {self._level_end(centred, fz)}, Fz={fz:+.2f} N; "
                           "closing (Eq. 2)")
            self._move(ctx, np.zeros(3))
            self._start_close(ctx)
            return Status.RUNNING
        vz = float(self.p("vz"))
        along = vz if fz > -0.5 * thr else 0.0
        pos, quat = robot.tool_pose()
        rot = quat_to_matrix(quat)
        omega = self.level_rate * self.level_axis
        step = float(self.p("accel")) * self.control_dt / max(float(self.p("vz")), 1e-6)
        self.spin = self.spin + np.clip(omega - self.spin, -step * self.level_rate,
                                        step * self.level_rate)
        v_task = np.cross(self.spin, pos - self.pivot)
        v_tool = self.ramp(rot.T @ v_task + np.array([0.0, 0.0, along]))
        robot.set_tool_velocity(rot @ v_tool, self.spin)
        return Status.RUNNING

    def _moved_with_hand(self, r: np.ndarray) -> bool:
        """Whether the contact after an Eq. 1 correction moved with the hand: a point of the
        object stays where it was, so it reads `shift` nearer the axis (r_before - shift); a
        fingertip meeting a plane (the support) reads where it read before, wherever the hand
        is. Nearer the old reading than the expected one: the support."""
        if self.corrected is None:
            return False
        before, shift = self.corrected
        r = np.asarray(r, float)
        return float(np.linalg.norm(r - before)) < float(np.linalg.norm(r - (before - shift)))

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
        tolerance = float(self.p("torque_threshold")) / float(self.p("fz_threshold"))
        return hull_distance(np.asarray(r, float), low) <= tolerance

    def _remember_support(self, ctx: Context, r: np.ndarray) -> None:
        """The support's height (task z): the lowest fingertip's, the one resting on it; and
        where the wrist located it (`r`, tool x, y), for a close that then finds nothing."""
        self.support_contact = self._to_task(ctx, r)
        tips = [tip for tip in ctx.robot.hand.fingertips() if tip is not None]
        if tips and self.support_z is None:
            self.support_z = min(float(tip[2]) for tip in tips)

    def _contact_point(self, ctx: Context, w: np.ndarray) -> np.ndarray:
        """The contact from the wrist wrench, within the hand's reach: the fingertips' farthest
        distance from the axis (encoders). Half the pregrasp opening is no bound: F1 and F2
        sit 25 mm off the opposition axis and their links' ends reach beyond the pad faces,
        so a contact there read 75 % of its distance off the axis."""
        tips = [to_tool(ctx.robot, tip)[:2] for tip in ctx.robot.hand.fingertips()
                if tip is not None]
        reach = max((float(np.linalg.norm(t)) for t in tips),
                    default=0.5 * float(self.p("pregrasp_size") or 0.2))
        return contact_point(w, self.lever, float(self.p("fz_threshold")), reach)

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
        self.corrected = (np.asarray(r, float).copy(), shift)
        self.note(ctx, f"align: Tx={w[3]:+.3f}, Ty={w[4]:+.3f} N m at Fz={fz:+.2f} N: contact at "
                       f"x={r[0]:+.3f}, y={r[1]:+.3f} m, off-centre; backing off, moving "
                       f"{'+' if r[0] > 0 else '-'}x {shift[0]:+.3f}, y {shift[1]:+.3f} m")
        self._reposition(ctx, shift)
        return Status.RUNNING

    def _reposition(self, ctx: Context, shift: np.ndarray, reopen: bool = False,
                    turn: float = 0.0) -> None:
        """Back off `retreat` along the approach, then move `shift` (tool x, y) sideways. After
        a close (`reopen`) the back-off also undoes the Eq. 2 advance since the close began, and
        the fingers reopen only then: they swing out beyond the palm as they open. `turn`
        (rad) turns the hand about the approach (tool z) once backed off and reopened."""
        back = -float(self.p("retreat"))
        if reopen:
            back -= max(float(to_tool(ctx.robot, self.close_origin)[2]) * -1.0, 0.0)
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
        moved = to_tool(robot, self.phase_origin) * -1.0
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
                self._move(ctx, np.zeros(3))
                robot.tare()
                self._enter(ctx, "align")
                return Status.RUNNING
            err = self.targets[0] - moved
        speed = max(float(self.p("vx")), float(self.p("vz")))
        v = 4.0 * err
        n = float(np.linalg.norm(v))
        self._move(ctx, v if n <= speed else v * (speed / n))
        return Status.RUNNING

    @staticmethod
    def _grip_friction(ctx: Context) -> float:
        """The pads' friction coefficient on the object: the hand's `pad_friction` times the
        object's (DEFAULT_FRICTION, what the world and the lowering assume when the ASM gives
        none; pybullet multiplies the two). Friction on both sides of the grip, 2 x this x the
        squeeze, must hold what the pads push out of the hand."""
        return float(ctx.robot.hand.description.get("pad_friction", 1.0)) * DEFAULT_FRICTION

    def _turned(self, ctx: Context) -> bool:
        """Whether the hand's orientation is within TURNED of the one it holds."""
        error = rotation_error(self.hold_quat, ctx.robot.tool_pose()[1])
        return float(np.linalg.norm(error)) <= TURNED

    def _start_close(self, ctx: Context) -> None:
        self._enter(ctx, "slide")
        self.close_origin = self.phase_origin
        self.pad_felt = False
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
        self._locate_while_closing(ctx, fz)
        if not self.fingers_stopped(ctx, self.phase_start):
            return Status.RUNNING if not self.close_timed_out(ctx, self.phase_start) else \
                self.finish(ctx, Status.FAILURE, "slide: the fingers never stopped")
        return self._evaluate_close(ctx)

    def _locate_while_closing(self, ctx: Context, fz: float) -> None:
        """Remember where the closing fingers met something other than the support, for a
        hand that closes on nothing: a pad feeling at least half the contact force (the
        touching level) too lightly to stop its finger (Sec. 4.1.1: "the contact can also be
        detected using tactile sensors"), or a wrist contact at the detection force that lies
        off the axis and not among the fingertips on the support."""
        hand = ctx.robot.hand
        touching = hand.finger_contacts(0.5 * float(self.p("contact_force")))
        pads = [ctx.robot.link_pose(link)[0] for link, t in zip(hand.pad_links, touching,
                                                                 strict=True)
                if t and link is not None]
        if pads:
            self.last_contact = np.mean(pads, axis=0)
            self.pad_felt = True
            return
        if fz > -float(self.p("fz_threshold")) or self.support_contact is not None:
            return   # fingertips resting on the support: the wrist's contact is the support's
        r = self._contact_point(ctx, ctx.robot.wrist_wrench())
        tolerance = float(self.p("torque_threshold")) / float(self.p("fz_threshold"))
        if float(np.linalg.norm(r)) > tolerance and not self._on_support(ctx, r):
            self.last_contact = self._to_task(ctx, r)

    def _evaluate_close(self, ctx: Context) -> Status:
        hand = ctx.robot.hand
        touching = hand.finger_contacts(0.5 * float(self.p("contact_force")))
        names = [n for n, t in zip(hand.finger_names, touching, strict=True) if t]
        if not any(touching):
            self._locate_blocked(ctx)
            return self._closed_on_nothing(ctx)
        if hand.opposed(touching):
            self.note(ctx, f"slide: fingers stopped, contacts {names}; force adaptation")
            hand.set_force(float(self.p("grip_force")))
            self.raised = False
            self._enter(ctx, "adapt")
            return Status.RUNNING
        return self._finger_lost(ctx, f"only {names} touch", touching)

    def _locate_blocked(self, ctx: Context) -> None:
        """Fingers that stopped short of their grasp shape while no pad felt anything touch
        something with an unsensed part of the link (the joint encoders are sensors too);
        unless its fingertip rests on the support (at the support's height, within
        SUPPORT_CLEARANCE) or reached the axis (its offset along the closing axis within the
        centred tolerance: an empty finger stops there against the palm and the other
        fingers, short of its grasp shape), that is the object: the last contact
        is their fingertips' mean. A contact a pad felt during the close comes first."""
        if self.pad_felt:
            return
        hand = ctx.robot.hand
        floor = -np.inf if self.support_z is None else self.support_z + SUPPORT_CLEARANCE
        tolerance = float(self.p("torque_threshold")) / float(self.p("fz_threshold"))
        closing = self._closing_axis(ctx)
        tips = [tip for tip, b in zip(hand.fingertips(), hand.blocked(), strict=True)
                if b and tip is not None and float(tip[2]) > floor
                and (closing is None or abs(float(to_tool(ctx.robot, tip)[:2] @ closing))
                     > tolerance)]
        if tips:
            self.last_contact = np.mean(tips, axis=0)

    def _closed_on_nothing(self, ctx: Context) -> Status:
        """Reopen and move over the last contact the wrist sensor located, unless it is already
        under the hand (within the centred tolerance) or no retries are left."""
        tolerance = float(self.p("torque_threshold")) / float(self.p("fz_threshold"))
        offset = None if self.last_contact is None else to_tool(ctx.robot, self.last_contact)[:2]
        if offset is None and self.support_contact is not None:
            # nothing but the contact taken for the support: it may have been the object
            # (a fingertip on it below the estimate's centre, which is off by the approach's
            # error); move half-way over it, as Eq. 1's correction, and forget its height
            offset = CORRECTION_GAIN * to_tool(ctx.robot, self.support_contact)[:2]
            self.support_z = self.support_contact = None
        if offset is None or float(np.linalg.norm(offset)) <= tolerance \
                or self.retries >= int(self.p("max_retries")):
            return self.finish(ctx, Status.FAILURE, "slide: the fingers closed on nothing")
        self.retries += 1
        self.note(ctx, f"slide: the fingers closed on nothing; reopen, move over the last "
                       f"contact at x={offset[0]:+.3f}, y={offset[1]:+.3f} m "
                       f"(retry {self.retries})")
        self._reposition(ctx, offset, reopen=True)
        return Status.RUNNING

    def _contact_xy(self, ctx: Context, touching: list[bool]) -> np.ndarray:
        """Tool (x, y) of each pad (encoders and the hand's kinematics), None without a pad."""
        robot = ctx.robot
        points = [None if link is None else to_tool(robot, robot.link_pose(link)[0])[:2]
                  for link in robot.hand.pad_links]
        reach = 0.5 * float(self.p("pregrasp_size") or 0.2)
        return towards_contacts(points, touching, reach, self._closing_axis(ctx))

    @staticmethod
    def _closing_axis(ctx: Context) -> np.ndarray | None:
        """The hand's closing axis (`hand.closing_axis`) as a tool-frame unit (x, y), or None."""
        axis = ctx.robot.hand.description.get("closing_axis")
        if axis is None or float(np.linalg.norm(np.asarray(axis, float)[:2])) == 0:
            return None
        return np.asarray(axis, float)[:2] / float(np.linalg.norm(np.asarray(axis, float)[:2]))

    def _finger_lost(self, ctx: Context, why: str, touching: list[bool]) -> Status:
        """Open, back off and shift along both hand axes towards the detected contacts."""
        if self.retries >= int(self.p("max_retries")):
            return self.finish(ctx, Status.FAILURE, f"finger lost ({why}), no retries left")
        shift = self._contact_xy(ctx, touching)
        self.retries += 1
        self.note(ctx, f"finger lost ({why}): open, back off, shift x {shift[0]:+.3f}, "
                       f"y {shift[1]:+.3f} m (retry {self.retries})")
        self._reposition(ctx, shift, reopen=True)
        return Status.RUNNING

    def _adapt(self, ctx: Context) -> Status:
        """Force adaptation (Sec. 4.1.3, "the force of the fingers is increased"): squeeze with
        grip_force for settle_time; stable when every side of an opposition feels at least
        hold_fraction of grip_force (Hand.holds) and the pads do not push the object out of
        the hand (along the approach) harder than friction holds it (`_pushes_out`). A side
        that feels less while its fingers touch may press partly with an unsensed part (a
        link's end beside the pad): the squeeze rises once to the hand's max_force, and the
        grasp is checked again after another settle_time; still under, the finger is lost.
        Pads that push the object out rest on its top (a flat object pinched under them by
        the links' ends, which squeeze it out in the lift): a re-grasp (`_not_across`)."""
        self._move(ctx, np.zeros(3))
        if ctx.time - self.phase_start < float(self.p("settle_time")):
            return Status.RUNNING
        holds, level, shown = self.grip_holds(ctx)
        hand = ctx.robot.hand
        pushes_out = self._pushes_out(ctx)
        if holds and pushes_out is None:
            across = max(hand.squeezes(), default=0.0)
            return self.finish(ctx, Status.SUCCESS, f"grasp stable, pad forces {shown} N, "
                                                    f"squeezing {across:.1f} N across the hand")
        if holds:
            return self._not_across(ctx, f"pads {shown} N {pushes_out}")
        touching = hand.finger_contacts(0.5 * float(self.p("contact_force")))
        if not self.raised and hand.opposed(touching):
            self.raised = True
            self.note(ctx, f"force adaptation: a side of the grip under {level:.1f} N, pads "
                           f"{shown} N; squeezing with {hand.max_force:.1f} N")
            hand.set_force(hand.max_force)
            self.phase_start = ctx.time
            return Status.RUNNING
        return self._finger_lost(ctx, f"a side of the grip under {level:.1f} N in force "
                                      f"adaptation, pads {shown} N", touching)

    def _pushes_out(self, ctx: Context) -> str | None:
        """Why the pads push the object out of the hand, or None. Their force vectors (tool
        frame) summed along the approach (tool +z, the force on a pad being the object's push
        back) against the friction that holds the object: on both sides of the grip, the
        weaker side's pad force times the pads' friction on the object (`_grip_friction`).
        Pads curled over a flat object's top push it out of the fingertips in the lift (a
        grasp whose pads felt [11.1, 8.0, 6.9] N pushed 15.8 N out, where friction held 13.3
        N, and lost the plate at the top of the lift)."""
        hand = ctx.robot.hand
        out = max(-float(np.sum(hand.pad_vectors(), axis=0)[2]), 0.0)
        by_name = dict(zip(hand.finger_names, hand.pad_forces().tolist(), strict=True))
        weakest = max((min(o.side_forces(by_name, hand.spread_angle()))
                       for o in hand.opposition), default=0.0)
        friction = 2.0 * self._grip_friction(ctx) * weakest
        if out <= friction:
            return None
        across = max(hand.squeezes(), default=0.0)
        return (f"push {out:.1f} N out of the hand, friction holds {friction:.1f} N "
                f"({across:.1f} N across the hand): they press the object's top")

    def _not_across(self, ctx: Context, why: str) -> Status:
        """The pads press but do not squeeze the object across the hand: reopen, back off,
        turn the hand REGRASP_TURN about the approach and close again with `regrasp_shape` (the
        pinch: the distal links keep the preshape's angle, so the pads stay facing each other
        over the close instead of curling over a flat object's top); no retry left, or no
        `regrasp_shape`: the grasp fails."""
        shape = self.p("regrasp_shape")
        if shape is None or self.retries >= int(self.p("max_retries")):
            return self.finish(ctx, Status.FAILURE, f"grasp not stable: {why}")
        self.retries += 1
        self.grasp = ctx.robot.hand.resolve_shape(str(shape))
        self.note(ctx, f"grasp not stable: {why}; reopen, back off, turn "
                       f"{np.degrees(REGRASP_TURN):.0f} deg about the approach, close again "
                       f"with {self.grasp} (retry {self.retries})")
        self._reposition(ctx, np.zeros(2), reopen=True, turn=REGRASP_TURN)
        return Status.RUNNING
