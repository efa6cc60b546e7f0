"""Simulation stage: what a robot model says about its own description (`mpc embodiment init`):
the arm chain, the hand and its fingertips, closing directions, the tool frame, the wrist F/T
joint, a base placement, the workspace and home, each found on the model loaded alone."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mpc.sim.robot.hands.parallel import path_lever
from mpc.sim.robot.probe import TOP_DOWN, Joint, Probe, Reach, rpy_degrees, snap_axis
from mpc.sim.world.world import pb

MIN_TRAVEL = 0.002        # m: a hand joint that changes the fingertip gap less does not close them
PALM_STEP = 0.001  # m: palm_depth's resolution (the slab's thickness and step)
PALM_REACH = 0.3  # m: how far behind the tool point palm_depth looks
TIP_MARGIN = 0.02         # m: the grasp centre lies this far back from the fingertips' ends
TASK_CENTRE = (0.2, 0.575)  # m, task frame: the middle of the shipped tasks' objects and waypoints
OPEN_GAP = 0.10          # m: open fingertips this much farther apart than closed (or fully open)
GRASP_WIDTH = 0.05       # m: the object width the tool frame is measured at (the default box's)
MAX_GRIP = 50.0          # N per pad: more than the shipped grasps ask for (grip_force 20 N)
HOME_HEIGHT = 0.35        # m: home puts the tool this high above the table (the shipped robots')


class InferError(ValueError):
    """The model cannot be described automatically: `what` is the code's key, `hint` the fix."""

    def __init__(self, what: str, message: str, hint: str, joint: str | None = None) -> None:
        super().__init__(message)
        self.what, self.hint, self.joint = what, hint, joint  # joint: the URDF joint at fault


@dataclass
class Hand:
    joints: list[str]
    actuated: list[str]
    pads: list[str]
    fingers: dict[str, dict[str, Any]]
    open: list[float]
    closed: list[float]
    couplings: list[dict[str, Any]] = field(default_factory=list)
    mimic: list[str] = field(default_factory=list)
    held: list[str] = field(default_factory=list)
    max_force: float = 20.0
    max_speed: float = 1.0
    levers: dict[str, float] = field(default_factory=dict)
    loops: list[dict[str, Any]] = field(default_factory=list)
    gap: tuple[float, float] = (0.0, 0.0)  # m between the pads: open, closed
    kind: str = "parallel"
    palm_depth: float | None = None  # m along tool z from the palm's face to the tool point
    fixed_below: dict[str, list[str]] = field(default_factory=dict)  # pad -> links fixed below it


@dataclass
class Inferred:
    arm: list[str]
    flange: str
    hand: Hand
    tool: dict[str, Any]
    wrist_ft: str
    base_position: list[float]
    base_orientation: list[float]
    workspace: tuple[list[float], list[float]]
    home: list[float]
    max_joint_velocity: list[float]
    notes: dict[str, str] = field(default_factory=dict)


# -- the arm ---------------------------------------------------------------------------------
def _moves(probe: Probe, joint: Joint) -> bool:
    return joint.movable or any(j.movable for j in probe.subtree(joint.index))


def find_arm(probe: Probe, hand: Sequence[str] | None) -> tuple[list[str], int]:
    """The arm's joints (base to wrist: the serial chain of movable joints until the tree
    branches into fingers, or until the first of `hand`) and its last link."""
    arm: list[str] = []
    link, last = -1, -1
    while True:
        branches = [j for j in probe.children(link) if _moves(probe, j)]
        if len(branches) != 1 or (hand and branches[0].name in hand):
            break
        joint = branches[0]
        link = joint.index
        if joint.movable:
            arm.append(joint.name)
            last = link
    if len(arm) < 3:
        raise InferError("arm", f"found {len(arm)} arm joints before the hand ({', '.join(arm) or 'none'})",
                         "name the hand's joints with --hand J1,J2,... (the arm is what lies above them)")
    return arm, last


