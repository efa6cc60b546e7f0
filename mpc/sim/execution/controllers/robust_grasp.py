"""Simulation stage: UJI's robust grasp (Fig. 4): the sliding grasp (Eq. 2), force adaptation and
the stability judgement, after RobustApproach's alignment; a lost finger's or an empty close's retry."""

from __future__ import annotations

import numpy as np

from mpc.asm.defaults import DEFAULT_FRICTION
from mpc.sim.execution.controllers.base import Context, Status, register
from mpc.sim.execution.controllers.motion import Ramp, to_tool
from mpc.sim.execution.controllers.robust_approach import (
    ARRIVED,
    CORRECTION_GAIN,
    SUPPORT_CLEARANCE,
    RobustApproach,
    within_reach,
)
from mpc.sim.robot.kinematics import quat_to_matrix

# rad: a re-grasp after a grasp whose pads did not squeeze across the hand turns the hand this
# far about the approach, so that the fingers close across the object's other horizontal
# extent (a box's faces are a quarter turn apart). The BH8-282's fingertips reach a support
# curled by the angle their closing width asks (about 40 deg at 6 cm): the narrower a flat
# object is across the closing axis, the higher the pads' ends rise over its top.
REGRASP_TURN = 0.5 * np.pi
# rad: the search after a close on nothing (`_search_across`) turns the hand this far about the
# approach: the closing axis then lies along the direction the first close did not sweep
SEARCH_TURN = 0.5 * np.pi
# m a side: the pregrasp size adds this margin to the object's estimated width (a finger's
# width; mpc.lower.params.PREGRASP_MARGIN, tests/sim/test_grasp_modes.py checks), so half the
# estimated width is half the pregrasp size less it (`beyond_pads`)
PREGRASP_MARGIN = 0.02
# m: a grasp the pads judge stable is lifted this far straight up (task z) and judged again
# off the support (`_test_lift`). It must clear what the support's push compressed: the pads'
# and fingertips' compliant contact (1000 N/m) at up to 3 x the 2 N closing force is 6 mm;
# 1.5 cm is 2.5 times that, and at the ramp's 1 m/s^2 it takes 2 sqrt(d / a) = 0.25 s.
TEST_LIFT = 0.015
# s: the test lift's wait, once the hand stands still, before the wrist and the pads are read.
# The JR3's 15 Hz filter settles to 1 % in 5 time constants (5 / (2 pi 15) = 53 ms); the object
# on the pads' compliant contact (1000 N/m, 20 N s/m a contact, a 0.1 kg object: 100 rad/s,
# damping ratio 1) settles within 5 / 100 rad/s = 50 ms: 0.1 s covers both.
LIFT_SETTLE = 0.1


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
    return within_reach(mean, reach)


def beyond_pads(points: list[np.ndarray | None], forces: list[np.ndarray],
                half: float) -> list[np.ndarray | None]:
    """Beyond the paper: where the object's centre lies from each pad (tool x, y): the pad's
    point moved `half` (m, half the object's estimated width) against the force on the pad
    in the palm plane (the object pushes the pad away from itself), the pad's point where that
    force lies along the approach (a pad on the object's top). A pad met on its face by an
    object between the fingers points back towards the axis; a finger that met an object
    lying beyond it across the closing axis (outside the pads' span, F1 and F2 25 mm off the
    axis) is pushed back towards the axis, and the object's centre lies that far beyond it
    (the pad's own point left the box 3.6 cm short of the axis: tests/sim/test_grasp_modes.py)."""
    out: list[np.ndarray | None] = []
    for p, f in zip(points, forces, strict=True):
        fxy = np.asarray(f, float)[:2]
        n = float(np.linalg.norm(fxy))
        out.append(p if p is None or n <= 0.5 * float(np.linalg.norm(f)) else
                   p - half * fxy / n)
    return out


