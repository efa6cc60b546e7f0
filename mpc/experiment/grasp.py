"""Experiment stage: Sec. 5.1, robust vs naive grasp on UJI over ten objects (Table 4, Fig. 12).

One trial: an object on the table at a random yaw (and +-1 cm), the planner's estimate of it
(the centroid and highest point of its bounding box, as the paper's point-cloud cluster), the
hand put at the pre-grasp pose (a top grasp with fixed roll, the tool STANDOFF above the highest
point), perturbed in the `perturbed` condition by a uniform error of up to 5 cm per axis and
15 degrees about each axis (Fig. 11); then the grasp controller (naive_grasp or robust_grasp
with UJI's catalogue defaults), a guarded lift of 15 cm holding the grip, one second of waiting.
Success: the object rose at least 5 cm and touches the hand (held by contact alone: the
simulation has no constraints between them).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mpc.experiment.campaign import Progress, run_campaign
from mpc.experiment.plots import bar_chart
from mpc.fileio import write_atomic
from mpc.lower.embodiment import controller_params, description
from mpc.lower.params import PREGRASP_MARGIN
from mpc.sim.execution.controllers.base import Status
from mpc.sim.execution.sequence import drive as run_one
from mpc.sim.execution.sequence import idle
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World, pb

__all__ = ["CONDITIONS", "CONTROLLERS", "OBJECTS", "PAPER", "grasp_trial", "run_grasp",
           "summarize", "trials"]

EXPERIMENT = "grasp"
CONTROLLERS = ("naive", "robust")
IMPLEMENTATION = {"naive": "naive_grasp", "robust": "robust_grasp"}
CONDITIONS = ("nominal", "perturbed")
PAPER = {"naive": 0.88, "robust": 0.99, "naive+error": 0.19, "robust+error": 0.59}
PLACE = (0.2, 0.6)            # where the object stands (task frame, m)
# tool above the highest point: the BH8-282's fingertips in a 5-14 cm pregrasp reach 1.3 cm
# beyond the tool, a 15 deg tilt lowers a fingertip 5 cm off the axis by 1.3 cm more, and a
# -5 cm position error leaves them >= 5 mm clear of the object: 0.013 + 0.013 + 0.05 + 0.005
STANDOFF = 0.08
POSITION_ERROR = 0.05         # m, uniform per axis (Sec. 5.1)
ANGLE_ERROR = 15.0            # degrees, uniform about each axis
LIFT = 0.15                   # m
DOWN = (1.0, 0.0, 0.0, 0.0)   # tool z down, tool x along task +x (fixed roll)

# Ten objects varying shape, size, thinness and symmetry; sizes fit UJI's hand (fingers open
# at +-3.9 cm along tool x). Meshes are pybullet_data URDFs, scaled.
OBJECTS: dict[str, dict[str, Any]] = {
    "box": {"shape": "box", "size": [0.05, 0.05, 0.10], "mass": 0.15},
    "thin_box": {"shape": "box", "size": [0.02, 0.08, 0.10], "mass": 0.12},
    "cylinder": {"shape": "cylinder", "size": [0.028, 0.12], "mass": 0.15},
    "sphere": {"shape": "sphere", "size": [0.03], "mass": 0.10},
    "plate": {"shape": "box", "size": [0.06, 0.09, 0.015], "mass": 0.10},
    "duck": {"shape": "mesh", "mesh": "duck_vhacd.urdf", "scale": 0.6, "mass": 0.10},
    "teddy": {"shape": "mesh", "mesh": "teddy_vhacd.urdf", "scale": 0.6, "mass": 0.10},
    "mug": {"shape": "mesh", "mesh": "objects/mug.urdf", "scale": 0.6, "mass": 0.15},
    "blob_thin": {"shape": "mesh", "mesh": "random_urdfs/003/003.urdf", "scale": 0.8,
                  "mass": 0.10},
    "blob": {"shape": "mesh", "mesh": "random_urdfs/008/008.urdf", "scale": 0.6, "mass": 0.10},
}

Step = tuple[str, dict[str, Any]]


# -- driving controllers tick by tick (the runner's loop in miniature) ----------------------
def drive(world: Any, robot: Any, impl: str, params: Mapping[str, Any], log: list[str], *,
          max_time: float = 20.0) -> str:
    """Run one controller until it ends or `max_time` passes; its status ('timeout' if cut)."""
    status = run_one(world, robot, impl, params, log, max_time)
    return "timeout" if status is Status.RUNNING else status.value




def bbox(world: Any, body: int) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned bounds of a body (what a point-cloud cluster of it would span)."""
    lo, hi = world.client.getAABB(body)
    return np.asarray(lo), np.asarray(hi)