def hand_joints(probe: Probe, flange: int, given: Sequence[str] | None) -> list[str]:
    if given:
        unknown = [n for n in given if n not in probe.by_name or not probe.by_name[n].movable]
        if unknown:
            movable = [j.name for j in probe.joints if j.movable]
            raise InferError("joint", f"--hand names '{unknown[0]}', which is not a movable joint "
                             "of the model", f"the movable joints are {', '.join(movable)}")
        return list(given)
    names = [j.name for j in probe.subtree(flange) if j.movable]
    if not names:
        raise InferError("hand", "the model has no movable joint after the arm's last joint",
                         "a robot needs a hand: add the gripper to the URDF, or name its joints "
                         "with --hand")
    return names


# -- the fingertips --------------------------------------------------------------------------
def _tips(probe: Probe, names: Sequence[str]) -> list[int]:
    """Links moved by a hand joint with no moving link below them (the fingertip candidates)."""
    moved: set[int] = set()
    for name in names:
        joint = probe.by_name[name]
        moved |= {joint.index} | {j.index for j in probe.subtree(joint.index)}
    return [k for k in sorted(moved)
            if not any(j.index in moved and j.movable for j in probe.subtree(k))
            and probe.joints[k].movable]


def _branch(probe: Probe, link: int, flange: int) -> str:
    """The first movable joint on the way from the flange down to `link`: its finger."""
    return next((j.name for j in probe.path(link, flange) if j.movable), "")


def choose_pads(probe: Probe, names: Sequence[str], flange: int) -> list[int]:
    """The two fingertips: of the moving leaf links on different branches, the pair farthest
    from the flange (a linkage's inner knuckles are leaves too, but shorter)."""
    tips = _tips(probe, names)
    origin = probe.frame(flange)[0]
    reach = {k: float(np.linalg.norm(probe.group_centre(k) - origin)) for k in tips}
    pairs = [(a, b) for a, b in itertools.combinations(tips, 2)
             if _branch(probe, a, flange) != _branch(probe, b, flange)]
    if not pairs:
        raise InferError("hand", f"the hand joints ({', '.join(names)}) move {len(tips)} finger "
                         "branch(es); a gripper needs two opposing fingers",
                         "name the hand's joints with --hand, or write the hand by hand "
                         "(docs/ADD_A_ROBOT.md)")
    far = max(reach.values())
    fingers = {_branch(probe, k, flange) for k in tips if reach[k] > 0.8 * far}
    if len(fingers) > 2:
        raise InferError("fingers", f"the hand has {len(fingers)} fingers; `mpc embodiment init` "
                         "describes two-finger (parallel) grippers",
                         "start from embodiments/uji.yaml (a three-finger hand) and edit it")
    a, b = max(pairs, key=lambda p: reach[p[0]] + reach[p[1]])
    return sorted((a, b))


def pad_gap(probe: Probe, pads: Sequence[int]) -> float:
    """The distance (m) between the two pads' centres (each its rigid group's box centre)."""
    return float(np.linalg.norm(probe.group_centre(pads[0]) - probe.group_centre(pads[1])))


# -- closing -----------------------------------------------------------------------------------
def _rest(probe: Probe, names: Sequence[str]) -> dict[str, float]:
    return {n: float(np.clip(0.0, *probe.by_name[n].range)) for n in names}


def closing(probe: Probe, joint: str, rest: dict[str, float],
            pads: Sequence[int]) -> tuple[float, float, float, float]:
    """(open, closed, gap open, gap closed) of one actuated joint, the rest held at `rest`: the
    closed target is where the fingertips come nearest (sampled over its travel), the open one
    where they are OPEN_GAP farther apart, towards the far end of the travel (or that end)."""
    lo, hi = probe.by_name[joint].range
    samples = np.linspace(lo, hi, 17)
    gaps = []
    for q in samples:
        probe.set({**rest, joint: float(q)})
        gaps.append(pad_gap(probe, pads))
    k = int(np.argmin(gaps))
    step = -1 if abs(samples[0] - samples[k]) > abs(samples[-1] - samples[k]) else 1
    far = 0 if step < 0 else len(samples) - 1
    wanted = min(gaps[far], gaps[k] + OPEN_GAP)
    o = next(i for i in range(k, far + step, step) if gaps[i] >= wanted - 1e-9)
    return float(samples[o]), float(samples[k]), float(gaps[o]), float(gaps[k])


