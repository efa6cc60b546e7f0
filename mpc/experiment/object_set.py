"""A user's object set for `mpc experiment grasp --objects FILE.yaml`: checked before any trial.

The file is read and validated as a scene (`mpc.sim.world.scene.load`: MPC0xx, MPC701-704),
must hold at least one object (MPC701 at its `objects:` key), and each object must be one the
campaign's robot can grasp at all (MPC706 at the object), judged on the robot and hand model the
trials use (the campaign robot, `mpc.experiment.grasp.ROBOT`, loaded once in a DIRECT client;
the campaign hands its rig over as a `Rig`, so this module does not import the campaign's):

- pybullet loads it (a mesh URDF that fails to load would fail every trial);
- it is one rigid body: a URDF with a joint that moves (revolute, prismatic, continuous, ...:
  pybullet_data's `cartpole.urdf`) is parts that move against each other, not an object the
  trial's bounding box, pre-grasp pose and lift describe;
- the nominal pre-grasp pose above it (the tool `STANDOFF` above its highest point, as it
  stands on the table with its roll and pitch) has an inverse-kinematics solution: the trials
  place it at `PLACE`, so an unreachable one fails every trial as "unreachable";
- it fits between the pads: at the yaw where its bounding box is narrowest across the hand
  (yaws sampled every 5 degrees; the trials draw the yaw at random), its width plus
  `PREGRASP_MARGIN` a side is at most the widest opening between the hand's opposing pads
  (the hand's `open` shape, from which every preshape narrows: the hand's forward kinematics);
- its pads reach it: from the preshape opened to its width plus `PREGRASP_MARGIN` a side with
  the fingertips on the table (where the grasp's approach stops), the fingers close along their
  path (each finger's joints linearly from there to the grasp shape, as the hand's close does:
  `three_finger.Finger.coupled`); where the opposing pads first come within its width, their
  lowest point must be below its top, else they close over it (the BH8-282 model's pads,
  closing from a 5.4 cm preshape, are within 1 cm of each other 2.4 cm above the table: a 1 cm
  cube failed every trial "closed on nothing"); in every shape the campaign grasps with;
- its weight can be held: m g at most the friction the pads can give squeezing with every
  finger at `hand.max_force`, `len(fingers) x max_force x pad_friction x friction` (Coulomb;
  pybullet multiplies the two bodies' friction coefficients).

Each bound is what no controller can get past (the limit of the hand or arm), so an object it
refuses would fail every trial; an object it accepts may still be hard to grasp.
"""

from __future__ import annotations

import copy
import hashlib
import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from mpc.diagnostics import SCENE_SCHEMA, UNGRASPABLE_OBJECT, UNKNOWN_MESH, Diagnostic, Span
from mpc.sim.world.scene import MAX_BYTES, SceneError, _Where, validate
from mpc.strictload import SpanTable, load_yaml, read_bounded

GRAVITY = 9.81          # m/s^2
YAW_STEP_DEG = 5.0      # the narrowest width across the hand, sampled
PARKED = 2.0            # m: the checked bodies sit this far from the robot and each other
CLOSE_STEPS = 100       # the close's path sampled: 1/100 of it moves a BH8-282 fingertip < 1 mm


class Rig(NamedTuple):
    """What the checks need of the grasp campaign (mpc.experiment.grasp.object_rig): where a
    trial stands the object, its robot, the pre-grasp stand-off and pose, the bounding box."""

    place: Any            # (x, y) m: where every trial stands the object
    robot: str            # the campaign robot's name
    standoff: float       # m: the pre-grasp pose's height above the object's top
    bbox: Callable[..., Any]
    pregrasp: Callable[..., Any]
    description: Callable[[], dict[str, Any]]
    hand_shapes: tuple[str, ...] = ("cylindrical",)  # the grasps' shapes (the controllers' defaults)


# the sets already checked in this process, by file and content: the CLI checks a set before it
# makes OUT, and run_grasp (the library's one loader, grasp.load_objects) again, at no cost then
_CHECKED: dict[tuple[str, str], dict[str, dict[str, Any]]] = {}


def check_object_set(path: str | Path, rig: Rig) -> dict[str, dict[str, Any]]:
    """The validated scene's objects by name, or SceneError with every problem found (the
    campaign's loader, mpc.experiment.grasp.load_objects, passes its rig)."""
    file = str(path)
    raw = read_bounded(file, MAX_BYTES, "scene file")
    key = (file, hashlib.sha256(raw).hexdigest())
    if key not in _CHECKED:
        _CHECKED[key] = _check(file, raw, rig)
    return copy.deepcopy(_CHECKED[key])


