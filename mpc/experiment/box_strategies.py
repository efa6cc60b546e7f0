"""Experiment stage: Sec. 5.2's approach-vector strategies for emptying the box (Fig. 16).

Each strategy is called with the rig and returns the next Action (or None: it found nothing).
They read the simulated sensors only (wrist F/T, proprioception, the depth camera) and the known
box geometry; never an object's pose.

- `random`: top grasps at uniformly random points inside the known box, each with a random roll
  of ROLLS (the closing axis along task x or y), moved to where the hand at that roll clears
  the walls;
- `explore`: blind exploration: probe points on a serpentine path over the box (Fig. 16a); at
  each, move down until contact (a compiled `place`: Eq. 4 stops at the wrist force) and compare
  the contact's height (proprioception, and where on the fist's underside the wrist wrench puts
  it) with the known box bottom: higher means an object. The contact point is estimated from
  the wrist wrench (torque = r x F, Sec. 4.1.1) and the approach goes over it. The paper slides
  along the bottom between probes; here the hand lifts and probes again. Near a wall the grasp
  takes the roll that fits there (closing along the wall); a sweep that found nothing is
  followed by one over the grid's midpoints and both again with the fist turned a quarter
  (SWEEPS) before the strategy gives up;
- `vision`: the arm parks out of view, a depth image from a camera above the box, the robot's
  own pixels removed, points outside the known box bounds removed, the rest clustered; the
  approach goes over the centroid of a random cluster from the top, with the fixed roll unless
  the cluster lies where only the other roll of ROLLS clears the walls;
- `vision_plus` (beyond the paper): vision, with the grasp roll from the cluster's principal
  axis (the hand closes across its short side; a round cluster takes the roll that fits by the
  walls), and an object lying within a gripper width of a wall slid towards the box centre
  first (Eq. 6's slide, pressing on its top);
- `random_plus` (beyond the paper): random, and a pick that removed nothing but whose pads felt
  an object (`Rig.felt`: the tactile pads and the hand's kinematics, never the object's pose)
  is followed by a pick over it, or, where the hand cannot reach it by a wall, by a slide of it
  towards the box centre and a pick where it was slid to (`Feeler`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mpc.experiment.box_rig import (
    BLIND_TOP,
    BOTTOM,
    FELT_HALF,
    INNER,
    MARGIN,
    N_OBJECTS,
    OBJECT_ABOVE,
    PREGRASP,
    PREGRASP_MAX,
    PREGRASP_MIN,
    PROBE_REACH,
    PROBE_SHAPE,
    WALL_HEIGHT,
    Rig,
    approach_asm,
    hand_reach,
    inside,
    park_asm,
    probe_rise,
    probe_sense,
    touch_asm,
)
from mpc.experiment.vision import Cluster, DepthCamera, clusters, principal_axis

__all__ = ["ROLLS", "Action", "Explorer", "Feeler", "Vision", "VisionPlus", "box_camera", "closing_yaw",
           "contact_point", "fitting_yaw", "random_points", "reachable", "serpentine", "strategy",
           "sweeps", "wall_gap"]


@dataclass(frozen=True)
class Action:
    """What to do next: `pick` over `point` with the closing axis at `yaw`, or `slide` the
    object under `point` (its top at `top`) to `target`. A pick opens the hand to `size` m
    between opposing pads (Table 3's pregrasp size); with `feel` the rig records the last pad
    contact with an object during it."""

    kind: str
    point: tuple[float, float]
    yaw: float = 0.0
    size: float = PREGRASP
    top: float = 0.0
    target: tuple[float, float] | None = None
    notes: dict[str, Any] = field(default_factory=dict)
    feel: bool = False   # the rig records what the pads feel during it (Rig.felt)


def reachable(point: Sequence[float], size: float = PREGRASP,
              yaw: float = 0.0) -> tuple[float, float]:
    """The point moved inside the region where the hand, opened to `size` with its closing
    axis at `yaw`, clears the walls."""
    (x0, y0), (x1, y1) = INNER
    rx, ry = hand_reach(size, yaw)
    return (float(np.clip(point[0], x0 + rx, x1 - rx)),
            float(np.clip(point[1], y0 + ry, y1 - ry)))


# A top grasp's rolls the strategies choose from: the closing axis along task x (0, the fixed
# roll) or along task y (90). The hand is a rectangle in the box's plane, 2 x (size / 2 +
# FINGER_OUT) along its closing axis by 2 x PALM_HALF across it (hand_reach), so these two
# rolls keep it closest to a wall: across one (0.12 m at 0.14 m opening) or along it (0.05 m);
# at any other roll its corners reach further towards both walls.
ROLLS = (0.0, 90.0)


def fitting_yaw(point: Sequence[float], sizes: Sequence[float] = (PREGRASP, PREGRASP)) -> float:
    """The roll of ROLLS (opened to `sizes[i]` at ROLLS[i]) that lets the tool closest to
    `point`: where the hand clears the walls at both, the fixed roll (0); by a wall the closing
    axis along the wall; in a corner the one moved least."""
    shifts = [float(np.hypot(*np.subtract(reachable(point, size, yaw), point[:2])))
              for yaw, size in zip(ROLLS, sizes, strict=True)]
    return ROLLS[int(np.argmin(np.round(shifts, 6)))]   # ties: the first, the fixed roll


# -- random ----------------------------------------------------------------------------------
def random_points(rng: np.random.Generator) -> Callable[[Rig], Action | None]:
    """Sec. 5.2's random blind strategy: a point uniform in the known box and a roll uniform
    in ROLLS; the point moved to where the hand at that roll clears the walls, so a point over
    an object against a wall comes as close to it as the hand can (with the closing axis along
    that wall, half the time)."""
    (x0, y0), (x1, y1) = INNER

    def next_point(rig: Rig) -> Action | None:
        del rig
        yaw = ROLLS[int(rng.integers(len(ROLLS)))]
        x, y = rng.uniform([x0, y0], [x1, y1])
        return Action("pick", reachable((x, y), PREGRASP, yaw), yaw=yaw,
                      notes={"drawn": [round(float(x), 4), round(float(y), 4)]})

    return next_point


# -- blind exploration -------------------------------------------------------------------------
def serpentine(offset: bool = False, yaw: float = 0.0) -> list[tuple[float, float]]:
    """Probe points row by row, alternating direction (Fig. 16a), over the region where the
    probe's fist, its tool x at `yaw` (0 or 90 degrees), clears the walls: the outermost
    probes' footprints reach to MARGIN from every wall, into the corners. Neighbouring probes
    are at most two sensing half extents apart (probe_sense: 7.3 cm along the fist's tool x,
    7 cm across it), so the parts of the fists that feel the lowest object's top tile the box
    and no object lies between them. With `offset`, the midpoints of that grid (half a step off
    in x and y): a sweep whose fists come down on the seams of the first's, where an object the
    first one touched at an edge (and pushed aside) now lies. Turned (`yaw` 90) the fist is
    narrower along task x, so its sensing part comes 1 cm closer to the x walls."""
    (x0, y0), (x1, y1) = INNER
    turned = abs(float(yaw)) > 45.0
    reach = PROBE_REACH[::-1] if turned else PROBE_REACH
    sense = probe_sense()[::-1] if turned else probe_sense()
    axes = []
    for lo, hi, r, d in ((x0, x1, reach[0], sense[0]), (y0, y1, reach[1], sense[1])):
        span, step = hi - lo - 2 * r, 2 * d
        axis = np.linspace(lo + r, hi - r, int(np.ceil(span / step - 1e-9)) + 1)
        axes.append((axis[1:] + axis[:-1]) / 2 if offset and len(axis) > 1 else axis)
    xs, ys = axes
    return [(float(x), float(y)) for k, y in enumerate(ys)
            for x in (xs if k % 2 == 0 else xs[::-1])]


# The exploration's sweeps, in turn: the grid and its midpoints with the fist at the fixed roll,
# then both turned a quarter (closer to the x walls); all four touching nothing in a row is the
# paper's "exploring the whole box without finding an object".
SWEEPS = ((False, 0.0), (True, 0.0), (False, 90.0), (True, 90.0))


def sweeps() -> list[tuple[float, float, float]]:
    """Every probe of the exploration in order: (x, y, the fist's yaw)."""
    return [(x, y, yaw) for offset, yaw in SWEEPS for x, y in serpentine(offset, yaw)]


def contact_point(wrench: Sequence[float], sensor: Sequence[float],
                  plane_z: float) -> np.ndarray | None:
    """Where a single external force acts on the hand, in tool axes, from a wrist wrench
    (force in tool axes, torque about the sensor origin `sensor`, itself in tool axes).

    The torque is r x F, so the force's line of action is sensor + (F x T)/|F|^2 + s F; the
    contact is where it crosses the fingertips' plane z = `plane_z` (tool z points along the
    approach), or its point nearest the sensor when the force is nearly parallel to that plane.
    None when there is no force to speak of (under 0.5 N)."""
    w = np.asarray(wrench, float)
    f, t = w[:3], w[3:]
    ff = float(f @ f)
    if ff < 0.25:
        return None
    p = np.asarray(sensor, float) + np.cross(f, t) / ff
    if abs(f[2]) > 0.5 * np.sqrt(ff):  # within 60 degrees of the approach axis
        p = p + (plane_z - p[2]) / f[2] * f
    return p


class Explorer:
    """Blind exploration: probe along the sweeps until a contact is above the bottom, then
    approach over the contact point the wrist sensor located, with the roll that fits there.
    The contact's height is the fist's lowest point's plus how far its underside rises where
    the contact is (probe_rise: a touch on the fist's rim stops it lower). It gives up after
    every sweep in a row touched nothing (the paper's "after exploring the whole box without
    finding an object"), or after PROBES probes (the attempt cap bounds the picks)."""

    PROBES = 400

    def __init__(self) -> None:
        self.points = sweeps()
        self.i = 0
        self.probes = 0
        self.failed_here = 0

    def __call__(self, rig: Rig) -> Action | None:
        empty_run = 0
        while empty_run < len(self.points) and self.probes < self.PROBES:
            x, y, yaw = self.points[self.i]
            rig.execute(approach_asm(rig.here(), x, y, yaw))
            rig.shape_hand(PROBE_SHAPE)   # the fist's lowest point is the one measured
            trace = rig.execute(touch_asm(x, y), watch=True)
            self.probes += 1
            found = self.located(rig)
            height = (float(rig.here()[2]) if found is None else found[1] + found[2]) \
                - rig.tip_below_tool - BOTTOM
            if trace["outcome"] == "success" and height > OBJECT_ABOVE and self.failed_here < 2:
                self.failed_here += 1
                point = (x, y) if found is None else (float(found[0][0]), float(found[0][1]))
                return Action("pick", point, yaw=fitting_yaw(point),
                              notes={"probe": [round(x, 4), round(y, 4), yaw],
                                     "touch_height": round(height, 4)})
            self.i, self.failed_here = (self.i + 1) % len(self.points), 0
            empty_run += 1
        return None

    @staticmethod
    def located(rig: Rig) -> tuple[np.ndarray, float, float] | None:
        """Where the touch met something first: the contact point (task frame) from the wrist
        reading that stopped it (the first of PROBE_FORCE; the peak one if none got there), the
        tool's height then (m) and how far the fist's underside rises at the contact above its
        lowest point (m)."""
        reading = rig.first if rig.first is not None else rig.peak
        if reading is None:
            return None
        wrench, pos, orn = reading
        p = contact_point(wrench, rig.sensor_in_tool, rig.tip_below_tool)
        if p is None:
            return None
        # the contact is on the fist's underside: within its footprint
        half = np.array(PROBE_REACH) - MARGIN
        p[:2] = np.clip(p[:2], -half, half)
        rot = np.asarray(rig.world.client.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return pos + rot @ p, float(pos[2]), probe_rise(p[:2])

    def picked(self) -> None:
        self.failed_here = 0


# -- vision ----------------------------------------------------------------------------------
def box_camera(size: int = 128) -> DepthCamera:
    """0.9 m above the box centre, 40 degree field: 0.65 m across 128 pixels (5 mm a pixel)."""
    (x0, y0), (x1, y1) = INNER
    centre = [(x0 + x1) / 2, (y0 + y1) / 2, 0.0]
    return DepthCamera([centre[0], centre[1], 0.9], centre, size=size)


class Vision:
    """A depth camera above the box; pass-through filter by the known box; clustering."""

    def __init__(self, rng: np.random.Generator, size: int = 128) -> None:
        self.rng, self.size = rng, size
        self.camera = box_camera(size)

    def clusters(self, rig: Rig) -> list[Cluster]:
        pts, seg = self.camera.shot(rig.world.client, self.rng)
        (x0, y0), (x1, y1) = INNER
        m = 0.015  # the walls' inner faces and top edges (pixels ~5 mm, 2 mm depth noise)
        x, y, z = pts[..., 0], pts[..., 1], pts[..., 2]
        mask = ((seg != rig.robot.id) & (x > x0 + m) & (x < x1 - m) & (y > y0 + m)
                & (y < y1 - m) & (z > BOTTOM + 0.008) & (z < WALL_HEIGHT + 0.12))
        return clusters(pts, mask)

    def look(self, rig: Rig) -> list[Cluster]:
        rig.execute(park_asm(rig.here()))
        return self.clusters(rig)

    def random_cluster(self, rig: Rig) -> Cluster | None:
        """One of the clusters the camera sees now, at random; None when it sees none."""
        found = self.look(rig)
        return found[int(self.rng.integers(len(found)))] if found else None

    def __call__(self, rig: Rig) -> Action | None:
        cluster = self.random_cluster(rig)
        if cluster is None:
            return None
        c = cluster.centroid
        sizes = [opening(cluster.points, yaw) for yaw in ROLLS]
        yaw = fitting_yaw(c, sizes)
        return Action("pick", (float(c[0]), float(c[1])), yaw=yaw,
                      size=sizes[ROLLS.index(yaw)])


# The hand closes along its tool x (UJI's fingers: F3 against F1 and F2 across tool x). A
# cluster at most 1.3 times as long as it is wide is taken as round: the fixed roll is kept.
ROUND = 1.3


PREGRASP_MARGIN = 0.02   # m a side: a finger's width (mpc.lower.params.PREGRASP_MARGIN)


def opening(points: np.ndarray, yaw: float) -> float:
    """Table 3's pregrasp size for a cluster grasped with its closing axis at `yaw` degrees:
    the points' extent along that axis (2nd to 98th percentile: 2 mm depth noise and edge
    pixels) + a finger a side, within the rig's PREGRASP_MIN (5 cm objects) .. PREGRASP_MAX."""
    axis = np.array([np.cos(np.radians(yaw)), np.sin(np.radians(yaw))])
    along = np.asarray(points, float)[:, :2] @ axis
    width = float(np.percentile(along, 98) - np.percentile(along, 2))
    return float(np.clip(width + 2 * PREGRASP_MARGIN, PREGRASP_MIN, PREGRASP_MAX))


def is_round(points: np.ndarray) -> bool:
    """At most ROUND times as long as it is wide (principal axes of the points)."""
    _, major, minor = principal_axis(points)
    return bool(major <= ROUND * max(minor, 1e-6))


def closing_yaw(points: np.ndarray) -> float:
    """The top grasp's yaw (degrees, in (-90, 90]) that closes the hand across the cluster's
    short side: the closing axis along the minor principal axis (0, the fixed roll, for a
    round cluster)."""
    angle, _, _ = principal_axis(points)
    if is_round(points):
        return 0.0
    yaw = angle + 90.0
    return yaw - 180.0 if yaw > 90.0 else yaw


def wall_gap(centroid: Sequence[float], size: float = PREGRASP,
             yaw: float = 0.0) -> tuple[float, float]:
    """How far (x, y, m) the centroid is from where the hand, opened to `size` with its closing
    axis at `yaw`, clears the walls (positive: move it that way towards the centre to make it
    graspable; 0: it is graspable)."""
    (x0, y0), (x1, y1) = INNER
    rx, ry = hand_reach(size, yaw)
    cx, cy = float(centroid[0]), float(centroid[1])
    dx = max(0.0, x0 + rx - cx) - max(0.0, cx - (x1 - rx))
    dy = max(0.0, y0 + ry - cy) - max(0.0, cy - (y1 - ry))
    return dx, dy


class VisionPlus(Vision):
    """Beyond the paper: vision with the roll from the principal axis, and objects against a
    wall (their centroid within a gripper width of it) slid towards the centre first. A pick
    that removed nothing is remembered: the next pick at the same cluster (centroid within
    SAME of it) turns the closing axis 90 degrees further, trying the other sides in turn."""

    SLIDE_MARGIN = 0.02  # m past the clear line, so the next grasp is not at the wall again
    SAME = 0.02          # m: a centroid that moved less than this is the same object

    def __init__(self, rng: np.random.Generator, size: int = 128) -> None:
        super().__init__(rng, size)
        self.slides = 0
        self.misses: list[tuple[float, float]] = []

    def __call__(self, rig: Rig) -> Action | None:
        cluster = self.random_cluster(rig)
        if cluster is None:
            return None
        c = cluster.centroid
        turns = sum(np.hypot(c[0] - x, c[1] - y) < self.SAME for x, y in self.misses)
        base = (fitting_yaw(c, [opening(cluster.points, r) for r in ROLLS])
                if is_round(cluster.points) else closing_yaw(cluster.points))
        yaw = (base + 90.0 * turns + 90.0) % 180.0 - 90.0
        yaw = yaw if yaw > -90.0 else 90.0
        size = opening(cluster.points, yaw)
        dx, dy = wall_gap(c, size, yaw)
        if (dx or dy) and self.slides < 2 * N_OBJECTS:   # a choice, as Feeler.SLIDES_PER_OBJECT
            self.slides += 1
            step = np.array([dx, dy]) + np.sign([dx, dy]) * self.SLIDE_MARGIN
            top = float(cluster.bounds()[1][2])
            return Action("slide", (float(c[0]), float(c[1])), top=top,
                          target=(float(c[0] + step[0]), float(c[1] + step[1])))
        return Action("pick", (float(c[0]), float(c[1])), yaw=yaw, size=size)

    def missed(self, action: Action) -> None:
        """The last pick removed nothing."""
        if action.kind == "pick":
            self.misses.append(action.point)


# -- beyond the paper: a blind strategy that follows what its pads felt ----------------------
class Feeler:
    """Beyond the paper: a blind strategy (`blind`, e.g. random_points) whose picks feel
    (`Action.feel`: the rig records the last pad contact with an object inside the box,
    `Rig.felt`). After a pick that removed nothing but felt something, the object's centre is
    taken FELT_HALF beyond the pad, against the pad's force; inside the box (beyond a wall's
    face the pad felt the wall) the next action goes for it: a pick over it with the roll
    that fits there when the hand at that roll comes within FELT_HALF of it (the blind
    opening's tolerance, PREGRASP), else a slide of it (Eq. 6) towards the box centre, to
    SLIDE_MARGIN past where the hand clears the walls, then a pick there. A pick that follows
    a failed one within SAME of it turns the closing axis to the other roll when that one
    reaches it too; one that felt nothing is tried once more that way. At most FOLLOW such
    actions in a row (an object no pick holds is left to the blind picks) and, in a run,
    SLIDES_PER_OBJECT (2) slides per object the box held (N_OBJECTS, the rig's count; then a
    felt object by a wall is picked where it is): both choices, see below. Each slide counts
    as an attempt."""

    # Choices, not derived (beyond the paper, which has no follow-up): FOLLOW, the most
    # follow-up actions in a row after one felt touch, is enough for the sequence the follow-up
    # is built from (a pick over the felt centre or a slide, then a pick where the slide took
    # it, then that pick once more at the other roll) and keeps a touch that no pick holds from
    # crowding out the blind picks; SLIDES_PER_OBJECT, the run's slide budget per object the
    # box held, bounds the slides a run spends on an object it cannot free (2 x N_OBJECTS = 10
    # in a run). Neither was tuned to a campaign's results.
    FOLLOW = 3
    SLIDES_PER_OBJECT = 2
    SLIDE_MARGIN = VisionPlus.SLIDE_MARGIN
    SAME = VisionPlus.SAME

    def __init__(self, blind: Callable[[Rig], Action | None]) -> None:
        self.blind = blind
        self.slides = 0
        self.follows = 0
        self.missed_last = False
        self.aim: tuple[float, float] | None = None   # where the last slide took an object
        self.last: Action | None = None               # the last action

    def __call__(self, rig: Rig) -> Action | None:
        action = self.follow(rig) if self.missed_last and self.follows < self.FOLLOW else None
        self.missed_last = False
        if action is None:
            self.follows, self.aim = 0, None
            action = self.blind(rig)
        else:
            self.follows += 1
        if action is not None and action.kind == "pick":
            action = Action(action.kind, action.point, action.yaw, action.size, action.top,
                            action.target, action.notes, feel=True)
        self.last = action
        return action

    def follow(self, rig: Rig) -> Action | None:
        """The action after one that removed nothing: a pick where the last slide took the
        object, or one after what the last pick's pads felt, or, after a pick that followed a
        touch and felt nothing, that pick again; None when none of these."""
        if self.aim is not None:
            point, self.aim = self.aim, None
            return self.pick(point, {"after": "slide"})
        last = self.last
        if last is None or last.kind != "pick":
            return None
        pad, away = rig.felt if rig.felt is not None else (None, None)
        if pad is None or away is None:
            # nothing felt in the box: a pick that followed a touch tries that point once more
            # (at the other roll where it reaches), else back to the blind picks
            followed = "felt" in last.notes or "after" in last.notes
            return self.pick(last.point, {"again": True}) if followed else None
        c = (float(pad[0] - FELT_HALF * away[0]), float(pad[1] - FELT_HALF * away[1]))
        if not inside(c):
            return None          # a centre beyond a wall's face: the pad felt the wall
        notes = {"felt": [round(float(v), 4) for v in pad[:3]]}
        dx, dy = wall_gap(c, PREGRASP, fitting_yaw(c))
        if float(np.hypot(dx, dy)) <= FELT_HALF or self.slides >= self.SLIDES_PER_OBJECT * N_OBJECTS:
            return self.pick(c, notes)
        self.slides += 1
        step = np.array([dx, dy]) + np.sign([dx, dy]) * self.SLIDE_MARGIN
        self.aim = (float(c[0] + step[0]), float(c[1] + step[1]))
        return Action("slide", c, top=BLIND_TOP, target=self.aim, notes=notes)

    def pick(self, point: tuple[float, float], notes: dict[str, Any]) -> Action:
        """A pick over `point`: the roll that fits there, or the other one after a failed pick
        within SAME of it at that roll, where the other one reaches within FELT_HALF."""
        yaw = fitting_yaw(point)
        last = self.last
        if last is not None and last.kind == "pick" and last.yaw == yaw and \
                float(np.hypot(*np.subtract(last.point, point))) < self.SAME:
            other = ROLLS[1 - ROLLS.index(yaw)]
            if float(np.hypot(*wall_gap(point, PREGRASP, other))) <= FELT_HALF:
                yaw = other
        return Action("pick", point, yaw=yaw, notes=notes)

    def missed(self, action: Action) -> None:
        """The last action removed nothing."""
        del action
        self.missed_last = True

    def picked(self) -> None:
        """The last action removed an object: nothing left to follow."""
        self.aim, self.follows = None, 0


def strategy(name: str, rng: np.random.Generator) -> Callable[[Rig], Action | None]:
    """The strategy called `name` (one of box_rig.STRATEGIES), seeded from `rng`."""
    makers: dict[str, Callable[[], Callable[[Rig], Action | None]]] = {
        "random": lambda: random_points(rng), "explore": Explorer,
        "vision": lambda: Vision(rng), "vision_plus": lambda: VisionPlus(rng),
        "random_plus": lambda: Feeler(random_points(rng))}
    return makers[name]()