def infer_hand(probe: Probe, names: list[str], flange: int) -> Hand:
    pads = choose_pads(probe, names, flange)
    mimic = [m["joint"] for m in probe.mimics if m["joint"] in names and m["follows"] in names]
    fingers = _fingers(probe, names, pads, flange)
    roots = {f["joints"][0] for f in fingers.values() if f["joints"]}
    free = [n for n in names if n not in mimic]
    actuated = [n for n in names if n in roots] or free  # each finger's first joint drives
    held = [n for n in free if n not in actuated]
    rest = _rest(probe, names)
    opened, closed = dict(rest), dict(rest)
    for joint in (n for n in actuated if n not in mimic):
        q_open, q_closed, g_open, g_closed = closing(probe, joint, rest, pads)
        if g_open - g_closed < MIN_TRAVEL:
            raise InferError("still", f"the hand joint '{joint}' does not move the fingertips "
                             f"({g_open - g_closed:.4f} m of travel)",
                             "name the joints that close the fingers with --hand")
        opened[joint], closed[joint] = q_open, q_closed
    for m in probe.mimics:
        if m["joint"] in names and m["follows"] in names:
            for shape in (opened, closed):
                shape[m["joint"]] = m["ratio"] * shape[m["follows"]] + m["offset"]
    hand = Hand(list(names), actuated, [probe.joints[k].child for k in pads], fingers,
                [round(opened[n], 4) for n in names], [round(closed[n], 4) for n in names],
                mimic=mimic, held=held)
    hand.couplings = _couplings([n for n in actuated if n not in mimic], opened, closed)
    hand.fixed_below = {probe.joints[k].child: [probe.joints[m].child for m in probe.group(k)[1:]]
                        for k in pads if len(probe.group(k)) > 1}
    hand.loops = find_loops(probe, hand, flange)
    probe.set(opened)
    gap_open = pad_gap(probe, pads)
    probe.set(closed)
    hand.gap = (gap_open, pad_gap(probe, pads))
    drives = [probe.by_name[n] for n in actuated]
    hand.max_speed = float(min(j.velocity for j in drives) or 1.0)
    return hand


def _grip_limit(probe: Probe, hand: Hand) -> float:
    """The force (N) each pad can press with: the drives' URDF effort, over the lever for a
    revolute one, at most MAX_GRIP."""
    forces = []
    for name in hand.actuated:
        if name in hand.mimic or name in hand.held:
            continue
        effort = probe.by_name[name].effort or 20.0
        lever = hand.levers.get(name)
        forces.append(effort / lever if lever else effort)
    return round(min(float(min(forces)), MAX_GRIP), 1) if forces else 20.0


def _couplings(actuated: list[str], opened: dict[str, float],
               closed: dict[str, float]) -> list[dict[str, Any]]:
    """Actuated joints that no mimic ties together are geared to the first one, so the jaws
    close together: ratio = the joint's travel over the first's."""
    if len(actuated) < 2:
        return []
    lead = actuated[0]
    travel = closed[lead] - opened[lead]
    return [{"joint": n, "follows": lead,
             "ratio": round((closed[n] - opened[n]) / travel, 4)} for n in actuated[1:]]


def _fingers(probe: Probe, names: list[str], pads: list[int], flange: int) -> dict[str, dict[str, Any]]:
    out = {}
    for side, pad in zip(("left", "right"), pads, strict=True):
        on_path = {j.name for j in probe.path(pad, flange)}
        joints = [n for n in names if n in on_path]
        out[side] = {"joints": joints, "pad": probe.joints[pad].child}
    return out


# -- frames ------------------------------------------------------------------------------------
def _grasp_pose(probe: Probe, hand: Hand) -> float:
    """Put the hand where its fingertips are GRASP_WIDTH farther apart than closed (on the way
    from open to closed): where they hold the default box."""
    pads = [probe.links[p] for p in hand.pads]
    best: tuple[float, float] | None = None
    for t in np.linspace(0.0, 1.0, 21):
        _on_path(probe, hand, float(t))
        miss = abs(pad_gap(probe, pads) - hand.gap[1] - GRASP_WIDTH)
        if best is None or miss < best[0]:
            best = (miss, float(t))
    assert best is not None
    _on_path(probe, hand, best[1])
    return best[1]