def _check(file: str, raw: bytes, rig: Rig) -> dict[str, dict[str, Any]]:
    loaded = load_yaml(raw, file)
    where = _Where(file, loaded.spans)
    scene = validate(loaded.data, file, where=where)
    objects = scene.get("objects") or []
    if not objects:
        raw = loaded.data if isinstance(loaded.data, Mapping) else {}
        span = where.span(("objects",)) if "objects" in raw else Span.of_file(file)
        raise SceneError(Diagnostic(SCENE_SCHEMA, "the object set holds no objects", span,
                                    "list the objects to grasp under `objects:` (the scene "
                                    "format, docs/SCENES.md), e.g. `objects: [{name: box, shape: "
                                    "box, size: [0.05, 0.05, 0.1], mass: 0.15}]`"))
    problems = usability(objects, loaded.spans, rig)
    if problems:
        raise SceneError(problems)
    return {o["name"]: o for o in objects}


def _friction(spec: Mapping[str, Any]) -> float:
    from mpc.asm.defaults import DEFAULT_FRICTION

    return float(spec.get("friction", DEFAULT_FRICTION))


def usability(objects: list[dict[str, Any]], spans: SpanTable, rig: Rig) -> list[Diagnostic]:
    """MPC706 (or MPC704 for a mesh pybullet cannot load) for each object no trial can grasp."""
    PLACE, ROBOT, STANDOFF = rig.place, rig.robot, rig.standoff
    bbox, pregrasp, robot_description = rig.bbox, rig.pregrasp, rig.description
    from mpc.lower.params import PREGRASP_MARGIN
    from mpc.sim.robot.robot import Robot
    from mpc.sim.world.world import World

    desc = robot_description()
    hand = desc["hand"]
    out: list[Diagnostic] = []
    with World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0]}}, seed=0) as world:
        robot = Robot(world, desc, visuals=False)
        widest = _widest_opening(robot)
        grip = len(hand["fingers"]) * float(hand["max_force"]) * float(hand.get("pad_friction", 1.0))
        for i, spec in enumerate(objects):
            span = spans.at(("objects", i))
            name = spec["name"]
            try:
                body = world.add_body({**spec, "position": [PARKED * (i + 1), PARKED, 1.0]})
            except Exception as err:  # pybullet's own error: the message says why
                out.append(Diagnostic(UNKNOWN_MESH, f"object {name!r}: pybullet cannot load "
                                      f"it: {err}", span, "give a URDF pybullet loads"))
                continue
            moving = _moving_joints(world, body)
            if moving:
                out.append(Diagnostic(UNGRASPABLE_OBJECT, (
                    f"object {name!r} is articulated: its model has {len(moving)} joint"
                    f"{'s' if len(moving) != 1 else ''} that move ({', '.join(moving[:4])}"
                    f"{', ...' if len(moving) > 4 else ''}); the campaign grasps one rigid body"),
                    span, "give a URDF whose joints are all fixed (one rigid object), or another "
                    "object"))
                continue
            narrow, height = _narrowest(world, body, bbox)
            opening = narrow + 2 * PREGRASP_MARGIN
            if opening > widest + 1e-4:
                out.append(Diagnostic(UNGRASPABLE_OBJECT, (
                    f"object {name!r} is {narrow * 100:.1f} cm across at its narrowest, too wide "
                    f"for {ROBOT}'s hand: opened to {opening * 100:.1f} cm (it + "
                    f"{PREGRASP_MARGIN * 100:.0f} cm a side) against the pads' widest "
                    f"{widest * 100:.1f} cm"), span,
                    _mesh_scale_hint(spec, widest - 2 * PREGRASP_MARGIN) or
                    "sizes are in metres (a 5 cm box is size 0.05); give an object at most "
                    f"{(widest - 2 * PREGRASP_MARGIN) * 100:.1f} cm across one way"))
            weight = float(spec.get("mass", 0.1)) * GRAVITY
            hold = grip * _friction(spec)
            if weight > hold:
                out.append(Diagnostic(UNGRASPABLE_OBJECT, (
                    f"object {name!r} weighs {weight:.1f} N ({spec.get('mass', 0.1)} kg), more "
                    f"than {ROBOT}'s pads can hold by friction: {hold:.1f} N ("
                    f"{len(hand['fingers'])} fingers x {hand['max_force']} N x pad friction "
                    f"{hand.get('pad_friction', 1.0)} x friction {_friction(spec)})"), span,
                    "masses are in kilograms (150 g is mass 0.15); give a lighter object or a "
                    "higher friction"))
            top = height  # standing on the table (z = 0) at PLACE
            pos, quat = pregrasp(np.array([PLACE[0], PLACE[1], top / 2]), top, np.zeros(3),
                                 np.zeros(3))
            q = robot.ik(pos, quat)
            over = [] if q is None or opening > widest + 1e-4 else \
                [h for h in (_closing_height(world, robot, q, s, narrow, opening)
                             for s in rig.hand_shapes) if h is not None and h >= height]
            if q is not None and len(over) == len(rig.hand_shapes):
                taller = (f"give an object taller than {min(over) * 100:.1f} cm, or wider (the "
                          "pads stop on a wider object's sides lower down)")
                if spec.get("shape") == "mesh":
                    taller = (f"a mesh is sized by its scale (now {float(spec.get('scale', 1.0)):g}), "
                              f"not size: give a larger scale; or {taller}")
                out.append(Diagnostic(UNGRASPABLE_OBJECT, (
                    f"object {name!r} is {narrow * 100:.1f} cm across and {height * 100:.1f} cm "
                    f"tall: {ROBOT}'s fingertips, closing from their preshape on the table, come "
                    f"within {narrow * 100:.1f} cm of each other only {min(over) * 1000:.0f} mm "
                    "above it, over its top: the hand closes on nothing"), span, taller))
            if q is None:
                out.append(Diagnostic(UNGRASPABLE_OBJECT, (
                    f"object {name!r} stands {height * 100:.1f} cm tall: {ROBOT}'s arm cannot "
                    f"reach the pre-grasp pose {STANDOFF * 100:.0f} cm above it at "
                    f"({PLACE[0]}, {PLACE[1]}, {pos[2]:.2f}) m"), span,
                    _mesh_scale_hint(spec, None) or
                    "sizes are in metres (a 10 cm tall box is 0.10); give a shorter object"))
    return out


