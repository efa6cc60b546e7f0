"""Experiment stage: Sec. 5.2's rig: the box and its contents, the attempts as ASMs, the referee.

The box is four static walls on the table holding five objects at random poses; an attempt is an
ASM built as plain data (Fig. 14), compiled with `mpc.lower.compile_asm` for uji and executed by
the runner's FSM loop (`mpc.sim.execution.runner.Execution`) in one World that lives through the
whole run. The referee (`Rig.remaining`) reads the simulator's object poses: an object is removed
when it rests outside the box; the strategies never see it (the paper's human observer).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from mpc.asm.model import Asm, SpanTable
from mpc.diagnostics import DiagnosticError, Severity
from mpc.experiment.grasp import OBJECTS
from mpc.lower import compile_asm
from mpc.lower.embodiment import description
from mpc.sim.execution.runner import Execution, hardware_failure
from mpc.sim.execution.sequence import idle
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World

EXPERIMENT = "empty-box"
STRATEGIES = ("random", "explore", "vision", "vision_plus", "random_plus")
BEYOND_PAPER = ("vision_plus", "random_plus")   # the paper's three, then these
N_OBJECTS = 5
# The attempt cap: a run that reaches it stops with objects left and is reported as stopped by
# the cap (`ended: "attempt cap"`), not emptied. It comes from the paper, not from our runs.
# Sec. 5.2 states no cap ("ending the whole process is decided by a human observer"); what it
# reports of blind random is its spread with one object left: a std of PAPER_RANDOM_STD_1_LEFT
# attempts (Fig. 17). Blind random picks are independent uniform draws, each catching a given
# object with the same probability p (its share of the box the hand covers), so the attempts on
# the last object are geometric, std sqrt(1 - p) / p: 39.32 gives p = 0.0251 (a mean of 39.8),
# and with k objects left a pick catches one of them with probability 1 - (1 - p)^k. Under that
# model 83% of the paper's random runs took more than the 50 attempts this rig used to stop at
# (it cut runs the paper counts as emptied). The cap is where such a run has emptied the box
# with probability CAP_QUANTILE = 0.995, so that the paper's 10 random runs all fit under it
# with probability 0.995^10 = 95%: 274 attempts (paper_attempt_cap). A run emptied under a
# smaller cap is the same run under a larger one (its seed comes from its key, not the cap).
PAPER_RANDOM_STD_1_LEFT = 39.32
CAP_QUANTILE = 0.995


def paper_attempt_cap(std: float = PAPER_RANDOM_STD_1_LEFT, quantile: float = CAP_QUANTILE,
                      objects: int = N_OBJECTS) -> int:
    """The attempts within which a blind random run of `objects` objects empties the box with
    probability `quantile`, its per-object catch probability p from the std of the geometric
    attempts on the last object (sqrt(1 - p) / p = `std`); see ATTEMPT_CAP."""
    p = (np.sqrt(1.0 + 4.0 * std * std) - 1.0) / (2.0 * std * std)
    n = int(np.ceil(20.0 * objects / p))   # far past the quantile: the tail beyond is < 1e-9
    total = np.zeros(n)
    total[0] = 1.0                         # the pmf of the attempts so far: none
    tries = np.arange(1, n)
    for k in range(1, objects + 1):        # k objects left: a geometric number of attempts
        q = 1.0 - (1.0 - p) ** k
        step = np.zeros(n)
        step[1:] = q * (1.0 - q) ** (tries - 1)
        total = np.convolve(total, step)[:n]
    return int(np.searchsorted(np.cumsum(total), quantile))


ATTEMPT_CAP = paper_attempt_cap()   # 274
# The box inside, task frame ((x0, y0), (x1, y1)), m: 0.48 x 0.30. The earlier 0.40 x 0.25 box
# was sized for a hand a third as wide; for the BH8-282 it left a 0.18 x 0.15 m region where a
# top grasp clears the walls, too small for five objects SPACING apart. Now that region
# (REACH inside every wall) is 0.24 x 0.20 m, and the tool stays inside uji's workspace.
INNER = ((-0.10, 0.42), (0.38, 0.72))
WALL_HEIGHT, WALL = 0.06, 0.01
BOTTOM = 0.0                               # box bottom height: the table
# -- the BH8-282 in the box (the hand model's forward kinematics, embodiments/models/uji.urdf;
# tests/sim/test_experiments.py measures the same links' extents). Top grasps close along tool
# x (F3 against F1 and F2); the hand is narrow across it: palm and knuckles +-0.04 m in tool y.
# Fully open the hand lies flat, +-0.163 m in x: it never goes below the walls' tops like that.
# A grasp opens its preshape to `pregrasp_size` (Table 3), opposing pads that far apart; the
# fingers' outer faces are then +-(size / 2 + 0.040) m at 9 cm, +-0.102 m at 14 cm.
PREGRASP_MIN = 0.09    # m, the narrowest opening: a 5 cm object + a finger (2 cm) a side
# m, the blind strategies' opening: they approach a 5 cm object up to its half width off its
# centre (over a contact on its rim, or a random point beside it), so the pads clear it on
# both sides with that offset: 0.05 + 2 x (0.02 + 0.025)
PREGRASP = 0.14
PREGRASP_MAX = 0.14    # m, the widest the rig opens: a lying box's 10 cm length + 2 x 2 cm
MARGIN = 0.01          # m past the fingers: the arm's 5 mm position tolerance, twice
FINGER_OUT = 0.040     # m, the fingers' outer faces beyond the pads (0.032-0.042 at 6-14 cm)
PALM_HALF = 0.040      # m, palm and knuckles across the closing axis


def probe_rise(offset: Sequence[float]) -> float:
    """How far (m) the fist's underside is above its lowest point at `offset` (tool x, y, m)
    from the tool axis (PROBE_UNDERSIDE along x; the palm beyond PROBE_FLAT_Y along y)."""
    xs, rises = zip(*PROBE_UNDERSIDE, strict=True)
    along = float(np.interp(abs(float(offset[0])), xs, rises))
    across = PROBE_PALM_RISE if abs(float(offset[1])) > PROBE_FLAT_Y else 0.0
    return max(along, across)


def probe_sense() -> tuple[float, float]:
    """The fist's sensing half extent (tool x, y, m): where its underside rises less than
    LOWEST_TOP - OBJECT_ABOVE, so a touch there on the lowest object still reads as one."""
    xs, rises = zip(*PROBE_UNDERSIDE, strict=True)
    return float(np.interp(LOWEST_TOP - OBJECT_ABOVE, rises[1:], xs[1:])), PROBE_FLAT_Y  # rising


def hand_reach(size: float = PREGRASP_MAX, yaw: float = 0.0) -> tuple[float, float]:
    """The hand's half extent (m) in task x and y, opened to `size` with its closing axis at
    `yaw` degrees, + MARGIN: a top grasp's tool point this far from a wall clears it."""
    hx, hy = size / 2 + FINGER_OUT + MARGIN, PALM_HALF + MARGIN
    c, s = abs(np.cos(np.radians(yaw))), abs(np.sin(np.radians(yaw)))
    return float(c * hx + s * hy), float(s * hx + c * hy)