def touching(world: Any, robot: Any, body: int) -> bool:
    """Ground truth (evaluation only): the robot and the body are in contact."""
    return len(world.client.getContactPoints(robot.id, body)) > 0


# -- one trial -----------------------------------------------------------------------------
def perturbation(rng: np.random.Generator, perturbed: bool) -> tuple[np.ndarray, np.ndarray]:
    """Position error (m) and rotation error (roll, pitch, yaw degrees), uniform (Fig. 11)."""
    if not perturbed:
        return np.zeros(3), np.zeros(3)
    return (rng.uniform(-POSITION_ERROR, POSITION_ERROR, 3),
            rng.uniform(-ANGLE_ERROR, ANGLE_ERROR, 3))


def pregrasp(centre: np.ndarray, top: float, d_pos: np.ndarray,
             d_rpy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (perturbed) top-grasp pre-grasp pose: error rotation (task axes) times DOWN."""
    err = pb.getQuaternionFromEuler(np.radians(d_rpy).tolist())
    _, quat = pb.multiplyTransforms([0, 0, 0], err, [0, 0, 0], DOWN)
    pos = np.array([centre[0], centre[1], top + STANDOFF]) + d_pos
    return pos, np.asarray(quat)


def place_object(name: str, rng: np.random.Generator) -> dict[str, Any]:
    """The object's spec on the table at a random yaw and +-1 cm; dropped from 2 mm."""
    spec = {"name": name, **OBJECTS[name]}
    spec["orientation"] = [0.0, 0.0, float(rng.uniform(-180.0, 180.0))]
    x, y = np.asarray(PLACE) + rng.uniform(-0.01, 0.01, 2)
    spec["position"] = [float(x), float(y), 0.3]
    return spec


def settle(world: Any, body: int, seconds: float = 0.5) -> None:
    """Put the body just on the table (its lowest point at z = 2 mm) and let it come to rest."""
    c = world.client
    lo, _ = bbox(world, body)
    pos, orn = c.getBasePositionAndOrientation(body)
    c.resetBasePositionAndOrientation(body, [pos[0], pos[1], pos[2] - lo[2] + 0.002], orn)
    idle(world, seconds)


def grasp_trial(trial: Mapping[str, Any]) -> dict[str, Any]:
    """One grasp-and-lift (see the module docstring); the trial's `seed` drives every random
    choice. Returns success, the statuses, the lift height and the errors applied."""
    rng = np.random.default_rng(int(trial["seed"]))
    name, controller = str(trial["object"]), str(trial["controller"])
    spec = place_object(name, rng)
    d_pos, d_rpy = perturbation(rng, str(trial["condition"]).endswith("perturbed"))
    desc = description("uji")
    with World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0]}}, seed=int(trial["seed"])
               ) as world:
        body = world.add_body(spec)
        world.objects[name] = body
        settle(world, body)
        lo, hi = bbox(world, body)
        centre = 0.5 * (lo + hi)
        z0 = float(world.object_pose(name)[0][2])
        robot = Robot(world, desc)
        pos, quat = pregrasp(centre, float(hi[2]), d_pos, d_rpy)
        q = robot.ik(pos, quat)
        base = {"success": False, "error_position": d_pos.round(4).tolist(),
                "error_rpy": d_rpy.round(2).tolist(), "yaw": spec["orientation"][2]}
        if q is None:
            return {**base, "grasp": "unreachable", "lift": None, "dz": 0.0, "note": "no IK"}
        robot.reset(q)
        robot.hand.command_shape("open")
        idle(world, 0.3)
        log: list[str] = []
        estimate = {"position": centre.round(4).tolist(), "orientation": [0, 0, 0, 1]}
        impl = IMPLEMENTATION[controller]
        width = float(max(hi[0] - lo[0], hi[1] - lo[1]))   # the estimate's width across the hand
        params = controller_params("uji", impl, {
            "object": name, "object_pose_estimate": estimate,
            "pregrasp_size": round(width + 2 * PREGRASP_MARGIN, 4)})
        grasp = drive(world, robot, impl, params, log)
        lift = None
        if grasp == "success":
            up = robot.tool_pose()[0] + np.array([0.0, 0.0, LIFT])
            lift = drive(world, robot, "transport", controller_params("uji", "transport", {
                "mode": "guarded", "hold": True, "max_velocity": 0.15,
                "waypoints": [{"position": up.tolist(), "orientation": None}]}), log, max_time=10.0)
            idle(world, 1.0)
        dz = float(world.object_pose(name)[0][2]) - z0
        held = dz >= 0.05 and touching(world, robot, body)
        return {**base, "success": bool(held and grasp == "success"), "grasp": grasp,
                "lift": lift, "dz": round(dz, 4), "sim_time": round(world.time, 3),
                "note": log[-1] if log else ""}