LOOP_TOLERANCE = 1e-4     # m: a point pair that stays this close over the travel closes a loop
LOOP_SAMPLES = 9          # configurations along the open -> closed path the loop is fitted on


def find_loops(probe: Probe, hand: Hand, flange: int) -> list[dict[str, Any]]:
    """The linkage's closed loops the URDF's tree leaves open: a moving link that carries no
    pad (a parallel gripper's inner knuckle) and a finger link on another branch that keep a
    point in common over the whole open -> closed path (the coupler joint of a four-bar); each
    becomes a point constraint (`hand.loops`), so the finger is held by both bars as on the
    real gripper, not by gears alone."""
    pads = [probe.links[p] for p in hand.pads]
    on_fingers = {j.index for k in pads for j in probe.path(k, flange)}
    free = [k for k in _tips(probe, hand.joints) if k not in on_fingers]
    out = []
    for link in free:
        above = {j.index for j in probe.path(link, flange)}  # its own joint's axis is shared
        fits = [(_fit_loop(probe, hand, link, other), other) for other in sorted(on_fingers - above)
                if _branch(probe, other, flange) != _branch(probe, link, flange)]
        fits = [(f, other) for f, other in fits if f is not None]
        if fits:
            (a, b, _), other = min(fits, key=lambda x: x[0][2])
            out.append({"parent": probe.joints[link].child, "child": probe.joints[other].child,
                        "parent_xyz": [round(float(v), 5) + 0.0 for v in a],
                        "child_xyz": [round(float(v), 5) + 0.0 for v in b]})
    return out


def _fit_loop(probe: Probe, hand: Hand, a: int, b: int) -> tuple[np.ndarray, np.ndarray, float] | None:
    """Points p (in link a's frame) and r (in link b's) with R_a p + t_a = R_b r + t_b at every
    sample of the path (linear least squares); None unless they stay within LOOP_TOLERANCE and
    the two links turn against each other (links that move as one share every point)."""
    rows, rhs, turns = [], [], []
    for t in np.linspace(0.0, 1.0, LOOP_SAMPLES):
        _on_path(probe, hand, float(t))
        (pa, ra), (pb_, rb) = probe.frame(a), probe.frame(b)
        rows.append(np.hstack([ra, -rb]))
        rhs.append(pb_ - pa)
        turns.append(ra.T @ rb)
    matrix, target = np.vstack(rows), np.concatenate(rhs)
    x = np.linalg.lstsq(matrix, target, rcond=None)[0]
    miss = float(np.max(np.abs(matrix @ x - target)))
    turned = max(float(np.linalg.norm(r - turns[0])) for r in turns)
    if miss > LOOP_TOLERANCE or turned < 1e-2:
        return None
    return x[:3], x[3:], miss


def _on_path(probe: Probe, hand: Hand, t: float) -> None:
    """The hand at t on its open (0) -> closed (1) path."""
    probe.set({n: o + t * (c - o) for n, o, c in zip(hand.joints, hand.open, hand.closed,
                                                        strict=True)})


def tool_frame(probe: Probe, hand: Hand, flange: int) -> tuple[dict[str, Any], dict[str, float]]:
    """The tool frame on the arm's last link and the finger joints' levers (m), measured with
    the fingertips holding the default box: z along the flange axis nearest the approach (the
    way to the fingertips), y along the line between them (square to z), the origin between
    them, TIP_MARGIN back from their ends (each pad's rigid group: the farthest point of its link
    and the links fixed below it); each revolute drive's lever through the linkage
    (_levers) to where its fingertip touches at that depth."""
    t = _grasp_pose(probe, hand)
    pads = [probe.links[p] for p in hand.pads]
    pos, rot = probe.frame(flange)
    centres = [probe.group_centre(k) for k in pads]
    mid = 0.5 * (centres[0] + centres[1])
    z = snap_axis(rot, mid - pos)
    across = rot.T @ (centres[1] - centres[0])
    y = across - float(np.dot(across, z)) * z
    y = y / np.linalg.norm(y) if np.linalg.norm(y) > 1e-9 else np.roll(z, 1)
    z_world = rot @ z
    ends = []
    for k in pads:
        lo, hi = probe.group_box(k)  # the pad's rigid group: a tip fixed below it too
        ends.append(max(float(np.dot(c, z_world)) for c in itertools.product(*zip(lo, hi, strict=True))))
    depth = min(ends) - TIP_MARGIN
    point = mid + (depth - float(np.dot(mid, z_world))) * z_world
    local = rot.T @ (point - pos)
    frame = np.column_stack((np.cross(y, z), y, z))
    touch = {p: c + (depth - float(np.dot(c, z_world))) * z_world
             for p, c in zip(hand.pads, centres, strict=True)}
    hand.palm_depth = palm_depth(probe, hand, flange, point, rot @ frame)
    return ({"link": probe.joints[flange].child,
             "xyz": [round(float(v), 4) + 0.0 for v in local], "rpy": rpy_degrees(frame)},
            _levers(probe, hand, touch, t))