REACH = hand_reach()   # (0.12, 0.05): every grasp the rig makes clears the walls from here in
# The pick's grasp: the BH8-282's fingertip grasp (uji's `pinch_grasp`: the distal links keep
# the preshape's angle, the pads meet on the axis). The objects lie low in the box (2-6 cm
# tall) and the palm stays 11.7 cm above the fingertips, so a power grasp (`cylindrical`,
# wrapping the proximal links round the object under the palm) meets them with the fingers'
# curling tips only (bench/box_pick.py: each object alone in the box, 3 poses, picked at its
# cluster's centroid, removed 14 of 15 with the fingertip grasp, 7 of 15 with the power grasp).
GRASP_SHAPE = "pinch_grasp"
PROBE_SHAPE = "closed"  # blind exploration touches with the fist: +-0.056 x +-0.04 m, its
#                         lowest point (the curled fingers' backs) 3.7 cm behind the tool point
#                         (Rig.tip_below_tool)
PROBE_REACH = (0.066, 0.05)   # the fist's half extent + MARGIN: where a probe clears the walls
# The fist's underside is a trough, not a plane (the hand model: rays cast up at the probe's
# pose, tests/sim/test_experiments.py): along tool x, how far (m) above its lowest point it is
# at an offset (m) from the tool axis (the curled proximal links rise towards the knuckles);
# along tool y it is flat to PROBE_FLAT_Y (the fingers' width), the palm 6.3 cm up beyond it.
# A touch on the fist's rim stops its lowest point that much below the contact.
PROBE_UNDERSIDE = ((0.0, 0.004), (0.0025, 0.0), (0.010, 0.001), (0.020, 0.013), (0.030, 0.022),
                   (0.040, 0.031), (0.050, 0.039), (0.056, 0.045))