@register("robust_grasp")
class RobustGrasp(RobustApproach):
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
        self.searched = False                 # the search across the closing axis ran once
        # the last Eq. 1 correction: (r, shift, the touching fingertip's task z)
        self.corrected: tuple[np.ndarray, np.ndarray, float | None] | None = None
        self.targets: list[np.ndarray] = []
        self.reopen = False
        self.cleared = False                  # the last back-off reached the pre-grasp height
        self.close_origin = robot.tool_pose()[0].copy()
        self.approach_start = robot.tool_pose()[0].copy()   # the pre-grasp pose (`_reposition`)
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

    @staticmethod
    def _grip_friction(ctx: Context) -> float:
        """The pads' friction coefficient on the object: the hand's `pad_friction` times the
        object's (DEFAULT_FRICTION, what the world and the lowering assume when the ASM gives
        none; pybullet multiplies the two). Friction on both sides of the grip, 2 x this x the
        squeeze, must hold what the pads push out of the hand."""
        return float(ctx.robot.hand.description.get("pad_friction", 1.0)) * DEFAULT_FRICTION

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
        thr, vz = float(self.p("fz_threshold")), float(self.p("slide_vz"))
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
        robot = ctx.robot
        hand = robot.hand
        felt = self._felt_off_support(ctx)
        if any(felt):
            # a pad felt the object's surface; its centre lies half its estimated width
            # beyond, against the force in the palm plane (`beyond_pads`, as the finger-lost
            # shift reads it): moving the axis over the pad's own point left the object beside
            # the fingers again (a teddy and a thin blob under the +-5 cm error each moved
            # twice over F1's pad, 2.5 cm off the closing axis, and closed on nothing twice)
            points = [None if link is None or not f else to_tool(robot, robot.link_pose(link)[0])[:2]
                      for link, f in zip(hand.pad_links, felt, strict=True)]
            centres = [c for c in beyond_pads(points, hand.pad_vectors(), self._half_width())
                       if c is not None]
            if centres:
                self.last_contact = self._to_task(ctx, np.mean(centres, axis=0))
                self.pad_felt = True
                return
        if fz > -float(self.p("fz_threshold")) or self.support_contact is not None:
            return   # fingertips resting on the support: the wrist's contact is the support's
        r = self._contact_point(ctx, ctx.robot.wrist_wrench())
        tolerance = self._centred()
        if float(np.linalg.norm(r)) > tolerance and not self._on_support(ctx, r):
            self.last_contact = self._to_task(ctx, r)

    def _felt_off_support(self, ctx: Context) -> list[bool]:
        """Per finger: its pad feels the touching level (half the contact force) from something
        other than the support. The pads wrap the fingertips' ends, which Eq. 2's sliding keeps
        on the support: the support pushes them along the approach (tool z), an object beside
        the fingers across it (the part of the force normal to tool z, as the firmware's stop,
        ThreeFingerHand.stop_forces). A pad pushed along the approach counts only when its
        fingertip is more than SUPPORT_CLEARANCE above the support's height (an object's top).
        On an empty table the fingertips' ends on it had been taken for an object to move over,
        and the grasp retried over the table until its retries ran out."""
        hand = ctx.robot.hand
        level = 0.5 * float(self.p("contact_force"))
        floor = np.inf if self.support_z is None else self.support_z + SUPPORT_CLEARANCE
        vectors = hand.pad_vectors()
        felt = [float(np.hypot(v[0], v[1])) >= level for v in vectors]
        pressed = [not f and float(np.linalg.norm(v)) >= level for f, v in zip(felt, vectors,
                                                                                strict=True)]
        if any(pressed) and floor < np.inf:   # the fingertips' heights only when they matter
            tips = hand.fingertips()
            felt = [f or (p and tip is not None and float(tip[2]) > floor)
                    for f, p, tip in zip(felt, pressed, tips, strict=True)]
        return felt

    def _evaluate_close(self, ctx: Context) -> Status:
        """A finger touches when its pad feels the touching level (half the contact force) or
        the firmware stopped it on its pad's contact and it squeezes there (Hand.gripping): its
        pad felt the stop force, and a pad that reads less since presses partly with its link
        beside it (the teddy: F2 stopped at contact, then read 0.48 N) and is not lost."""
        hand = ctx.robot.hand
        touching = self._touching(ctx)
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
        tolerance = self._centred()
        closing = self._closing_axis(ctx)
        tips = [tip for tip, b in zip(hand.fingertips(), hand.blocked(), strict=True)
                if b and tip is not None and float(tip[2]) > floor
                and (closing is None or abs(float(to_tool(ctx.robot, tip)[:2] @ closing))
                     > tolerance)]
        if tips:
            self.last_contact = np.mean(tips, axis=0)

    def _closed_on_nothing(self, ctx: Context) -> Status:
        """Reopen and move over the last contact the wrist sensor located, unless it is already
        under the hand (within the centred tolerance) or no retries are left. With no contact
        located off the axis, search: the close swept the strip between the fingers along the
        closing axis and found nothing there, so the object lies across that axis, beyond the
        fingers' width (`_search_across`)."""
        if self.retries >= int(self.p("max_retries")):
            return self.finish(ctx, Status.FAILURE, "slide: the fingers closed on nothing")
        tolerance = self._centred()
        offset = None if self.last_contact is None else to_tool(ctx.robot, self.last_contact)[:2]
        located = offset is not None and float(np.linalg.norm(offset)) > tolerance
        if not located and not self.searched:
            return self._search_across(ctx)
        if not located and self.support_contact is not None:
            # nothing but the contact taken for the support: it may have been the object
            # (a fingertip on it below the estimate's centre, which is off by the approach's
            # error); move half-way over it, as Eq. 1's correction, and forget its height
            offset = CORRECTION_GAIN * to_tool(ctx.robot, self.support_contact)[:2]
            self.support_z = self.support_contact = None
            located = float(np.linalg.norm(offset)) > tolerance
        if not located or offset is None:
            return self.finish(ctx, Status.FAILURE, "slide: the fingers closed on nothing")
        self.retries += 1
        self.last_contact = None          # used: the next close locates its own
        self.note(ctx, f"slide: the fingers closed on nothing; back off to the pre-grasp "
                       f"height, reopen, move over the last contact at x={offset[0]:+.3f}, "
                       f"y={offset[1]:+.3f} m (retry {self.retries})")
        self._reposition(ctx, offset, reopen=True, clear=True)
        return Status.RUNNING

    def _search_across(self, ctx: Context) -> Status:
        """Beyond the paper: a close that met nothing, with no contact located off the axis,
        swept the strip between the fingers (the pads' width across the closing axis, about
        +-2.5 cm, F1 and F2 25 mm off it) over the whole opening along it: the object lies
        across the closing axis, outside that strip, on a side no sensor saw. Reopen, back
        off, turn the hand SEARCH_TURN about the approach and close again where it was: the
        fingers now sweep the perpendicular strip, as long as the opening (half of it, 4-9 cm,
        on each side: an error up to the hand's footprint across the axis), both sides at
        once, so no side need be guessed. Once per grasp; it counts against max_retries."""
        self.searched = True
        self.retries += 1
        self.note(ctx, f"slide: the fingers closed on nothing and no contact was located off "
                       f"the axis; back off to the pre-grasp height, reopen, turn "
                       f"{np.degrees(SEARCH_TURN):.0f} deg "
                       f"about the approach and close across the first close's strip "
                       f"(retry {self.retries})")
        self._reposition(ctx, np.zeros(2), reopen=True, turn=SEARCH_TURN, clear=True)
        return Status.RUNNING

    def _touching(self, ctx: Context) -> list[bool]:
        """Per finger: its pad feels half the contact force, or it grips (Hand.gripping).
        (Tried and dropped: a pad feeling under half the contact force across the hand with
        its fingertip at the support's height taken for the support: a thin blob's side
        pressed by F1 at the table's height read so, and the hand searched 8 s longer instead
        of shifting to it; the nominal trial that motivated it lifts without it.)"""
        hand = ctx.robot.hand
        # A gripping finger counts while its pad still feels something (above the tactile
        # sensor's threshold, under which a pad reads 0 N): a finger the firmware stopped on a
        # brief contact whose pad then reads nothing lost that contact (the object slid off
        # the pad, or was pushed away); the teddy's 0.48 N still counts. A finger pressing with
        # its link alone would never pass the stability rule, which reads the pads
        # (grip_holds). Counting it sent the finger-lost shift 2.5 cm towards a pad that felt
        # nothing while the fingers had closed to the axis (`_closed_on_nothing` applies).
        felt = hand.pad_forces() > 0.0
        touching = [t or (g and bool(f)) for t, g, f in zip(
            hand.finger_contacts(0.5 * float(self.p("contact_force"))), hand.gripping(), felt,
            strict=True)]
        pressed = self._support_pressed(ctx)
        return [t and not s for t, s in zip(touching, pressed, strict=True)]

    def _support_pressed(self, ctx: Context) -> list[bool]:
        """Per finger: what its pad feels is the support pressing the fingertip's end, not the
        object. The pad reads the sum of its contacts' normal forces (TactilePads), so a
        horizontal surface under the fingertip pushes it along the surface's normal, task z:
        in the tool frame within the approach's tilt (15 deg under the campaign's error) of
        tool z, and a face beside the fingers (the object's side, vertical) within that tilt
        of the palm plane. The direction split is `beyond_pads`'s: the force's part in the
        palm plane at most half the whole (within 30 deg of the approach, twice that tilt).
        Of the horizontal surfaces, the support is the one at the support's height: the
        fingertip within SUPPORT_CLEARANCE of `support_z` (an object's top is higher: the
        1.5 cm plate's top read 1.3 cm above it). Unknown support height: none. (The dropped
        variant, see `_touching`, took a weak push across the hand for the support; a side
        pressed at the table's height reads in the palm plane and still touches here.) Such
        fingers touching read "only F2 touch" and shifted towards the table (campaign seed 0
        at +-5 cm: F2 at [0.34, 0.09, -1.56] N, 9 mm below the support's height, three
        retries alike)."""
        hand = ctx.robot.hand
        if self.support_z is None:
            return [False] * len(hand.finger_names)
        out = []
        for v, tip in zip(hand.pad_vectors(), hand.fingertips(), strict=True):
            n = float(np.linalg.norm(v))
            along = n > 0.0 and float(np.hypot(v[0], v[1])) <= 0.5 * n
            out.append(bool(along and tip is not None
                            and abs(float(tip[2]) - self.support_z) <= SUPPORT_CLEARANCE))
        return out

    def _contact_xy(self, ctx: Context, touching: list[bool]) -> np.ndarray:
        """The finger-lost shift (tool x, y) towards the object the touching pads felt
        (`towards_contacts`); each pad's point is where the object's centre lies from it
        (`beyond_pads`)."""
        robot = ctx.robot
        points = [None if link is None else to_tool(robot, robot.link_pose(link)[0])[:2]
                  for link in robot.hand.pad_links]
        size = self.p("pregrasp_size")
        points = beyond_pads(points, robot.hand.pad_vectors(), self._half_width())
        reach = 0.5 * float(size or 0.2)
        return towards_contacts(points, touching, reach, self._closing_axis(ctx))

    def _half_width(self) -> float:
        """m: half the object's estimated width, half the pregrasp size less the margin it
        adds (PREGRASP_MARGIN); 0 without a pregrasp size."""
        size = self.p("pregrasp_size")
        return 0.0 if size is None else max(0.5 * float(size) - PREGRASP_MARGIN, 0.0)

    @staticmethod
    def _closing_axis(ctx: Context) -> np.ndarray | None:
        """The hand's closing axis (`hand.closing_axis`) as a tool-frame unit (x, y), or None.
        A spread that turns the fingers into another opposition (`Hand.spread_opposition`: the
        BH8-282's two-finger pinch, F1 against F2 at spread 90 deg) closes along the line
        between that opposition's pads instead (encoders: the hand's forward kinematics)."""
        hand = ctx.robot.hand
        if hand.opposition and hand.spread_opposition() is not hand.opposition[0]:
            by_name = dict(zip(hand.finger_names, hand.pad_links, strict=True))
            sides = [[by_name[f] for f in side if by_name[f] is not None]
                     for side in hand.spread_opposition().sides[:2]]
            if all(sides):
                a, b = (np.mean([to_tool(ctx.robot, ctx.robot.link_pose(link)[0])[:2]
                                 for link in side], axis=0) for side in sides)
                n = float(np.linalg.norm(b - a))
                if n > 0:
                    return (b - a) / n
        axis = hand.description.get("closing_axis")
        if axis is None:
            return None
        xy = np.asarray(axis, float)[:2]
        n = float(np.linalg.norm(xy))
        return None if n == 0 else xy / n

    def _finger_lost(self, ctx: Context, why: str, touching: list[bool]) -> Status:
        """Open, back off and shift along both hand axes towards the detected contacts."""
        if self.retries >= int(self.p("max_retries")):
            return self.finish(ctx, Status.FAILURE, f"finger lost ({why}), no retries left")
        shift = self._contact_xy(ctx, touching)
        self.retries += 1
        self.note(ctx, f"finger lost ({why}): back off to the pre-grasp height, open, shift "
                       f"x {shift[0]:+.3f}, y {shift[1]:+.3f} m (retry {self.retries})")
        self._reposition(ctx, shift, reopen=True, clear=True)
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
            return self._start_test_lift(ctx)
        if holds:
            return self._not_across(ctx, f"pads {shown} N {pushes_out}")
        touching = self._touching(ctx)
        if not any(touching):
            # no pad feels the object any more (it slid out or was pushed away while the
            # grip rose): the hand holds nothing where it is, and the finger-lost shift
            # towards the touching pads is zero, a retry that repeats the same close (thin
            # boxes and a blob under the +-5 cm error, pads [0, 0, 0] N): as a close on
            # nothing, move over the contact this close located, or search across
            self._locate_blocked(ctx)
            return self._closed_on_nothing(ctx)
        if not self.raised and hand.opposed(touching) and self._raise_can_hold(ctx, level):
            self.raised = True
            self.note(ctx, f"force adaptation: a side of the grip under {level:.1f} N, pads "
                           f"{shown} N; squeezing with {hand.max_force:.1f} N")
            hand.set_force(hand.max_force)
            self.phase_start = ctx.time
            return Status.RUNNING
        return self._finger_lost(ctx, f"a side of the grip under {level:.1f} N in force "
                                      f"adaptation, pads {shown} N", touching)

    def _raise_can_hold(self, ctx: Context, level: float) -> bool:
        """Beyond the paper: whether raising the squeeze from grip_force to the hand's
        max_force can bring every side of an opposition to the hold `level`. A finger's pad
        force grows with its command (the same contact, a stiffer push), so a side reading F
        at grip_force reads about F x max_force / grip_force after the raise: a side under
        level x grip_force / max_force (5 x 10 / 20 = 2.5 N on the BH8-282) stays under the
        hold level however its finger presses. Such a side touches with an unsensed part of
        its link or not at all (pads [0, 0, 0] N): the raise only pushes harder where no pad
        feels it (a thin box under the +-5 cm error tipped from 27 to 77 deg in the 0.5 s
        squeezed at 20 N) and spends another settle_time; the finger is lost at once."""
        hand = ctx.robot.hand
        grip = float(self.p("grip_force"))
        if hand.max_force <= grip:
            return False
        return hand.holds(level * grip / hand.max_force)

    def _pushes_out(self, ctx: Context) -> str | None:
        """Why the pads push the object out of the hand, or None. Their force vectors (tool
        frame) summed along the approach (tool +z, the force on a pad being the object's push
        back) against the friction that holds the object: on both sides of the grip, the
        squeeze across the hand (Hand.squeezes: the weaker side's force vectors along the axis
        the sides oppose on) times the pads' friction on the object (`_grip_friction`). Only
        that part of a pad's force holds: a pad tilted by t from the axis pushes N sin t out
        and its friction along the approach reaches mu N cos t (Coulomb), so the whole normal
        force would count a pad pressing the object's top as holding it. Pads curled over a
        flat object's top push it out of the fingertips in the lift (pads [0.39, 6.65, 9.65]
        N squeezing 0.0 N across the hand read stable and lost the plate in the lift)."""
        hand = ctx.robot.hand
        out = max(-float(np.sum(hand.pad_vectors(), axis=0)[2]), 0.0)
        across = max(hand.squeezes(), default=0.0)
        friction = 2.0 * self._grip_friction(ctx) * across
        if out <= friction:
            return None
        return (f"push {out:.1f} N out of the hand, friction holds {friction:.1f} N "
                f"({across:.1f} N across the hand): they press the object's top")

    def _presses_edge(self, ctx: Context, tilt: dict[str, float], limit: float) -> str | None:
        """Why a pad presses the object's rim off the support, or None. A pad that presses (the
        touching level, half the contact force) with its normal force tilted by t out of the
        palm plane towards the palm pushes the object out of the hand at its own contact by
        N sin t, which only that pad's friction there, mu N cos t, holds (`_grip_friction`):
        with the grip's own margin (`hold_fraction`, the factor 2 `grip_holds` keeps on a
        side's force) a pad may tilt up to t_max = atan(hold_fraction x mu), 26 deg for
        mu 0.96. A curved surface tilts every pad of a side alike (the teddy: 12-39 deg on
        all three pads, held); a pad beyond t_max while another pad of its side (an
        `opposition` side, 5 cm from it across the closing axis) presses within t_max / 2,
        nearer the palm plane than the limit, reads a face parallel to the approach under that
        pad and the object's rim under this one: the pad's face, curled over the rim, pushes
        that end alone out and the object turns about the other pads (plates at a 35-55 deg
        yaw: F1 26-27 deg, F2 within 4 deg; they pitched 5-15 deg in the 15 cm lift and fell).
        The summed push-out rule (`_pushes_out`) misses one pad's push that the others'
        squeeze outweighs. `tilt` (`_pad_tilts`) and `limit` (`_tilt_limit`) are read once by
        the caller for this rule and `_slides_out`."""
        hand = ctx.robot.hand
        for side in (side for o in hand.opposition for side in o.sides):
            pressed = [f for f in side if f in tilt]
            rim = [f for f in pressed if tilt[f] > limit]
            face = [f for f in pressed if abs(tilt[f]) <= 0.5 * limit]
            if rim and face:
                return (f"{rim[0]}'s pad tilted {np.degrees(tilt[rim[0]]):.0f} deg out of the "
                        f"palm plane (friction holds {np.degrees(limit):.0f} deg), "
                        f"{face[0]}'s {np.degrees(tilt[face[0]]):.0f} deg: "
                        f"{rim[0]} presses the object's rim")
        return None

    def _tilt_limit(self, ctx: Context) -> float:
        """rad: t_max = atan(hold_fraction x mu), the tilt out of the palm plane up to which a
        pad's own friction holds its own push out of the hand with the grip's margin
        (`_presses_edge`)."""
        return float(np.arctan(float(self.p("hold_fraction")) * self._grip_friction(ctx)))

    def _pad_tilts(self, ctx: Context) -> dict[str, float]:
        """rad, per finger whose pad presses (the touching level, half the contact force):
        its normal force's tilt out of the palm plane towards the palm (tool -z: the pad
        pushes the object out of the hand; negative: into it)."""
        level = 0.5 * float(self.p("contact_force"))
        hand = ctx.robot.hand
        return {name: float(np.arctan2(-float(v[2]), float(np.hypot(v[0], v[1]))))
                for name, v in zip(hand.finger_names, hand.pad_vectors(), strict=True)
                if float(np.linalg.norm(v)) >= level}

    def _slides_out(self, ctx: Context, tilt: dict[str, float], limit: float) -> str | None:
        """Why the object slides out between the pads, or None: every pad that presses is
        tilted past t_max (`_tilt_limit`), so none holds its own push out of the hand with
        the grip's margin, and no flat pad beside them (`_presses_edge`) or less tilted one
        on a curved surface takes it up (the teddy held with one pad at 5-24 deg beside
        others at 32-38). The pads sit on a flat object's edges (a 1.5 cm plate: F1, F2,
        F3 at 39, 32, 37 deg, 4.7-7.5 N; the summed push, 9.8 N, passed the push-out rule
        against 11.4 N of friction, and the plate crept out of the fingertips in the 15 cm
        lift). Needs pads pressing on every side of an `opposition` group, and every pad of
        a side with several (F1 and F2, 5 cm apart across the closing axis) pressing: both
        tilted alike past t_max read a rim running under both, a flat object's edge. A
        single pad a side tilted so was a teddy's limb held in the lift (F2 27-28 deg, F3
        26-34 deg: two of ten at +-5 cm refused, campaign seed 0): that scope is a choice
        checked on the campaign, not a derivation. `tilt` and `limit` as `_presses_edge`."""
        hand = ctx.robot.hand
        edge = any(all(any(f in tilt for f in side) for side in o.sides)
                   and any(len(side) > 1 and all(f in tilt for f in side) for side in o.sides)
                   for o in hand.opposition)
        if not edge or min(tilt.values()) <= limit:
            return None
        shown = ", ".join(f"{f} {np.degrees(t):.0f}" for f, t in tilt.items())
        return (f"every pad tilted past {np.degrees(limit):.0f} deg out of the palm plane "
                f"({shown} deg): none holds its own push out of the hand")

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

    # -- the test lift -------------------------------------------------------------------------
    def _start_test_lift(self, ctx: Context) -> Status:
        """The grip holds by the pads at the support; whether it holds without it shows only
        off the support: the fingertips and the object press on it while the hand closes, and
        its reaction adds to the pads' forces (a plate pressed into the table under F2's and
        F3's pads read [0, 7.1, 5.3] N and [0, 3.1, 1.4] N once lifted, then slipped out).
        Lift the hand TEST_LIFT straight up (task z) and judge there (`_test_lift`)."""
        robot = ctx.robot
        self.lift_from = robot.tool_pose()[0].copy()
        self.lift_still: float | None = None
        self._enter(ctx, "test_lift")
        return Status.RUNNING

    def _test_lift(self, ctx: Context) -> Status:
        """Up TEST_LIFT at the fastest profile the ramp's `accel` allows (the speed that
        stops in the distance left, sqrt(2 a d): 0.25 s for 1.5 cm at 1 m/s^2), then still for
        LIFT_SETTLE and judged again by the pads alone: the stability rule and the push-out
        rule of `_adapt`. Either fails: the grip held by the support's push, so a re-grasp
        (`_not_across`). (The wrist F/T does not judge it: the model's joint reaction leaves
        out the finger motors' impulses, which carry a load held by friction on the pads; a
        0.1 kg object hanging in the hand read 0.29 N where the contact forces on the hand
        sum to 0.98 N.)"""
        robot = ctx.robot
        pos, quat = robot.tool_pose()
        rot = np.asarray(quat_to_matrix(quat))
        left = TEST_LIFT - float(pos[2] - self.lift_from[2])
        if self.lift_still is None and left > ARRIVED:
            speed = float(np.sqrt(2.0 * float(self.p("accel")) * left))
            self._move(ctx, rot.T @ np.array([0.0, 0.0, speed]))
            return Status.RUNNING
        self._move(ctx, np.zeros(3))
        if self.lift_still is None:
            self.lift_still = ctx.time
        if ctx.time - self.lift_still < LIFT_SETTLE:
            return Status.RUNNING
        holds, level, shown = self.grip_holds(ctx)
        lifted = f"test lift {TEST_LIFT * 100:.1f} cm"
        if not holds:
            return self._not_across(ctx, f"{lifted}: a side of the grip under {level:.1f} N off "
                                         f"the support, pads {shown} N")
        pushes_out = self._pushes_out(ctx)
        if pushes_out is not None:
            return self._not_across(ctx, f"{lifted}: pads {shown} N {pushes_out}")
        tilt, limit = self._pad_tilts(ctx), self._tilt_limit(ctx)   # read once for both rules
        edge = self._presses_edge(ctx, tilt, limit) or self._slides_out(ctx, tilt, limit)
        if edge is not None:
            return self._not_across(ctx, f"{lifted}: pads {shown} N {edge}")
        across = max(robot.hand.squeezes(), default=0.0)
        return self.finish(ctx, Status.SUCCESS, f"grasp stable, pad forces {shown} N, "
                                                f"squeezing {across:.1f} N across the hand "
                                                f"after a {lifted}")