def palm_depth(probe: Probe, hand: Hand, flange: int, point: np.ndarray,
               rotation: np.ndarray) -> float | None:
    """How far (m) the palm's face lies behind the tool point along the approach (tool z), as
    a grasped object's top meets it: a thin square slab, as wide as the space between the jaws
    (less PALM_STEP a side; a jaw: a link whose bounding box spans the tool point's height on
    one side of it), is moved from the tool point against the approach in
    PALM_STEP steps until it touches a collision shape of any link from the arm's last one on
    but the jaws beside it (pybullet's closest points, the fingers holding the default box). The tool
    frame (`point`, `rotation`: world) is made the world frame for it (the model's base is
    moved there and back). None when nothing is met within PALM_REACH."""
    c, body = probe.client, probe.body
    base = c.getBasePositionAndOrientation(body)
    tool_q = pb.getQuaternionFromEuler(np.radians(rpy_degrees(rotation)).tolist())
    c.resetBasePositionAndOrientation(body, *pb.multiplyTransforms(
        *pb.invertTransform(point.tolist(), tool_q), *base))
    links = {flange, *(j.index for j in probe.subtree(flange))}
    boxes = {k: c.getAABB(body, k) for k in links}
    # the jaws: links beside the tool point (their boxes span its height, off the centre line)
    jaws = {k for k, (lo, hi) in boxes.items() if lo[2] < 0 < hi[2] and (lo[1] > 0 or hi[1] < 0)}
    hand_links = links - jaws - {k for p in hand.pads for k in probe.group(probe.links[p])}
    inner = [lo[1] if lo[1] > 0 else -hi[1] for k, (lo, hi) in boxes.items() if k in jaws]
    half = min(inner, default=0.0) - PALM_STEP
    depth = None
    if half > PALM_STEP:
        shape = c.createCollisionShape(pb.GEOM_BOX, halfExtents=[half, half, 0.5 * PALM_STEP])
        slab = c.createMultiBody(0.0, shape, -1, [0.0, 0.0, 0.0])
        for step in range(1, round(PALM_REACH / PALM_STEP) + 1):
            c.resetBasePositionAndOrientation(slab, [0.0, 0.0, -step * PALM_STEP], [0, 0, 0, 1])
            if any(cp[4] in hand_links for cp in c.getClosestPoints(slab, body, 0.0)):
                depth = round((step - 0.5) * PALM_STEP, 4)  # the slab's top face
                break
        c.removeBody(slab)
    c.resetBasePositionAndOrientation(body, *base)
    return depth


def _levers(probe: Probe, hand: Hand, touch: dict[str, np.ndarray], t: float) -> dict[str, float]:
    """Each revolute drive's lever through the linkage (hands.parallel.path_lever) at the
    grasp pose t, to the points where the fingertips touch the default box."""
    local = {}
    for pad, point in touch.items():
        pos, rot = probe.frame(probe.links[pad])
        local[pad] = rot.T @ (point - pos)

    def world(pad: str) -> np.ndarray:
        pos, rot = probe.frame(probe.links[pad])
        return pos + rot @ local[pad]

    out = {}
    for finger in hand.fingers.values():
        other = next(p for p in hand.pads if p != finger["pad"])
        for name in finger["joints"]:
            k = hand.joints.index(name)
            if name not in hand.actuated or probe.by_name[name].type != pb.JOINT_REVOLUTE:
                continue

            def points(s: float, mine: str = finger["pad"],
                       far: str = other) -> tuple[np.ndarray, np.ndarray]:
                _on_path(probe, hand, s)
                return world(mine), world(far)

            out[name] = round(path_lever(points, t, hand.closed[k] - hand.open[k]), 4)
    _on_path(probe, hand, t)
    return out