PROBE_FLAT_Y, PROBE_PALM_RISE = 0.035, 0.063
# m: a touch higher than this above the box bottom is an object. The bare bottom stops the
# fist's lowest point within 2 mm of it (its pads' compliance at PROBE_FORCE), and the contact
# point the wrist locates there lies on the flat within 1.25 cm of the axis (rise <= 4 mm):
# twice that worst bottom reading, 6 mm.
OBJECT_ABOVE = 0.012
# m: the lowest top of any object the box holds (the duck's, 4.2 cm, rounded down): the probes
# are spaced so that every part of the box floor lies under the part of some fist whose
# underside rises less than LOWEST_TOP - OBJECT_ABOVE (box_strategies.serpentine).
LOWEST_TOP = 0.04
APPROACH_Z, SAFE_Z = 0.15, 0.25            # tool heights: above objects, above everything
# Drops land outside the box, 0.11 m clear of its +x wall's outer face (x = 0.39; the drop x
# is the workspace's edge): 0.06 m for the longest object's half length (the lying 12 cm
# cylinder) and 0.05 m more for it tipping over as it lands; one drop point per object, 7 cm
# apart along y (more than a lying box is wide).
DROP = (0.50, 0.44)                        # first drop point outside the box; then +y
DROP_STEP = 0.07
# The hand opens across the wall at the drop: its fingers swing out flat to 0.163 m from the
# axis along the closing axis as they open, which at yaw 0 reached the wall's top (0.11 m away)
# and jammed the release; along y they sweep over the table beside the box.
DROP_YAW = 90.0
PARK = (0.50, 0.40, 0.30)                  # the arm out of the camera's view of the box
DOWN_RPY = [180.0, 0.0, 0.0]               # tool z down, tool x along task x
PROBE_FORCE = 3.0                          # N: the touch stops (3x the F/T noise floor, far
                                           # below what tips a 0.1 kg object: ~0.5 N at its top)
SLIDE_CLEARANCE = 0.06                     # m: the slide starts this far above the object top
# m: the top a blind slide assumes: the tallest object the box holds stands no higher than its
# walls (the objects lie 2-6 cm tall), so a slide that starts SLIDE_CLEARANCE above this clears
# every object and wall, and Eq. 6's press moves down onto whatever is there
BLIND_TOP = WALL_HEIGHT
# A pad feels an object when its force across the approach (normal to tool z) is at least the
# robust grasp's touching level, half the embodiment's `contact_force` (uji.yaml's robust_grasp
# defaults: 1 N, so 0.5 N; Rig.feel_force reads it): the force along tool z is the fingertips'
# ends on the support (RobustGrasp._felt_off_support).
FEEL_SHARE = 0.5
# rad: a closing finger the firmware counts as at its grasp shape is this far short of it
# (three_finger.BLOCKED's "reached")
REACHED = 0.01
# A pad this close to the tool axis along the closing axis (tool x) has closed onto nothing, not
# an object: Rig.pad_at_axis, from the hand model's forward kinematics: the pads' origins (the
# point `_feel` reads) with the fingers at the grasp shape (GRASP_SHAPE) less REACHED on each
# proximal joint, furthest off the axis (the pinch grasp: 9 mm for the BH8-282, F3 passing
# between F1 and F2, which are 2.8 cm apart, so closed on nothing no pad presses another:
# under 0.002 N across in a pick in the empty box), plus the arm's position tolerance (the
# transport controller's `position_tolerance`, 5 mm): 14.7 mm.
# physics steps between two looks at the pads while feeling: 4 steps at 240 Hz is 60 Hz, the
# pads' 20 Hz low-pass (sensors.TactilePads) changes little in that time
FEEL_EVERY = 4
# m: where a felt object's centre lies from the pad that felt it, against the pad's force: half
# the smallest object the blind opening is sized for (5 cm, PREGRASP)
FELT_HALF = 0.025
CONTENTS = ("box", "cylinder", "duck", "teddy", "blob")
SURFACE = {"position": [0.2, 0.55], "size": [1.0, 0.9], "height": 0.0}
WORKSPACE = ((-0.1, 0.4, 0.0), (0.5, 0.75, 0.45))  # uji's (embodiments/uji.yaml)


# -- the scene -----------------------------------------------------------------------------
def walls() -> list[dict[str, Any]]:
    """Four static walls around INNER."""
    (x0, y0), (x1, y1) = INNER
    cx, cy, lx, ly = (x0 + x1) / 2, (y0 + y1) / 2, x1 - x0 + 2 * WALL, y1 - y0
    z = WALL_HEIGHT / 2
    return [
        {"name": "wall_xm", "shape": "box", "size": [WALL, ly, WALL_HEIGHT],
         "position": [x0 - WALL / 2, cy, z]},
        {"name": "wall_xp", "shape": "box", "size": [WALL, ly, WALL_HEIGHT],
         "position": [x1 + WALL / 2, cy, z]},
        {"name": "wall_ym", "shape": "box", "size": [lx, WALL, WALL_HEIGHT],
         "position": [cx, y0 - WALL / 2, z]},
        {"name": "wall_yp", "shape": "box", "size": [lx, WALL, WALL_HEIGHT],
         "position": [cx, y1 + WALL / 2, z]},
    ]


