"""Simulation stage: UJI's slide (Eq. 6): press an object from the top and drag it to a target."""

from __future__ import annotations

import numpy as np

from mpc.sim.execution.controllers.base import Context, Controller, Status, register
from mpc.sim.execution.controllers.motion import Ramp, task_twist
from mpc.sim.robot.robot import quat_to_matrix

# A hand that drags its object feels the object's Coulomb friction on the surface as the
# wrist's horizontal force: drag_friction x (object_weight + the pressing force). Measured on
# the four shipped slides of every robot, a dragged object gives 0.92-1.04 of it and one the
# hand slips over 0.2-0.5 (the hand's own friction on it, which does not depend on the
# weight). Below half of it the object is not being dragged: half leaves room for a friction
# coefficient the ASM gives (or the 0.8 default) up to a factor of two too high.
DRAG_FRACTION = 0.5

# The other way the object stays behind: the hand's contact slides over it. A dragged object
# sticks to the hand, so the wrist's horizontal force is the surface's friction, drag_friction
# x (weight + F); a hand sliding over its top (a lying cylinder pressed off its middle, which
# rolls and turns under it: 3.5 cm for 8.9 cm of hand travel) feels its own Coulomb friction
# there, grip_friction x F, whatever the object does. The press is chosen so that the second
# exceeds the first (_press), and SLIP_SHARE puts the boundary at their midpoint: equally far
# from what either reading predicts (the two differ by drag_friction x weight at the
# PRESS_MARGIN press, 0.6 N for the box's 0.15 kg cylinder, well above the low-passed ripple).
SLIP_SHARE = 0.5

# The press that drags the object rather than slipping over it (Coulomb): the hand's friction on
# the object's top, grip_friction x F, must exceed the surface's, drag_friction x (weight + F),
# so F > drag_friction x weight / (grip_friction - drag_friction). The slide presses at least
# PRESS_MARGIN times that: with the iiwa's 0.6 against 0.32 on a 0.3 kg slab the hand's friction
# is then 1.3 times what dragging takes, room for the force's ripple within Eq. 6's band.
PRESS_MARGIN = 2.0

# In contact the force follows the commanded vertical speed within a control tick (the arm's
# motors hold the hand, and the contact answers a speed with a force), so the in-range law is a
# loop of gain k_true / (2 k) (k: the `contact_stiffness` it assumes). Above 1 the vertical
# command flips sign every control tick and the force swings across the band (the iiwa's rigid
# fingertips at the assumed 30000 N/m: 3.5 N of ripple on a 9 N press, the slab creeping 77% of
# the hand's travel). CHATTER_TICKS flips in a row, each off mid-range by more than
# CHATTER_BAND of the band (well above the sensor noise), double the assumed stiffness.
CHATTER_TICKS = 3
CHATTER_BAND = 0.1