def wrist_joint(probe: Probe, arm_last: int, hand: Any) -> tuple[str, bool]:
    """The joint the wrist F/T reads, and whether it is fixed: the fixed joint nearest the hand
    between the arm's last link and the fingers; without one (the fingers hang straight on the
    arm's last link) the arm's last joint, whose reaction is the same wrench between arm and
    hand but for the torque about its own axis, which its motor carries."""
    pads = [probe.links[p] for p in hand.pads]
    paths = [probe.path(k, arm_last) for k in pads]
    shared = [step[0] for step in zip(*paths, strict=False)
              if all(j.index == step[0].index for j in step)]
    fixed = [j for j in shared if not j.movable]
    return (fixed[-1].name, True) if fixed else (probe.joints[arm_last].name, False)


# -- placement, workspace, home --------------------------------------------------------------
def _reach(probe: Probe, arm: list[str], tool: dict[str, Any], base: np.ndarray) -> Reach:
    return Reach(probe, probe.chain(tool["link"], arm, tool["xyz"], tool["rpy"]), arm, base)


def top_down_reach(reach: Reach, base: np.ndarray, height: float = 0.15) -> float:
    """How far in front of the base (m, along task +y) the tool reaches pointing down."""
    best = 0.0
    for r in np.arange(0.2, 1.6, 0.05):
        if reach.solve(base + np.array([0.0, r, height - base[2]]), "top-down") is not None:
            best = float(r)
        elif best > 0.0:  # the first miss beyond a reachable distance
            break
    return best


GROW_STEP = 0.05          # m: the workspace box grows by this much per face and try
SEED_BOX = ((0.05, 0.05), (0.0, 0.2))  # m: half widths in x, y around TASK_CENTRE; z from, to


def workspace_box(reach: Reach, radius: float) -> tuple[list[float], list[float]]:
    """The box IK reaches with a top-down tool at its centre and corners, centred on the task
    region: from a small box there (on the table, 0.2 m high), in turn its width, its depth
    (both faces at once, so it stays centred) and its top grow by GROW_STEP while every corner
    stays reached, until none can; at most as wide and deep as the arm's top-down reach
    `radius` (m)."""
    (hx, hy), (z0, z1) = SEED_BOX
    box = [TASK_CENTRE[0] - hx, TASK_CENTRE[1] - hy, z0, TASK_CENTRE[0] + hx,
           TASK_CENTRE[1] + hy, z1]
    if reach.missed(box[:3], box[3:], first=True, names=("top-down",)):
        raise InferError("workspace", "no box around the task region is reachable with a "
                         "top-down tool",
                         "check the arm joints' limits, or write task_frame and workspace by hand")
    moves = ({0: -1, 3: 1}, {5: 1}, {1: -1, 4: 1})  # face index (min xyz, max xyz) -> direction
    growing = list(moves)
    while growing:
        for move in list(growing):
            trial = list(box)
            for k, sign in move.items():
                trial[k] += sign * GROW_STEP
            if trial[3] - trial[0] > radius or trial[4] - trial[1] > radius \
                    or trial[1] < reach.base[1] or \
                    reach.missed(trial[:3], trial[3:], first=True, names=("top-down",)):
                growing.remove(move)
            else:
                box = trial
    return ([round(float(v), 3) + 0.0 for v in box[:3]],
            [round(float(v), 3) + 0.0 for v in box[3:]])


def place_base(probe: Probe, arm: list[str], tool: dict[str, Any]) -> tuple[np.ndarray, float]:
    """The base on the table's near edge (x = the task centre's, facing +y like the shipped
    robots), moved towards the task region when the arm is short; and its top-down reach."""
    reach = _reach(probe, arm, tool, np.zeros(3))
    radius = top_down_reach(reach, np.zeros(3))
    if radius <= 0.0:
        raise InferError("workspace", "the tool cannot point down anywhere in front of the base",
                         "check the tool frame (--tool) and the arm joints' limits")
    base = np.array([TASK_CENTRE[0], max(0.0, TASK_CENTRE[1] - 0.7 * radius), 0.0])
    return base, radius