def _mesh_scale_hint(spec: Mapping[str, Any], fits: float | None) -> str | None:
    """For a mesh, whose size is its model's times `scale` (it has no `size`): say so and what
    fits (`fits`, m across, for a width; None for a height); None for a box, cylinder or
    sphere. The width is measured on pybullet's box of the scaled collision shape, which is
    not quite proportional to the scale, so no fitting scale is computed."""
    if spec.get("shape") != "mesh":
        return None
    scale = float(spec.get("scale", 1.0))
    what = "shorter" if fits is None else f"at most {fits * 100:.1f} cm across one way"
    return f"a mesh is sized by its scale (now {scale:g}), not size: give a smaller scale ({what})"


def _widest_opening(robot: Any) -> float:
    """The opposing pads' distance (m) with the hand in its `open` shape (forward kinematics;
    the finger joints are restored)."""
    hand = robot.hand
    saved = hand.finger_state()
    hand.set_fingers(hand.shapes["open"])   # with the spread's mirror joint (Hand.set_fingers)
    widest = float(hand.pad_opening())
    hand.restore_fingers(saved)
    return widest


def _closing_height(world: Any, robot: Any, q: Any, shape: str, width: float,
                    opening: float) -> float | None:
    """How high (m) above where they start the opposing pads' lowest point is when, closing
    from `shape`'s preshape opened to `opening`, they first come `width` apart (None if they
    never do); the arm at `q` (the pre-grasp pose: the hand's orientation of a trial)."""
    hand, c = robot.hand, world.client
    robot.reset(q)
    pre, grasp = hand.grasp_shapes(shape)
    try:
        start = np.asarray(hand.preshape_targets(pre, opening), dtype=float)
    except ValueError:  # a shape without pregrasp sizes: its own preshape
        start = np.asarray(hand.shape_targets(pre), dtype=float)
    goal = np.asarray(hand.shape_targets(grasp), dtype=float)
    pads = [link for group in hand.pad_groups for link in group]

    def at(x: float) -> tuple[float, float]:
        for j, v in zip(hand.joints, start + x * (goal - start), strict=True):
            c.resetJointState(robot.id, int(j), float(v))
        robot.invalidate()
        return float(hand.pad_opening()), min(c.getAABB(robot.id, link)[0][2] for link in pads)

    _, low0 = at(0.0)
    for x in np.linspace(0.0, 1.0, CLOSE_STEPS + 1):
        gap, low = at(float(x))
        if gap <= width:
            return low - low0
    return None


def _moving_joints(world: Any, body: int) -> list[str]:
    """The names (and pybullet types) of the body's joints that are not fixed."""
    import pybullet as pb

    c = world.client
    kinds = {pb.JOINT_REVOLUTE: "revolute", pb.JOINT_PRISMATIC: "prismatic",
             pb.JOINT_SPHERICAL: "spherical", pb.JOINT_PLANAR: "planar"}
    out = []
    for j in range(c.getNumJoints(body)):
        info = c.getJointInfo(body, j)
        if info[2] != pb.JOINT_FIXED:
            out.append(f"{info[1].decode('utf-8', 'replace')} ({kinds.get(info[2], 'moving')})")
    return out


def _narrowest(world: Any, body: int, bbox: Any) -> tuple[float, float]:
    """The smallest, over yaw, of the bounding box's larger horizontal extent (the width the
    campaign opens the hand to), and the height (m), keeping the body's roll and pitch."""
    c = world.client
    pos, orn = c.getBasePositionAndOrientation(body)
    narrow, height = math.inf, 0.0
    for k in range(int(180 / YAW_STEP_DEG)):
        turn = c.getQuaternionFromEuler([0.0, 0.0, math.radians(k * YAW_STEP_DEG)])
        _, q = c.multiplyTransforms([0, 0, 0], turn, [0, 0, 0], orn)
        c.resetBasePositionAndOrientation(body, pos, q)
        lo, hi = bbox(world, body)
        narrow = min(narrow, float(max(hi[0] - lo[0], hi[1] - lo[1])))
        height = float(hi[2] - lo[2])
    return narrow, height