# The paper's setup (Sec. 5.2): objects "fit inside the hand" and keep "some clearance" to the
# sides of the box. Here the clearance is the hand's: every centre lies where a top grasp at the
# fixed roll, opened to PREGRASP_MAX, clears the walls (REACH). Centres at least SPACING apart:
# the lying cylinder's half length (0.06 m) + the next widest object's half width (0.03 m), so
# no two objects start inside each other whatever their yaws.
SPACING = 0.09


def _spaced_points(rng: np.random.Generator, n: int) -> np.ndarray:
    """n points uniform in the REACH region, each at least SPACING from the others: placed one
    by one (a rejected point is drawn again), starting over when one finds no room."""
    (x0, y0), (x1, y1) = INNER
    lo, hi = [x0 + REACH[0], y0 + REACH[1]], [x1 - REACH[0], y1 - REACH[1]]
    for _ in range(100):
        pts: list[np.ndarray] = []
        for _ in range(200):
            p = rng.uniform(lo, hi)
            if all(np.linalg.norm(p - q) >= SPACING for q in pts):
                pts.append(p)
                if len(pts) == n:
                    return np.array(pts)
    raise RuntimeError(f"no room for {n} objects {SPACING} m apart in the box")


def random_contents(rng: np.random.Generator) -> list[dict[str, Any]]:
    """Five objects at random poses with clearance to each other and the walls."""
    xy = _spaced_points(rng, N_OBJECTS)
    out = []
    for name, (x, y) in zip(CONTENTS, xy, strict=True):
        spec = {"name": name, **OBJECTS[name]}
        lying = spec["shape"] in ("box", "cylinder") and bool(rng.random() < 0.5)
        spec["orientation"] = [90.0 if lying else 0.0, 0.0, float(rng.uniform(-180, 180))]
        spec["position"] = [float(x), float(y), 0.3]
        out.append(spec)
    return out


# The referee's "at rest": slower than 1 cm/s and 0.1 rad/s (an object settling after a 18 cm
# drop moves at ~1.9 m/s at impact and is below both within ~0.3 s), and touching no robot link.
REST_SPEED, REST_SPIN = 0.01, 0.1


def inside(point: Sequence[float]) -> bool:
    """Whether a point (task frame, m) lies inside the box's walls (INNER)."""
    (x0, y0), (x1, y1) = INNER
    return bool(x0 < point[0] < x1 and y0 < point[1] < y1)


def over_box(world: World, name: str) -> bool:
    """Ground truth (referee only): the object's centre is over the box (held or not)."""
    (x0, y0), (x1, y1) = INNER
    p = world.object_pose(name)[0]
    return bool(x0 <= p[0] <= x1 and y0 <= p[1] <= y1)


def at_rest(world: World, name: str, robot: int | None = None) -> bool:
    """Ground truth (referee only): the object is still, supported (touching something) and,
    given the robot, not touching it (a held object does not rest)."""
    body = world.objects[name]
    v, w = world.client.getBaseVelocity(body)
    if np.linalg.norm(v) > REST_SPEED or np.linalg.norm(w) > REST_SPIN:
        return False
    others = {c[2] for c in world.client.getContactPoints(body)}
    return bool(others - {robot}) and robot not in others


FLOOR = BOTTOM - 0.05   # m: an object this far below the table top fell off it (there is no
#                         floor in the simulation: it would rest there, outside the box)


def removed(world: World, name: str, robot: int | None = None) -> bool:
    """The referee: an object is removed when it rests outside the box (or fell off the table)."""
    if world.object_pose(name)[0][2] < FLOOR:
        return True
    return not over_box(world, name) and at_rest(world, name, robot)


def build_world(rng: np.random.Generator, seed: int,
                contents: Sequence[Mapping[str, Any]] | None = None) -> World:
    """The table, the box and its contents (default: random_contents), dropped in, settled."""
    world = World({"surface": SURFACE, "obstacles": walls()}, seed=seed)
    c = world.client
    for spec in random_contents(rng) if contents is None else contents:
        body = world.add_body(spec)
        world.objects[spec["name"]] = body
        lo, _ = c.getAABB(body)
        pos, orn = c.getBasePositionAndOrientation(body)
        c.resetBasePositionAndOrientation(body, [pos[0], pos[1], pos[2] - lo[2] + 0.003], orn)
    idle(world, 1.0)
    return world


# -- attempts as ASMs ----------------------------------------------------------------------
def _state(name: str, kind: str, **params: Any) -> dict[str, Any]:
    return {"name": name, "type": kind, **params}


def _tr(origin: str, destination: str, *events: Any) -> dict[str, Any]:
    return {"origin": origin, "destination": destination,
            "events": [e if isinstance(e, dict) else {"type": e} for e in events]}