def infer(urdf: str, *, tool: str | None = None, hand: Sequence[str] | None = None) -> Inferred:
    """Everything `mpc embodiment init` writes, from the model alone (pb.error when it does not
    load, InferError when it cannot be described)."""
    with Probe(urdf, (0.0, 0.0, 0.0), (0.0, 0.0, 90.0)) as probe:
        arm, last = find_arm(probe, hand)
        names = hand_joints(probe, last, hand)
        _bounded_slides(probe, arm, "arm")
        _bounded_slides(probe, names, "hand")
        fingers, frame = _any_hand(probe, names, last)
        if tool is not None:
            frame = _named_tool(probe, tool, frame)
        ft, ft_fixed = wrist_joint(probe, last, fingers)
        base, radius = place_base(probe, arm, frame)
        probe.move_base(base, (0.0, 0.0, 90.0))
        reach = _reach(probe, arm, frame, base)
        low, high = workspace_box(reach, radius)
        above = [TASK_CENTRE[0], 0.5 * (low[1] + high[1]), min(HOME_HEIGHT, high[2])]
        home = probe.ik(reach.chain, arm, above, TOP_DOWN, reach.seeds)
        if home is None:
            raise InferError("workspace", "no home pose with the tool pointing down above the "
                             "workspace", "write arm.home by hand")
        speeds = [probe.by_name[n].velocity if probe.by_name[n].velocity > 0 else 2.0 for n in arm]
    return Inferred(arm, probe.joints[last].child, fingers, frame, ft,
                    [round(float(v), 3) + 0.0 for v in base], [0.0, 0.0, 90.0], (low, high),
                    [round(float(v), 3) + 0.0 for v in home], speeds,
                    notes={"reach": f"{radius:.2f}", "ft": "fixed" if ft_fixed else "arm"})


def _bounded_slides(probe: Probe, names: Sequence[str], what: str) -> None:
    """A prismatic joint without limits (none given, or `lower` > `upper`: pybullet's "no
    limit") is refused: a revolute one without limits is a continuous joint and turns one turn
    either way (`Joint.range`), but a slide has no such natural range, and the fingers' opening
    and the workspace would be read off an invented one (+-pi m opened the Panda's fingertips
    0.81 m apart)."""
    for name in names:
        joint = probe.by_name[name]
        if joint.type == pb.JOINT_PRISMATIC and not joint.limited:
            raise InferError(what, f"the prismatic {what} joint '{name}' has no limits (no "
                             "<limit>, or lower > upper: pybullet's 'no limit'), so its travel "
                             "is unknown",
                             f"give '{name}' its travel in the URDF: <limit lower=\"...\" "
                             "upper=\"...\"/> (m, lower < upper)", joint=name)


def _any_hand(probe: Probe, names: list[str], flange: int) -> tuple[Any, dict[str, Any]]:
    """A parallel gripper's description and tool frame, or a three-finger hand's."""
    from mpc.sim.robot import infer_three

    try:
        fingers: Any = infer_hand(probe, names, flange)
    except InferError as err:
        if err.what != "fingers":
            raise
        try:
            fingers = infer_three.infer_three(probe, names, flange)
        except infer_three.ThreeFingerError as three:
            raise InferError("fingers", f"{err.args[0]}; {three.args[0]}", infer_three.HINT) \
                from None
        return fingers, infer_three.tool_frame(probe, fingers, flange)
    frame, fingers.levers = tool_frame(probe, fingers, flange)
    fingers.max_force = _grip_limit(probe, fingers)
    return fingers, frame


def _named_tool(probe: Probe, link: str, measured: dict[str, Any]) -> dict[str, Any]:
    """--tool LINK: that link's frame as the tool frame (the grasp centre is the user's call)."""
    if link not in probe.links:
        raise InferError("link", f"--tool names '{link}', which is not a link of the model",
                         f"the links are {', '.join(sorted(probe.links))}")
    return {"link": link, "xyz": [0.0, 0.0, 0.0], "rpy": [0.0, 0.0, 0.0]}