# -- the campaign --------------------------------------------------------------------------
def trials(trials_per_condition: int = 10,
           objects: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Every trial: object x controller x condition x index."""
    names = list(objects or OBJECTS)
    unknown = [n for n in names if n not in OBJECTS]
    if unknown:
        raise ValueError(f"unknown object(s) {', '.join(unknown)}; known: {', '.join(OBJECTS)}")
    return [{"experiment": EXPERIMENT, "condition": f"{ctl}-{cond}", "object": name, "index": i,
             "controller": ctl}
            for name in names for ctl in CONTROLLERS for cond in CONDITIONS
            for i in range(trials_per_condition)]


def _condition(rec: Mapping[str, Any]) -> tuple[str, str]:
    ctl, cond = str(rec["trial"]["condition"]).split("-", 1)
    return ctl, cond


def summarize(records: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """Success rates per controller and condition, counts per object, and the paper's Table 4."""
    counts: dict[str, dict[str, dict[str, list[int]]]] = {}
    errors = 0
    for rec in records:
        ctl, cond = _condition(rec)
        res = rec["result"]
        errors += "error" in res
        cell = counts.setdefault(rec["trial"]["object"], {}).setdefault(ctl, {}).setdefault(
            cond, [0, 0])
        cell[0] += bool(res.get("success"))
        cell[1] += 1
    out: dict[str, Any] = {}
    for ctl in CONTROLLERS:
        out[ctl] = {}
        for cond in CONDITIONS:
            cells = [c[ctl][cond] for c in counts.values() if cond in c.get(ctl, {})]
            n = sum(c[1] for c in cells)
            out[ctl][cond] = round(sum(c[0] for c in cells) / n, 4) if n else None
    out["per_object"] = {obj: {ctl: {cond: {"success": c[0], "trials": c[1]}
                                     for cond, c in by.items()} for ctl, by in per.items()}
                         for obj, per in counts.items()}
    out["trials"] = sum(c[1] for per in counts.values() for by in per.values()
                        for c in by.values())
    out["errors"] = errors
    out["paper"] = dict(PAPER)
    return out


def write_outputs(out: Path, summary: Mapping[str, Any]) -> list[Path]:
    """OUT/summary.json and one Fig. 12 bar chart per condition (PNG), written atomically."""
    write_atomic(out / "summary.json", json.dumps(summary, indent=2, sort_keys=True) + "\n")
    paths = [out / "summary.json"]
    per = summary["per_object"]
    for cond in CONDITIONS:
        groups = [(obj, [_rate(per[obj], ctl, cond) for ctl in CONTROLLERS]) for obj in per]
        path = out / f"grasp_{cond}.png"
        fig = "12" + "ab"[CONDITIONS.index(cond)]
        title = f"Grasp success per object, {cond} approach (cf. Fig. {fig})"
        write_atomic(path, bar_chart(groups, list(CONTROLLERS), title, "success rate"))
        paths.append(path)
    return paths


def _rate(per_obj: Mapping[str, Any], ctl: str, cond: str) -> float:
    cell = per_obj.get(ctl, {}).get(cond)
    return cell["success"] / cell["trials"] if cell and cell["trials"] else 0.0


def run_grasp(
    out: Path,
    *,
    trials_per_condition: int = 10,
    seed: int = 0,
    workers: int | None = None,
    objects: Sequence[str] | None = None,
    progress: Progress | None = None,
    backend: str = "process",
    address: str | None = None,
    trial_fn: Callable[[dict[str, Any]], dict[str, Any]] = grasp_trial,
) -> dict[str, Any]:
    """Run (or resume) the Sec. 5.1 campaign into OUT; returns the summary (also summary.json)."""
    out = Path(out)
    records = run_campaign(out, trials(trials_per_condition, objects), trial_fn, seed=seed,
                           workers=workers, progress=progress, backend=backend,
                           address=address)
    summary = summarize(records)
    summary["seed"] = seed
    summary["trials_per_condition"] = trials_per_condition
    write_outputs(out, summary)
    return summary