@register("slide")
class Slide(Controller):
    """Eq. 6 on the wrist force norm: below `force_min` move down, above `force_max` move up,
    in between move horizontally towards the target (the hand carries the object by friction).
    The first press goes on to mid-range, and in range the height follows the force error to
    mid-range, so the friction margin does not sit at `force_min` (Sec. 4.5: "keeping the
    applied force constant").

    The object must come along: while the hand slides at cruise speed (at least half of
    `velocity`, past the ramp), the wrist's horizontal force against the hand's heading must be
    at least DRAG_FRACTION of the object's expected friction on the surface (`drag_friction` x
    (`object_weight` + the pressing force)) and the horizontal force must stay nearer that than
    the hand's own friction on the object (`grip_friction` x the press, SLIP_SHARE); otherwise
    for longer than `debounce` the object rolls or turns under a hand that slips over it. That
    and a hand that sinks `drop_limit` below the height where it first pressed (it slid off)
    are FAILURE (the object is lost), never "at target" (the hand's position alone said nothing
    about the object's). No press stops a roll: a lying cylinder dragged across its axis by
    its top feels the hand's friction there and the table's at its bottom, both turning it the
    same way about its axis, whatever the normal force, so the slide reports it and the ASM's
    `failure` transition decides (slide it along its axis, or grasp it).

    The target is where the object should end; the hand aims at it plus the hand's offset from
    the planner's `object_pose_estimate` (none: the hand itself goes to the target). `mode` is the
    ASM's motion type (Sec. 3): `guarded` and `constrained` keep the hand on the straight line
    from where the slide starts to the goal (the cross-track error is servoed out), `free` heads
    for the goal from wherever the hand is. The hand's orientation is held in every mode (so a
    `constrained` slide keeps its `fixed_axes`, and every other axis too).

    In contact the vertical speed is bounded by the contact's stiffness `contact_stiffness`
    (N/m): moving at v for one control tick dt changes the force by k v dt, so v <= (F_max -
    F_min) / (4 k dt) keeps a tick's change within a quarter of Eq. 6's band (a stiff contact,
    the Panda's fingers, otherwise jumps across the band each tick and lets the object slip)."""

    def start(self, ctx: Context) -> None:
        robot = ctx.robot
        pos, self.hold_quat = robot.tool_pose()
        self.hold_quat = self.hold_quat.copy()
        self.start_z = float(pos[2])
        target = np.asarray(self.p("target"), float)[:2]
        estimate = (self.p("object_pose_estimate") or {}).get("position")
        offset = np.zeros(2) if estimate is None else pos[:2] - np.asarray(estimate, float)[:2]
        self.goal = target + offset
        self.line_start = pos[:2].copy()
        span = self.goal - self.line_start
        self.line_dir = span / max(float(np.linalg.norm(span)), 1e-9)
        self.mode = str(self.p("mode"))
        self.stiffness = float(self.p("contact_stiffness"))
        self.contact_speed = self._contact_speed()
        self.flips: list[float] = []   # the force's offsets from mid-range, in range, latest last
        self.engage, self.cannot = self._press()
        self.pressing = False
        self.contact_z: float | None = None
        self.outside_since: float | None = None
        self.slip_since: float | None = None
        self.cruise_since: float | None = None
        # low-passed, N: the horizontal force against the hand's heading, the drag's friction, the
        # hand's own friction on the object, the horizontal force's magnitude
        self.drag = np.zeros(4)
        self.ramp = Ramp(float(self.p("accel")), self.control_dt)
        shape = self.p("hand_shape")
        if shape:
            robot.hand.command_shape(str(shape))
        self.phase, self.phase_start = "preshape", ctx.time

    def _contact_speed(self) -> float:
        band = float(self.p("force_max")) - float(self.p("force_min"))
        return min(float(self.p("down_velocity")), band / (4.0 * self.stiffness * self.control_dt))

    def _press(self) -> tuple[float, str | None]:
        """The force Eq. 6 holds (mid-range, or PRESS_MARGIN x the press that drags the object
        when that is more, up to `force_max`), and why the band cannot drag it (or None)."""
        fmin, fmax = float(self.p("force_min")), float(self.p("force_max"))
        mid = 0.5 * (fmin + fmax)
        weight, mu, grip = (self.p("object_weight"), self.p("drag_friction"),
                            self.p("grip_friction"))
        if weight is None or mu is None or grip is None:
            return mid, None
        if float(grip) <= float(mu):
            return mid, (f"the hand's friction on it ({float(grip):.2f}) is not above the "
                         f"surface's ({float(mu):.2f}): no press drags it")
        need = float(mu) * float(weight) / (float(grip) - float(mu))
        if need >= fmax:
            return mid, (f"dragging it takes a press over {need:.1f} N, above the force range's "
                         f"{fmax:.1f} N")
        return float(np.clip(PRESS_MARGIN * need, mid, fmax - 0.25 * (fmax - fmin))), None

    def update(self, ctx: Context) -> Status:
        robot = ctx.robot
        if self.cannot:
            return self.finish(ctx, Status.FAILURE, f"cannot slide the object: {self.cannot}")
        if self.phase == "preshape":
            task_twist(robot, self.ramp(np.zeros(3)), self.hold_quat)
            if self.preshape_settled(ctx, self.phase_start):
                robot.tare()
                self.phase = "slide"
            return Status.RUNNING
        pos = robot.tool_pose()[0]
        error = self.goal - pos[:2]
        dist = float(np.linalg.norm(error))
        lost = self._lost(ctx, pos)
        if lost:
            return self.finish(ctx, Status.FAILURE, f"lost the object: {lost}")
        if dist <= float(self.p("position_tolerance")):
            return self.finish(ctx, Status.SUCCESS, f"at target, error {dist:.4f} m")
        if self.start_z - float(pos[2]) > float(self.p("max_press")):
            # the slide comes straight down from where it starts (Fig. 9(a)): nothing met within
            # max_press means the hand did not start over its object (validate: MPC510)
            return self.finish(ctx, Status.FAILURE, (
                f"nothing under the hand: it came down {float(self.p('max_press')) * 100:.0f} cm "
                "from where the slide started without touching anything; start the slide over "
                "its object (a move with `object` and `distance` before it)"))
        wrench = robot.wrist_wrench()
        v = self._eq6(ctx, wrench, error)
        self._watch_drag(ctx, wrench, v)
        task_twist(robot, self.ramp(v), self.hold_quat)
        return Status.RUNNING

    def _lost(self, ctx: Context, pos: np.ndarray) -> str | None:
        """Why the hand no longer has the object under it, or None."""
        drop = self.p("drop_limit")
        if self.contact_z is not None and drop is not None and (
                self.contact_z - float(pos[2]) > float(drop)):
            # an object tall for its base tips over its leading edge when dragged from the top
            # (Coulomb moments; validate warns, MPC511): the hand then slides off its tilted top
            return (f"the hand sank {(self.contact_z - float(pos[2])) * 1000:.0f} mm below where "
                    "it pressed on it (slid off: pressed off its centre, or tipped over, see "
                    "MPC511)")
        if self.slip_since is not None and ctx.time - self.slip_since >= float(self.p("debounce")):
            fh, dragging, sliding, friction = self.drag
            if fh >= DRAG_FRACTION * dragging:   # the hand's own friction: it slides over the top
                return (f"the hand slides over it (horizontal force {friction:.1f} N, the hand's "
                        f"own friction on it {sliding:.1f} N, dragging it takes {dragging:.1f} "
                        "N): it does not move with the hand (it rolls or turns under it)")
            return (f"it does not come along: it resists the hand's motion with {fh:.1f} N, "
                    f"dragging it takes {dragging:.1f} N (it rolls, or the hand slips over it)")
        return None

    def _watch_drag(self, ctx: Context, wrench: np.ndarray | None, v: np.ndarray) -> None:
        """Eq. 6 moving horizontally at cruise speed: is the wrist's resistance along the
        heading the object's friction on the surface (it comes along), or much less (it rolls,
        or the hand slips), or is the horizontal force the hand's own friction on it (the hand
        slides over it)? The forces are low-passed with the time constant `debounce` (a rigid finger's contact
        chatters tick by tick), and judged after two of them at cruise (the friction builds
        up as the hand starts)."""
        weight, mu = self.p("object_weight"), self.p("drag_friction")
        cruise = float(np.linalg.norm(self.ramp.v[:2])) >= 0.5 * float(self.p("velocity"))
        if wrench is None or weight is None or mu is None or not self.pressing or not (
                cruise and float(np.linalg.norm(v[:2])) > 0):
            self.slip_since, self.cruise_since = None, None
            return
        force = quat_to_matrix(ctx.robot.tool_pose()[1]) @ np.asarray(wrench[:3], float)
        grip = self.p("grip_friction")
        press = abs(float(force[2]))
        # the resistance along the hand's motion: a force across it (the object dragged along
        # its axis by a hand that drifts sideways, a hook finger against its side) drags nothing
        # where the hand goes (the box campaign's lying cylinder pressed 3 cm off its middle
        # and slid across its axis read about 6 N horizontally, mostly across the motion, and
        # 2.7 N along it while it rolled and turned 3.5 cm for the hand's 8.9 cm)
        heading = v[:2] / float(np.linalg.norm(v[:2]))
        # (the wrench is the force on the hand: a resistance points against the heading)
        sample = np.array([max(-float(force[:2] @ heading), 0.0), float(mu) * (float(weight) + press),
                           0.0 if grip is None else float(grip) * press,  # 0: not judged
                           float(np.linalg.norm(force[:2]))])
        tau = float(self.p("debounce"))
        if self.cruise_since is None:
            self.cruise_since, self.drag = ctx.time, sample
        self.drag = self.drag + (sample - self.drag) * min(self.control_dt / tau, 1.0)
        fh, dragging, sliding, friction = self.drag
        slides_over = sliding > dragging and friction - dragging > SLIP_SHARE * (sliding - dragging)
        if ctx.time - self.cruise_since < 2.0 * tau or (
                fh >= DRAG_FRACTION * dragging and not slides_over):
            self.slip_since = None
        elif self.slip_since is None:
            self.slip_since = ctx.time

    def _eq6(self, ctx: Context, wrench: np.ndarray | None, error: np.ndarray) -> np.ndarray:
        """Task-frame velocity of Eq. 6."""
        force = 0.0 if wrench is None else float(np.linalg.norm(wrench[:3]))
        fmin, fmax = float(self.p("force_min")), float(self.p("force_max"))
        # free space: come down at down_velocity; touching (any force): the stiffness-bound speed
        down = float(self.p("down_velocity")) if force < 0.25 * fmin else self.contact_speed
        engage = self.engage   # the first press goes there (_press), then Eq. 6 holds it
        outside = force <= fmin or force >= fmax
        # while sliding, a force out of range for less than `debounce` is contact chatter (a rigid
        # finger on the object reads spikes every few ticks): keep sliding and let the in-range
        # height law below pull the force back; only a lasting excursion stops the slide (Eq. 6)
        self.outside_since = (self.outside_since if outside and self.outside_since is not None
                              else ctx.time if outside else None)
        lasting = outside and ctx.time - self.outside_since >= float(self.p("debounce"))
        if not self.pressing and force < engage:
            return np.array([0.0, 0.0, -down])
        if lasting or (outside and not self.pressing):
            return np.array([0.0, 0.0, -down if force <= fmin else down])
        if not self.pressing:
            self.pressing = True
            self.contact_z = float(ctx.robot.tool_pose()[0][2])
            self.note(ctx, f"pressing with {force:.1f} N, sliding towards {self.goal.round(3)}")
        v = self._horizontal(error)
        self._watch_chatter(ctx, force - engage, fmax - fmin)  # in range, or a short excursion
        down = self.contact_speed
        # in range: "keeping the applied force constant" (Sec. 4.5), a gentle pull to the press
        vz = float(np.clip(down * (force - engage) / (0.5 * (fmax - fmin)), -down, down))
        return np.array([v[0], v[1], vz])

    def _watch_chatter(self, ctx: Context, offset: float, band: float) -> None:
        """Double the assumed contact stiffness when the in-range force flips about the press
        every control tick (CHATTER_TICKS)."""
        if abs(offset) < CHATTER_BAND * band:
            self.flips = []
            return
        self.flips = [*self.flips[-CHATTER_TICKS:], offset]
        flipping = len(self.flips) > CHATTER_TICKS and all(
            a * b < 0 for a, b in zip(self.flips, self.flips[1:], strict=False))
        if flipping:
            self.stiffness *= 2.0
            self.contact_speed = self._contact_speed()
            self.flips = []
            self.note(ctx, f"the force chatters: contact stiffness taken as {self.stiffness:.0f} N/m")

    def _horizontal(self, error: np.ndarray) -> np.ndarray:
        """The horizontal velocity towards the goal, at most `velocity`. `free`: along the error;
        otherwise the line's cross-track error first, the rest of the speed along the line."""
        gain, vmax = float(self.p("gain")), float(self.p("velocity"))
        if self.mode == "free":
            return _clipped(gain * error, vmax)
        along = float(error @ self.line_dir)
        back = _clipped(gain * (error - along * self.line_dir), vmax)  # onto the line
        room = float(np.sqrt(max(vmax**2 - float(back @ back), 0.0)))
        return back + float(np.clip(gain * along, -room, room)) * self.line_dir


def _clipped(v: np.ndarray, vmax: float) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v if n <= vmax else v * (vmax / n)