def _timeout(s: float) -> dict[str, Any]:
    return {"type": "timeout", "duration": s}


def _failed(states: Sequence[Mapping[str, Any]], end: str = "fail_end") -> list[dict[str, Any]]:
    """A primitive that fails ends the attempt at once (the `failure` event, to `end`), instead
    of its state waiting for its timeout with the arm still."""
    return [_tr(s["name"], end, "failure") for s in states
            if s["type"] not in ("success", "failure") and s["name"] != end]


def _let_go() -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """A failed pick opens the hand before it ends: whatever the fingers still hold (a grasp
    that failed its lift, an object caught while closing) drops where the hand is, instead of
    riding into the next attempt."""
    state = _state("let_go", "release", distance=0.05)
    return state, [_tr("let_go", "fail_end", "success"), _tr("let_go", "fail_end", _timeout(10)),
                   _tr("let_go", "fail_end", "failure")]


def _env(x: float, y: float, z: float) -> dict[str, Any]:
    """The planner's estimate: an object somewhere below the approach point, grasped from above."""
    return {"surface": SURFACE, "objects": [
        {"name": "estimate", "shape": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1,
         "position": [x, y, z], "orientation": [0, 0, 0], "approach": [0, 0, -1]}],
        "obstacles": walls()}


def down(yaw: float = 0.0) -> list[float]:
    """A top grasp's roll, pitch, yaw: tool z down, tool x (the closing axis) at `yaw`."""
    return [DOWN_RPY[0], DOWN_RPY[1], float(yaw)]


def _moves(here: Sequence[float], x: float, y: float, yaw: float = 0.0, *,
           z: float = APPROACH_Z, shape: str = "open") -> list[dict[str, Any]]:
    (lx, ly, _), (hx, hy, _) = WORKSPACE  # straight up, kept inside the workspace
    up = [float(np.clip(here[0], lx, hx)), float(np.clip(here[1], ly, hy)), SAFE_Z]
    return [
        _state("retract", "move", movement="guarded", hand_shape=shape,
               path=[{"position": up}]),
        _state("approach", "move", movement="free", hand_shape=shape,
               path=[{"position": [x, y, z], "orientation": down(yaw)}]),
    ]


def pick_asm(here: Sequence[float], x: float, y: float, drop: Sequence[float],
             yaw: float = 0.0, size: float = PREGRASP) -> dict[str, Any]:
    """Fig. 14 as ASM data: retract, approach over (x, y) (the hand's closing axis at `yaw`),
    grasp (the preshape opened to `size` m between opposing pads), lift, transport out, place
    on the table (Eq. 4: down to contact) and release."""
    states = [*_moves(here, x, y, yaw),
              _state("grasp", "grasp", hand_shape=GRASP_SHAPE, object="estimate",
                     pregrasp_size=round(float(np.clip(size, PREGRASP_MIN, PREGRASP_MAX)), 4)),
              _state("lift", "transport", movement="guarded", path=[{"position": [x, y, SAFE_Z]}]),
              _state("transport", "transport", movement="guarded",
                     path=[{"position": [drop[0], drop[1], 0.18], "orientation": down(DROP_YAW)}]),
              _state("place", "place"),
              _state("release", "release", distance=0.05),
              _state("success_end", "success"), _state("fail_end", "failure")]
    let_go, trs = _let_go()
    states.append(let_go)
    trs += [_tr("retract", "approach", "success"), _tr("retract", "fail_end", _timeout(10)),
            _tr("approach", "grasp", "success"), _tr("approach", "fail_end", _timeout(15)),
            # no grasp_lost way out of the grasp: fingers closing on nothing are the robust
            # grasp's cue to reopen and retry over the contact it located (Fig. 4), and it
            # ends with `failure` itself when no retry is left
            _tr("grasp", "lift", "success", "grasp_stable"), _tr("grasp", "let_go", _timeout(40)),
            _tr("lift", "transport", "success", "grasp_stable"),
            _tr("lift", "let_go", "grasp_lost"), _tr("lift", "let_go", _timeout(10)),
            _tr("transport", "place", "success", "grasp_stable"),
            _tr("transport", "let_go", "grasp_lost"), _tr("transport", "let_go", _timeout(15)),
            _tr("place", "release", "success"), _tr("place", "let_go", _timeout(10)),
            _tr("release", "success_end", "success"), _tr("release", "fail_end", _timeout(10))]
    trs += _failed(states[2:6], "let_go") + _failed([*states[:2], states[6]])
    return {"name": "empty_box_pick", "initial": "retract", "environment": _env(x, y, 0.03),
            "states": states, "transitions": trs}


