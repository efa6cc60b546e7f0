"""Lowering: an object's approach poses, for the factory (params.py): the tool orientation and
roll about the approach, the grasp point (raised for side grasps whose wrist would reach the
surface), the stand-off along the approach (shortened where the arm reaches only a nearer one),
and the kinematic check of side and tilted approaches (MPC503) with the approaches that do reach.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from mpc.asm.model import EnvObject
from mpc.diagnostics import PADS_MISS, UNREACHABLE_APPROACH, Diagnostic
from mpc.lower import geometry

if TYPE_CHECKING:
    from mpc.lower.params import Build

PALM_CLEARANCE = 0.005  # m: the palm's gap to the object's near face at the deepest stand-off
# m: how far past an object's near face a closing hand's fingertips reach at least (the
# object's centre when that is nearer; tips_in): the overlap of pad and object side a grasp
# needs, three times the arms' 5 mm position tolerance, so that a hand stopping 5 mm short
# still has 1 cm of its pads on the side. It is a need of the grasp, not a property of a hand,
# so one figure holds for every robot whose pads are at least that long along the approach;
# a shorter pad overlaps the side by its own length at most (`pad_reach`: the model's pad
# boxes along tool z, open: Panda 61.7 mm (its finger mesh is the pad), Melfa 40 mm, iiwa
# 60 mm, uji 45 mm; every shipped robot keeps 1.5 cm)
PAD_REACH = 0.015
# (the arm's position tolerance, 5 mm, so a settled approach never presses the palm on it)
# m: a shortened side stand-off (`reachable_stand_off`) is searched this far apart, and keeps
# the open hand this far from the object: 2 cm, four times the arms' 5 mm position tolerance,
# so that the free move's arrival never touches the object
STAND_OFF_STEP = 0.01
STAND_OFF_CLEARANCE = 0.02


def reachable_stand_off(b: Build, obj: EnvObject, centre: list[float], quat: list[float],
                         distance: float) -> float:
    """The primitive's stand-off `distance` (m), or for a side or tilted approach whose
    stand-off the arm cannot reach while it reaches the grasp pose, the farthest stand-off it
    reaches, STAND_OFF_STEP apart, down to the nearest at which the open hand still clears the
    object (`open_hand_clear`). The melfa reaches side_bottle_from_mx's bottle from 10 cm, not
    the default 12 cm: the stand-off is the author's only where the state gives `distance`
    (MPC503 says so then)."""
    if not b.kinematic or geometry.from_above(obj.approach):
        return distance
    from mpc.lower import reach

    def pose(d: float) -> list[float]:
        return geometry.stand_off(centre, obj.approach, palm_clear(b, obj, d))

    if reach.reachable(b.embodiment, pose(distance), quat) or not reach.reachable(
            b.embodiment, centre, quat):
        return distance
    nearest = open_hand_clear(b, obj)
    d = distance - STAND_OFF_STEP
    while d >= nearest - 1e-9:
        if reach.reachable(b.embodiment, pose(d), quat):
            return round(d, 9)
        d -= STAND_OFF_STEP
    return distance


def open_hand_clear(b: Build, obj: EnvObject) -> float:
    """The nearest stand-off (m, tool point to the object's centre along the approach) at which
    the open hand clears the object by STAND_OFF_CLEARANCE: the object's half extent along the
    approach plus how far the open hand reaches ahead of the tool point (its links' boxes,
    tool z; the fingertips pass the tool point by about a pad's half height)."""
    from mpc.lower import reach

    half = geometry.extent_along(obj.shape, obj.data.get("size") or (), obj.orientation[2],
                                 obj.approach, obj.orientation) or 0.0
    boxes = reach.hand_boxes(b.embodiment, "open")
    ahead = max((float(high[2]) for _, high in boxes), default=0.0)
    return half + max(ahead, 0.0) + STAND_OFF_CLEARANCE


def palm_clear(b: Build, obj: EnvObject, distance: float) -> float:
    """`distance`, or more when the palm would reach the object: the tool point may come no
    nearer the object's centre than the object's half extent along the approach less the hand's
    `palm_depth` (palm face to tool point; or less the depth of a finger link that closes
    between the pads, `finger_depth`, where that is nearer), plus PALM_CLEARANCE. A stand-off
    measured from the centre alone let the Panda's palm press a 12 cm can into the table and
    tip it over."""
    depth = b.embodiment.data["hand"].get("palm_depth")
    half = geometry.extent_along(obj.shape, obj.data.get("size") or (), obj.orientation[2],
                                 obj.approach, obj.orientation)
    if depth is None or half is None:
        return distance
    finger = finger_depth(b, obj)
    if finger is not None:
        depth = min(float(depth), finger)
    return round(max(distance, half - float(depth) + PALM_CLEARANCE), 9)


def finger_depth(b: Build, obj: EnvObject) -> float | None:
    """How far (m) behind the tool point the object's near face may come (its half extent
    along the approach from its grasp point, as `palm_clear` counts it) before the fingers'
    links other than the pads meet the object while the jaws close onto it (None when no such
    link limits the grasp, without the model or the object's width, or for a hand that is not
    parallel jaws): reach.fingers_clear, with the hand closing from the state's open shape to
    its grasp shape (`grasp_fraction`) until both pads touch, finds the nearest stand-off at
    which those links (each finger's joints' links and those below them, less its pad's rigid
    group) stay PALM_CLEARANCE (the arm's 5 mm position tolerance) clear of the object's own
    collision shape: a box's, cylinder's or sphere's, and a mesh's model (its convex hull),
    not its bounding box. Such a link meets the object's near face before the pads meet its
    sides: the iiwa's WSG-50 finger bases come inside the tips' faces behind the tool point,
    and from above a 16 cm box they closed on its top edges, the pads (the tips) 2 cm apart
    from its faces and reading nothing: 'no stable grasp'. Their boxes overlapping the
    object's width (their axis-aligned bounds) put the 9.2 cm random_urdfs/012 blob's top
    (its bounding box's) 3.2 cm behind the tool point, and grasped it 2.3 mm higher, no longer
    held; the blob's shape lies below the bases' slanted links where its box's top edges
    would be."""
    if not b.kinematic or b.embodiment.data["hand"].get("kind") != "parallel":
        return None
    depth = b.embodiment.data["hand"].get("palm_depth")
    half = geometry.extent_along(obj.shape, obj.data.get("size") or (), obj.orientation[2],
                                 obj.approach, obj.orientation)
    found = grasp_fraction(b, obj)
    solid = _solid(obj)
    if found is None or depth is None or half is None or solid is None:
        return None
    from mpc.lower import reach
    from mpc.sim.world.world import pb, quat_from_degrees

    start, end, _, _ = found
    centre = geometry.vec(obj.position)
    quat, _ = grasp_orientation(b, obj, centre)
    origin, orientation = centre, obj.orientation
    placed = obj.data.get("mesh_origin")  # a mesh planned as its box (translator.boxed_meshes)
    if solid[0] == "mesh" and placed:
        origin, orientation = placed["position"], placed["orientation"]
    inverse = pb.invertTransform(centre, quat)
    offset, turn = pb.multiplyTransforms(*inverse, list(origin), quat_from_degrees(orientation))
    low = half - float(depth) + PALM_CLEARANCE  # the palm's own limit
    s = reach.fingers_clear(b.embodiment, start, end, solid, offset, turn, low,
                            half + reach.SEARCH, PALM_CLEARANCE)
    return None if s is None else round(half - s + PALM_CLEARANCE, 6)


def check_pads(b: Build, obj: EnvObject) -> None:
    """MPC351 when, from the grasp point (the close stand-off `grasp_point` puts the tool at:
    `tips_in`, held back by `palm_clear`), the pads of parallel jaws would no longer close on
    the object were the arm to stop PALM_CLEARANCE (its 5 mm position tolerance) short along
    the approach: with the object that much farther, the closing hand's pads do not both
    touch its own shape before another finger link does (reach.first_touch, the robot
    model). `tips_in` aims the pads PAD_REACH (1.5 cm) past the object's extent along the
    approach, but the palm or the finger links may hold the tool back, and on a tilted
    approach that extent is an edge the pads do not cover: the iiwa at a 16 cm box along
    `0.707 0 -0.707`, held 5.25 cm before its centre by check10's finger-base rule (tips_in:
    2 cm), reached it with its tips' corners only and lifted it 1 mm. The shipped grasps that
    lift keep at least 7 mm (the iiwa's at random_urdfs/012, 8 mm at the 2 cm cube, whose
    tips swing 15.5 mm past the tool point at most). Nothing for other hands, without the
    model or the object's shape."""
    if not b.kinematic or b.embodiment.data["hand"].get("kind") != "parallel":
        return
    found = grasp_fraction(b, obj)
    solid = _solid(obj)
    if found is None or solid is None:
        return
    from mpc.lower import reach
    from mpc.sim.world.world import pb, quat_from_degrees

    start, end, _, _ = found
    move = b.embodiment.primitive("move") or {}
    distance = palm_clear(b, obj, tips_in(b, obj, float((move.get("stand_off") or {}).get(
        "guarded", 0.0))))
    centre, quat = grasp_pose(b, obj)
    origin, orientation = geometry.vec(obj.position), obj.orientation
    placed = obj.data.get("mesh_origin")
    if solid[0] == "mesh" and placed:
        origin, orientation = placed["position"], placed["orientation"]
    offset, turn = pb.multiplyTransforms(*pb.invertTransform(centre, quat), list(origin),
                                         quat_from_degrees(orientation))
    need = PALM_CLEARANCE

    def lands(short: float) -> bool:
        return reach.first_touch(b.embodiment, start, end, solid, offset, turn,
                                 distance + short) in ("pads", None)

    if need <= 0.0 or lands(need):
        return
    reached = next((k * 0.001 for k in range(int(need * 1000), -1, -1) if lands(k * 0.001)),
                   None)  # the most it reaches, to the millimetre
    at = ", ".join(f"{v:g}" for v in geometry.stand_off(centre, obj.approach, distance))
    along = ", ".join(f"{v:g}" for v in obj.approach)
    how = ("would not close on it at all" if reached is None else
           f"would reach only {reached * 1000:.0f} mm onto it")
    b.diagnostics.append(Diagnostic(
        PADS_MISS,
        f"in {b.where}, {b.embodiment.name}'s pads {how} from the grasp point ({at}) along the "
        f"approach ({along}) of '{obj.name}' (the robot model closing onto its shape), less "
        f"than the arm's {need * 1000:.0f} mm position tolerance: the palm or the finger links "
        "keep the tool back",
        obj.span,
        f"give '{obj.name}' an approach along which the pads reach farther onto it (from "
        "above, `0 0 -1`, or a horizontal one), or compile for a robot whose fingers reach "
        "deeper (`mpc targets --task FILE`)"))


def _solid(obj: EnvObject) -> tuple | None:
    """The object's collision shape for reach.fingers_clear: ("box", half extents),
    ("cylinder", radius, height), ("sphere", radius) or a mesh's ("mesh", its URDF's path,
    scale); None for a shape without its size or a mesh whose model is not found."""
    size = [float(v) for v in obj.data.get("size") or ()]
    mesh = obj.data.get("mesh")
    if mesh is not None and obj.data.get("mesh_origin"):
        from mpc.sim.world.scene import SceneError, mesh_path

        try:
            return ("mesh", mesh_path(str(mesh)), float(obj.data.get("scale", 1.0)))
        except SceneError:
            return None
    if obj.shape == "box" and len(size) >= 3:
        return ("box", *(round(0.5 * v, 9) for v in size[:3]))
    if obj.shape == "cylinder" and len(size) >= 2:
        return ("cylinder", size[0], size[1])
    if obj.shape == "sphere" and size:
        return ("sphere", size[0])
    return None


def tips_in(b: Build, obj: EnvObject, distance: float) -> float:
    """A close stand-off (`distance` from the object's centre along its approach: the guarded
    one the grasp closes at), shortened so the open hand's fingertips reach past the object's
    near face by PAD_REACH (`pad_reach`: no more than the pads' length) or to its centre,
    whichever is nearer, where they stay
    PALM_CLEARANCE clear of the surface (from above). The tips' reach beyond the tool point
    is the model's (the open hand's link boxes in the tool frame, `reach.hand_boxes`: Panda
    11 mm, iiwa 3 mm, uji 2 mm, Melfa 25 mm; for the surface's clearance the closing hand's
    where deeper, `closing_tip`: the iiwa's 15.5 mm at a 2 cm cube, whose tips went into the
    table): at the 2 cm stand-off a 2 cm cube lay below the
    Panda's and the iiwa's pads and they closed on nothing or on its edge. Never farther than
    `distance`, except from above where `distance` itself would take the closing tips within
    PALM_CLEARANCE of the surface; unchanged without the model (an ASM that describes no
    objects) or a size."""
    half = geometry.extent_along(obj.shape, obj.data.get("size") or (), obj.orientation[2],
                                 obj.approach, obj.orientation)
    if not b.kinematic or half is None:
        return distance
    from mpc.lower import reach

    boxes = reach.hand_boxes(b.embodiment, "open")
    if not boxes:
        return distance
    # the pads reach at least `overlap` past the face with the open hand's tips (a closing
    # hand's that swing deeper reach farther), and the deepest the tips go while closing stays
    # clear of the surface
    tip = max(high[2] for _, high in boxes)
    lowest = max([tip, *closing_tip(b, obj)])
    overlap = pad_reach(b)
    deepest = half + tip - min(half, overlap)
    if geometry.from_above(obj.approach):  # past the centre, down to the surface's clearance
        deepest = half + tip - overlap
        surface = float((b.environment.surface or {}).get("height", 0.0))
        # tool height = centre + d |a_z|; the tips are `lowest` below it along the approach
        a_z = abs(float(obj.approach[2]))
        floor = (surface + PALM_CLEARANCE + lowest * a_z - float(obj.position[2])) / a_z
        # the surface wins over `distance` too: a hand whose tips swing deeper as they close
        # than the guarded stand-off allows (r2d2's pincers on the xArm6: 33 mm past the tool
        # point closing, 25 mm open) would otherwise press them into the table at a 2 cm cube
        return round(max(min(distance, deepest), floor), 9)
    return round(min(distance, deepest), 9)


CLOSE_STEPS = 20  # the close from open to closed is followed at this many hand shapes


def closing_tip(b: Build, obj: EnvObject) -> list[float]:
    """How far (m) past the tool point the fingertips reach at most while the open hand
    closes up to `obj` ([] without the model or the object's width): the hand's link boxes
    (tool z) at CLOSE_STEPS shapes from the preshape the state's hand is open in to the
    grasp shape it closes into (jaws.open_shape; `open` to `closed`), up to the first whose
    pads are
    no farther apart along the closing axis than the object's narrowest horizontal extent
    (the width it is grasped across from above; from the side its extent across the
    approach). Jaws on prismatic joints keep their depth; fingers on revolute joints swing
    ahead as they close: the iiwa's WSG-50 tips pass the tool point by 3 mm open and by
    15.5 mm at a 2 cm cube's faces, which put them into the table below the tool point that
    the open hand's 3 mm had kept 5 mm above it (tests/sim/tasks/small_cube.yaml)."""
    from mpc.lower import reach

    found = grasp_fraction(b, obj)
    if found is None:
        return []
    start, end, last, _ = found
    out = []
    for k in range(CLOSE_STEPS + 1):
        f = k / CLOSE_STEPS
        if f > last + 1e-12:
            break
        boxes = reach.hand_boxes(b.embodiment, start, end, f)
        if not boxes:
            return out
        out.append(max(high[2] for _, high in boxes))
    return out


def grasp_fraction(b: Build, obj: EnvObject) -> tuple[str, str, float, float] | None:
    """The close from the preshape the state's hand is open in to the grasp shape it closes
    into (jaws.open_shape; `open` to `closed`) followed at CLOSE_STEPS shapes up to the first
    whose pads are no farther apart along the closing axis than the object's narrowest
    horizontal extent (the width it is grasped across from above; from the side its extent
    across the approach): (start shape, end shape, that fraction, the width), the last
    fraction where the pads never get that near; None without the object's width."""
    from mpc.lower import jaws, opening

    up = (0.0, 0.0, 1.0)
    if geometry.from_above(obj.approach):
        yaw = geometry._yaw_axis(obj.orientation[2])
        widths = [opening.extent_across(obj, d) for d in (yaw, geometry._cross(up, yaw))]
    else:
        widths = [opening.extent_across(obj, geometry._cross(up, obj.approach))]
    known = [w for w in widths if w is not None]
    if not known:
        return None
    width = min(known)
    start = jaws.open_shape(b) or "open"
    end = (jaws._resolve(b.embodiment, start.removesuffix("_preshape"))
           if start.endswith("_preshape") else "closed") or "closed"
    f = 1.0
    for k in range(CLOSE_STEPS + 1):
        gap = opening.opening(b.embodiment, start, end, k / CLOSE_STEPS)
        if gap is None or gap <= width:
            f = k / CLOSE_STEPS
            break
    return start, end, f, width


def pad_reach(b: Build) -> float:
    """PAD_REACH, or the hand's pad length along the approach (tool z) when that is shorter:
    of the open hand's pads in the model (`reach.pad_boxes`), the shortest; PAD_REACH without
    the model or pads."""
    from mpc.lower import reach

    boxes = reach.pad_boxes(b.embodiment, "open").values()
    lengths = [float(high[2]) - float(low[2]) for low, high in boxes]
    return min([PAD_REACH, *lengths])


def grasp_pose(b: Build, obj: EnvObject) -> tuple[list[float], list[float]]:
    """Where the tool point grasps `obj` and the tool orientation for approaching it
    (geometry.grasp_orientations: the roll about the approach axis), the wrist's half turn
    chosen at the grasp pose itself so that every stand-off of the object agrees. From the side
    the grasp point is raised above the object's centre where the wrist or the hand would
    otherwise reach into the surface (`side_lift`). Where the ASM describes other solids, the
    roll is the one whose open hand clears them (jaws.pick)."""
    centre = geometry.vec(obj.position)
    quat, side = grasp_orientation(b, obj, centre)
    if b.kinematic and (b.environment.obstacles or len(b.environment.objects) > 1):
        from mpc.lower import jaws

        free = float(((b.embodiment.primitive("move") or {}).get("stand_off") or {}).get(
            "free", 0.12))
        quat = jaws.pick(b, obj, centre, quat, palm_clear(b, obj, free)) or quat
    if side:
        centre[2] = round(centre[2] + side_lift(b, obj, centre, quat), 9)
    return centre, quat


def grasp_orientation(b: Build, obj: EnvObject,
                       centre: list[float]) -> tuple[list[float], bool]:
    """The default tool orientation for grasping `obj` at `centre` (geometry.grasp_orientations,
    the wrist's comfortable half turn for side grasps) and whether it is a side or tilted grasp
    (the kinematic checks look at those). The hand's `closing_axis`, or the one the lowering
    hook gives this object (Build.closing_axis)."""
    axis = b.closing_axis or b.embodiment.data["hand"].get("closing_axis") or (0.0, 1.0, 0.0)
    extents = geometry.horizontal_extents(obj.shape, obj.data.get("size") or (),
                                           obj.orientation)
    candidates = geometry.grasp_orientations(obj.approach, obj.orientation[2], extents, axis)
    if not b.kinematic or geometry.vertical(obj.approach):
        # straight down the workspace box is the reach (the descriptions' boxes are the
        # tool-down reach), and a quarter-turned roll either way is as comfortable: no model
        # to load. A tilted approach from above closes horizontally like a side one (both
        # wrist half turns, the comfortable one kept) and is checked (check_reach), not raised
        return candidates[0], False
    from mpc.lower import reach  # loads the robot model (PyBullet DIRECT), once per description

    quat = reach.comfortable(b.embodiment, centre, candidates)
    return quat, not geometry.from_above(obj.approach)


def side_lift(b: Build, obj: EnvObject, centre: list[float], quat: list[float]) -> float:
    """How far (m) to raise a side grasp above the object's centre so that the wrist and hand
    clear the surface by PALM_CLEARANCE at the grasp pose and at the move's free stand-off
    (reach.clearance: the arm's collision shapes at its IK solution), at most a quarter of the
    object's height (the pads stay on its upper half). The iiwa's wrist link reached 1.5 cm
    into the table at a 15 cm bottle's centre and its approach stopped there."""
    from mpc.lower import reach

    surface = float((b.environment.surface or {}).get("height", 0.0))
    free = float(((b.embodiment.primitive("move") or {}).get("stand_off") or {}).get("free", 0.12))
    poses = (centre, geometry.stand_off(centre, obj.approach, palm_clear(b, obj, free)))
    gaps = [g for g in (reach.clearance(b.embodiment, p, quat, surface) for p in poses)
            if g is not None]
    half = geometry.extent_along(obj.shape, obj.data.get("size") or (), obj.orientation[2],
                                 (0.0, 0.0, 1.0), obj.orientation)
    if not gaps or half is None:
        return 0.0
    return max(0.0, min(PALM_CLEARANCE - min(gaps), 0.5 * half))


def check_reach(b: Build, obj: EnvObject, position: list[float], centre: list[float],
                quat: list[float]) -> None:
    """MPC503 when the arm cannot reach the grasp pose or the stand-off of a side or tilted
    approach (from above the workspace box is the reach check): the grasp pose first (no
    stand-off helps then), and the help names the approaches that do reach the object."""
    # a tilted approach from above too: at 45 degrees the iiwa found no IK solution and the
    # Panda's hand reached 8 mm into the table, both silently, at run time
    if not b.kinematic or geometry.vertical(obj.approach):
        return
    from mpc.lower import reach

    along = ", ".join(f"{v:g}" for v in obj.approach)
    for where, pose in (("grasp", centre), ("stand-off", position)):
        if reach.reachable(b.embodiment, pose, quat):
            continue
        at = ", ".join(f"{v:g}" for v in pose)
        own = where == "stand-off" and b.state.params.get("distance") is not None
        hint = ("shorten the state's `distance`: the arm reaches the grasp pose" if own
                else _reach_hint(b, obj))
        b.diagnostics.append(Diagnostic(
            UNREACHABLE_APPROACH,
            f"{b.embodiment.name} cannot reach the {where} pose of {b.where} at ({at}) with "
            f"the tool along the approach ({along}) of '{obj.name}'", b.state.span, hint))
        return
    gap = surface_gap(b, (close_pose(b, obj, centre), position), quat)
    if gap is not None and gap < 0.0:
        at = ", ".join(f"{v:g}" for v in centre)
        b.diagnostics.append(Diagnostic(
            UNREACHABLE_APPROACH,
            f"{b.embodiment.name}'s wrist or hand would reach {-gap * 1000:.0f} mm into the "
            f"surface along the approach ({along}) of '{obj.name}' in {b.where}, even turned "
            f"as far as the move's orientation_tolerance lets it settle, with the grasp "
            f"at ({at})" + ("" if geometry.from_above(obj.approach) else
                            ", raised the most a side grasp is (a quarter of the object's height)"),
            b.state.span, _reach_hint(b, obj)))


def close_pose(b: Build, obj: EnvObject, centre: list[float]) -> list[float]:
    """The deepest the tool goes towards the grasp point `centre` along the approach: the
    close (`guarded`) stand-off a grasp closes at (`tips_in`, `palm_clear`)."""
    move = b.embodiment.primitive("move") or {}
    guarded = float((move.get("stand_off") or {}).get("guarded", 0.0))
    return geometry.stand_off(centre, obj.approach, palm_clear(b, obj, tips_in(b, obj, guarded)))


def surface_gap(b: Build, poses: Sequence[Sequence[float]], quat: Sequence[float]) -> float | None:
    """The least clearance (m) of the arm's wrist and hand above the surface over `poses` with
    the tool at `quat` (negative: into it), None when the model gives none. Each pose is a
    move's waypoint, reached once the tool is within the move's `orientation_tolerance` of it
    (the state's transport defaults): a wrist the surface turns the hand up by no more than
    that is no failure (reach.settled_clearance); without it, the gap at the pose itself
    (reach.clearance)."""
    from mpc.lower import reach

    surface = float((b.environment.surface or {}).get("height", 0.0))
    tolerance = b.defaults.get("orientation_tolerance")
    found = [reach.clearance(b.embodiment, p, quat, surface) if tolerance is None else
             reach.settled_clearance(b.embodiment, p, quat, surface, float(tolerance))
             for p in poses]
    gaps = [g for g in found if g is not None]
    return min(gaps) if gaps else None


SIDES, TOP = geometry.SIDES, geometry.TOP


def reaching_approaches(b: Build, obj: EnvObject) -> list[tuple[float, float, float]]:
    """The approaches (the four horizontal ones, then from above) along which the arm reaches
    `obj` where it is: from the side its grasp pose and a stand-off (reachable_stand_off: the
    primitive's free one or the farthest the arm reaches) by inverse kinematics; from above the
    object's centre inside the workspace box (the descriptions' boxes are the tool-down reach)."""
    from dataclasses import replace

    from mpc.lower import reach

    free = float(((b.embodiment.primitive("move") or {}).get("stand_off") or {}).get("free", 0.12))
    centre = geometry.vec(obj.position)
    out = []
    for a in SIDES:
        other = replace(obj, data={**obj.data, "approach": list(a)})
        quat, _ = grasp_orientation(b, other, centre)
        at = [*centre[:2], round(centre[2] + side_lift(b, other, centre, quat), 9)]
        d = reachable_stand_off(b, other, at, quat, free)
        stand = geometry.stand_off(at, a, palm_clear(b, other, d))
        if all(reach.reachable(b.embodiment, p, quat) for p in (at, stand)) and (
                surface_gap(b, (close_pose(b, other, at), stand), quat) or 0.0) >= 0.0:
            out.append(a)
    low, high = b.embodiment.workspace
    if not geometry.outside(centre, low, high):
        out.append(TOP)
    return [a for a in out if tuple(float(v) for v in obj.approach) != a]


def _reach_hint(b: Build, obj: EnvObject) -> str:
    """MPC503's help: the approaches that do reach the object, else to move it."""
    found = reaching_approaches(b, obj)
    if not found:
        return ("no side approach (along x or y) and no grasp from above reaches it there: move "
                f"'{obj.name}' nearer the robot (`mpc targets --task FILE` lists the robots that "
                "reach the task)")
    names = " or ".join(" ".join(f"{v:g}" for v in a) + (" (from above)" if a == TOP else "")
                        for a in found)
    return (f"give '{obj.name}' an approach the arm reaches there: {names}; or move it nearer "
            "the robot")