def approach_asm(here: Sequence[float], x: float, y: float, yaw: float = 0.0) -> dict[str, Any]:
    """Blind exploration's move to a probe point: retract, approach over (x, y), the hand in
    the probe's fist (PROBE_SHAPE), its tool x at `yaw` degrees."""
    states = [*_moves(here, x, y, yaw, shape=PROBE_SHAPE), _state("success_end", "success"),
              _state("fail_end", "failure")]
    trs = [_tr("retract", "approach", "success"), _tr("retract", "fail_end", _timeout(10)),
           _tr("approach", "success_end", "success"), _tr("approach", "fail_end", _timeout(15))]
    trs += _failed(states)
    return {"name": "empty_box_approach", "initial": "retract", "environment": _env(x, y, 0.03),
            "states": states, "transitions": trs}


def touch_asm(x: float, y: float) -> dict[str, Any]:
    """Blind exploration's probe: move down until contact (a `place`: Eq. 4 stops at the wrist
    force). Its own ASM, so the wrist wrench can be watched during the touch alone."""
    states = [_state("touch", "place", movement="guarded", force_threshold=PROBE_FORCE),
              _state("success_end", "success"), _state("fail_end", "failure")]
    trs = [_tr("touch", "success_end", "success"), _tr("touch", "fail_end", _timeout(10))]
    trs += _failed(states)
    return {"name": "empty_box_touch", "initial": "touch", "environment": _env(x, y, 0.03),
            "states": states, "transitions": trs}


def slide_asm(here: Sequence[float], x: float, y: float, top: float,
              target: Sequence[float]) -> dict[str, Any]:
    """Beyond the paper: free an object lying against a wall by sliding it (Eq. 6): approach
    over it with the hook hand, press on its top and drag it to `target`, lift."""
    z = top + SLIDE_CLEARANCE
    states = [*_moves(here, x, y, z=z, shape="hook"),
              _state("slide", "slide", hand_shape="hook", object="estimate",
                     path=[{"position": [target[0], target[1], top / 2]}],
                     force_range=[6.0, 12.0], velocity=0.05),
              _state("lift", "move", movement="guarded", path=[{"position": [
                  target[0], target[1], APPROACH_Z]}]),
              _state("success_end", "success"), _state("fail_end", "failure")]
    trs = [_tr("retract", "approach", "success"), _tr("retract", "fail_end", _timeout(10)),
           _tr("approach", "slide", "success"), _tr("approach", "fail_end", _timeout(15)),
           _tr("slide", "lift", "success"), _tr("slide", "fail_end", _timeout(20)),
           _tr("lift", "success_end", "success"), _tr("lift", "fail_end", _timeout(10))]
    trs += _failed(states)
    return {"name": "empty_box_slide", "initial": "retract", "environment": _env(x, y, top / 2),
            "states": states, "transitions": trs}


def drop_asm(here: Sequence[float], drop: Sequence[float]) -> dict[str, Any]:
    """What the hand still holds (its pads or encoders say so) taken out of the box: retract,
    carry to `drop` outside it, place on the table (Eq. 4) and release (Eq. 5). The hand keeps
    its shape on the way (the moves name none)."""
    states = [_state("retract", "move", movement="guarded", path=[{"position": [
                  *np.clip(here[:2], WORKSPACE[0][:2], WORKSPACE[1][:2]).tolist(), SAFE_Z]}]),
              _state("carry", "move", movement="free", path=[
                  {"position": [drop[0], drop[1], 0.18], "orientation": down(DROP_YAW)}]),
              _state("place", "place"), _state("release", "release", distance=0.05),
              _state("success_end", "success"), _state("fail_end", "failure")]
    trs = [_tr("retract", "carry", "success"), _tr("retract", "fail_end", _timeout(10)),
           _tr("carry", "place", "success"), _tr("carry", "fail_end", _timeout(15)),
           _tr("place", "release", "success"), _tr("place", "release", _timeout(10)),
           _tr("release", "success_end", "success"), _tr("release", "fail_end", _timeout(10))]
    trs += _failed([states[0], states[1], states[3]])
    trs.append(_tr("place", "release", "failure"))   # whatever stopped it: let go there
    return {"name": "empty_box_drop", "initial": "retract",
            "environment": _env(drop[0], drop[1], 0.03), "states": states, "transitions": trs}


def park_asm(here: Sequence[float]) -> dict[str, Any]:
    """Before a camera shot: retract and move the arm out of the camera's view of the box."""
    states = [*_moves(here, PARK[0], PARK[1])[:1],
              _state("park", "move", movement="free", hand_shape="open",
                     path=[{"position": list(PARK), "orientation": DOWN_RPY}]),
              _state("success_end", "success"), _state("fail_end", "failure")]
    trs = [_tr("retract", "park", "success"), _tr("retract", "fail_end", _timeout(10)),
           _tr("park", "success_end", "success"), _tr("park", "fail_end", _timeout(15))]
    trs += _failed(states)
    return {"name": "empty_box_park", "initial": "retract", "environment": _env(*PARK),
            "states": states, "transitions": trs}


def compile_data(data: Mapping[str, Any], target: str = "uji") -> dict[str, Any]:
    """Compile ASM plain data for `target`; ValueError listing the errors if it does not."""
    asm = Asm.from_data(dict(data), SpanTable(f"{data['name']}.yaml"))
    bundle, diags = compile_asm(asm, target, source=json.dumps(data, sort_keys=True).encode())
    if bundle is None:
        raise DiagnosticError([d for d in diags if d.level is Severity.ERROR] or diags)
    return bundle


class Rig:
    """One World and one UJI robot for a whole run; ASMs executed one after another in it."""

    def __init__(self, rng: np.random.Generator, seed: int,
                 contents: Sequence[Mapping[str, Any]] | None = None) -> None:
        self.world = build_world(rng, seed, contents)
        self.desc = description("uji")
        self.robot = Robot(self.world, self.desc)
        self.hardware = hardware_failure(self.desc)
        self.sim_budget = 90.0
        c, body = self.world.client, self.robot.id
        self.hand_links = [k for k in range(self.robot.flange_link + 1, c.getNumJoints(body))
                           if c.getCollisionShapeData(body, k)]   # past the flange: can touch
        # the probe's contact plane: the fist's lowest point, as far along tool z (down) as
        # tip_below_tool m (negative: behind the tool point)
        self.tip_below_tool = self.lowest_in(PROBE_SHAPE)
        defaults = self.desc["controllers"]
        self.feel_force = FEEL_SHARE * float(defaults["robust_grasp"]["defaults"]["contact_force"])
        self.pad_at_axis = self.closed_pad_offset() + float(
            defaults["transport"]["defaults"]["position_tolerance"])
        tool, orn = self.robot.tool_pose()
        sensor = self.robot.link_pose(self.robot.joint_index(self.desc["sensors"]["wrist_ft"][
            "joint"]))[0]
        rot = np.asarray(c.getMatrixFromQuaternion(orn)).reshape(3, 3)
        self.sensor_in_tool = rot.T @ (sensor - tool)  # the F/T origin, tool axes (kinematics)
        self.watching = False
        self.peak: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self.first: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self.feeling = False
        self.felt: tuple[np.ndarray, np.ndarray] | None = None
        self.world.add_post_step(self._watch)
        self.world.add_post_step(self._feel)

    def _posed(self, q: Sequence[float], measure: Callable[[], float]) -> float:
        """`measure()` with the fingers set to joint targets `q` (the hand's forward kinematics:
        Hand.set_fingers, read and restored before the first physics step, as the openings
        table does)."""
        hand = self.robot.hand
        saved = hand.finger_state()
        hand.set_fingers(q)   # the spread's mirror joint too (tests/sim/test_hand_reset.py)
        try:
            return measure()
        finally:
            hand.restore_fingers(saved)

    def lowest_in(self, shape: str) -> float:
        """How far (m, along the downward tool z) the hand's lowest point is from the tool point
        with the fingers set to `shape`."""
        c, body = self.world.client, self.robot.id

        def below() -> float:
            lowest = min(c.getAABB(body, k)[0][2] for k in self.hand_links)
            return float(self.robot.tool_pose()[0][2] - lowest)

        return self._posed(self.robot.hand.shape_targets(shape), below)

    def closed_pad_offset(self) -> float:
        """How far (m) off the tool axis along the closing axis (tool x) the pads' origins
        (`Hand.pad_point`: a pad of one link, every shipped one, its origin) are,
        furthest, with the fingers at GRASP_SHAPE less REACHED on each proximal joint: where a
        grasp that closed on nothing leaves them (the comment at REACHED)."""
        hand = self.robot.hand
        q = np.array(hand.shape_targets(GRASP_SHAPE), float)
        proximal = {int(f.proximal) for f in hand.fingers}
        for i, j in enumerate(hand.joints):
            if int(j) in proximal:
                q[i] -= REACHED * np.sign(q[i])

        def offset() -> float:
            tool, rot = self.robot.tool_pose()[0], self.robot.tool_rotation()
            return max(abs(float((hand.pad_point(group) - tool) @ rot[:, 0]))
                       for group in hand.pad_groups if group)

        return self._posed(q, offset)

    def shape_hand(self, shape: str, tolerance: float = 0.03, timeout: float = 3.0) -> bool:
        """Hold the arm still until the finger encoders read `shape` (within `tolerance` rad;
        a closing finger stops 0.01 rad short of its goal) or `timeout` s passed: a move's
        hand_shape only commands the fingers, and the BH8-282 closes its fist in about 2.5 s
        (2.44 rad at the firmware's 1 rad/s), longer than a short move between two probes."""
        hand = self.robot.hand
        target = hand.shape_targets(shape)
        self.robot.hold_position()
        for _ in range(round(timeout / 0.05)):
            if float(np.max(np.abs(hand.finger_positions() - target))) <= tolerance:
                return True
            idle(self.world, 0.05)
        return False

    def _watch(self) -> None:
        """While watching: keep the wrist reading of largest force, with the tool pose then,
        and the first reading of PROBE_FORCE or more (the touch that stops a probe: a light
        object it meets first may give way, and the fist then presses the bottom harder)."""
        if not self.watching:
            return
        wrench = self.robot.wrist_wrench()
        if wrench is None:
            return
        force = float(np.linalg.norm(wrench[:3]))
        peak = self.peak is None or force > np.linalg.norm(self.peak[0][:3])
        first = self.first is None and force >= PROBE_FORCE
        if peak or first:
            pos, orn = self.robot.tool_pose()
            reading = (np.array(wrench), np.array(pos), np.array(orn))
            self.peak = reading if peak else self.peak
            self.first = reading if first else self.first

    def _feel(self) -> None:
        """While feeling (every FEEL_EVERY physics steps): the last pad contact with an object
        in the box, by the tactile pads and the hand's forward kinematics only: a pad inside
        the box's walls (one over a wall's top or outside touches the wall, or an object in
        the hand on its way out) and below APPROACH_Z (the height the picks come down from,
        above every object in the box: a pad higher up touches an object in the hand as it
        lifts, not one lying in the box) whose force across the approach is at least
        `feel_force`, more than `pad_at_axis` off the tool axis along the closing axis (not
        closed on nothing). Kept as `self.felt`: the pad's point (task frame) and the unit
        direction (x, y) of the force on it (away from the object)."""
        if not self.feeling or self.world.tick % FEEL_EVERY:
            return
        vectors = self.robot.pad_force_vectors()
        tool, rot = self.robot.tool_pose()[0], self.robot.tool_rotation()
        hand = self.robot.hand
        for name, group in zip(hand.pad_names, hand.pad_groups, strict=True):
            if name is None or not group or name not in vectors:
                continue
            v = vectors[name]
            across = v - (v @ rot[:, 2]) * rot[:, 2]
            if float(np.linalg.norm(across)) < self.feel_force:
                continue
            point = hand.pad_point(group)  # a pad of one link: its origin (Hand.pad_point)
            if abs(float((point - tool) @ rot[:, 0])) <= self.pad_at_axis or not inside(point) \
                    or point[2] > APPROACH_Z:
                continue
            self.felt = (np.array(point), across[:2] / float(np.linalg.norm(across[:2])))

    def execute(self, data: Mapping[str, Any], *, watch: bool = False,
                feel: bool = False) -> dict[str, Any]:
        """Compile and run one ASM from where the world is now; a short trace of it. With
        `watch`, `self.peak` is the wrist reading of largest force during it and `self.first`
        the first of PROBE_FORCE or more, each with the tool pose then (or None). With `feel`,
        `self.felt` is the last pad contact with an object during it (`_feel`), or None."""
        bundle = compile_data(data)
        run = Execution(self.world, self.robot, bundle["fsm"],
                        max_time=self.world.time + self.sim_budget, injections=[],
                        hardware=self.hardware)
        self.watching, self.peak, self.first = watch, None, None
        self.feeling, self.felt = feel, None
        try:
            run.execute()
        finally:
            self.watching = self.feeling = False
        return {"outcome": run.outcome, "final_state": run.visits[-1]["state"],
                "visited": [v["state"] for v in run.visits], "reason": run.reason,
                "notes": [v["notes"][-1][:140] for v in run.visits if v["notes"]],
                "tool": [round(float(v), 3) for v in self.here()]}

    def holding(self) -> bool:
        """Whether the hand still holds something, by its own sensors: a pad feels a contact
        (`stop_force`), or the hand was told to open and its encoders do not get there."""
        hand = self.robot.hand
        if any(hand.finger_contacts()):
            return True
        return hand.shape == "open" and not self.shape_hand("open")

    def here(self) -> np.ndarray:
        return self.robot.tool_pose()[0]

    def remaining(self, settle: float = 1.0) -> list[str]:
        """The referee's count: the objects not resting outside the box, after letting the
        world settle for up to `settle` s (a dropped object still falling is not yet removed)."""
        names = list(self.world.objects)
        for _ in range(round(settle / 0.1)):
            if all(at_rest(self.world, n) for n in names):
                break
            idle(self.world, 0.1)
        return [n for n in names if not removed(self.world, n, self.robot.id)]
