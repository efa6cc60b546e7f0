"""Experiment stage: Sec. 5.1, robust vs naive grasp on UJI over ten objects (Table 4, Fig. 12).

One trial: an object on the table at a random yaw (and +-1 cm), the planner's estimate of it
(`bbox`: the centroid and highest point of its exact bounding box; `camera`: the same read from
a depth image's cluster, the vision pipeline of Sec. 5.2), the hand put at the pre-grasp pose (a
top grasp with fixed roll, the tool STANDOFF above the estimated highest point), perturbed by a
uniform error per axis and about each axis (Fig. 11) in the error conditions; then the grasp
controller (naive_grasp or robust_grasp with UJI's catalogue defaults), a guarded lift of 15 cm
holding the grip, one second of waiting. Success: the object rose at least 5 cm and touches the
hand (held by contact alone: the simulation has no constraints between them).

The paper's "5cm in each axis and 15 degrees around each axis" has two readings, both run:
`perturbed` (up to 5 cm and 15 degrees either way) and `perturbed_half` (a 5 cm and 15 degree
range: +-2.5 cm, +-7.5 degrees). The sweep runs error magnitudes between them and nominal
(SWEEP_CM, with proportional angles: 3 degrees per cm).
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mpc.experiment.campaign import Progress, run_campaign
from mpc.experiment.vision import DepthCamera, clusters
from mpc.fileio import json_text, write_atomic
from mpc.lower.embodiment import ENV as EMBODIMENTS_ENV
from mpc.lower.embodiment import Embodiment, controller_defaults, require
from mpc.lower.params import PREGRASP_MARGIN
from mpc.sim.execution.controllers.base import Status
from mpc.sim.execution.sequence import drive as run_one
from mpc.sim.execution.sequence import idle
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World, pb

__all__ = ["CONDITIONS", "CONTROLLERS", "ESTIMATES", "OBJECTS", "PAPER", "READINGS",
           "SWEEP_CM", "grasp_trial", "load_objects", "run_grasp", "summarize", "trials"]

EXPERIMENT = "grasp"
CONTROLLERS = ("naive", "robust")
IMPLEMENTATION = {"naive": "naive_grasp", "robust": "robust_grasp"}
# The error conditions: (position bound m, angle bound degrees), uniform per axis (Sec. 5.1).
READINGS = {"nominal": (0.0, 0.0), "perturbed": (0.05, 15.0), "perturbed_half": (0.025, 7.5)}
CONDITIONS = tuple(READINGS)
ESTIMATES = ("bbox", "camera")
SWEEP_CM = (1.0, 2.0, 3.0, 4.0)  # between the readings' 0, 2.5 and 5 cm, which the plot adds
DEG_PER_CM = 3.0                 # proportional angles: 15 degrees at 5 cm
PAPER = {"naive": 0.88, "robust": 0.99, "naive+error": 0.19, "robust+error": 0.59}
PLACE = (0.2, 0.6)            # where the object stands (task frame, m)
# tool above the highest point: the BH8-282's fingertips in a 5-14 cm pregrasp reach 1.3 cm
# beyond the tool, a 15 deg tilt lowers a fingertip 5 cm off the axis by 1.3 cm more, and a
# -5 cm position error leaves them >= 5 mm clear of the object: 0.013 + 0.013 + 0.05 + 0.005
STANDOFF = 0.08
POSITION_ERROR, ANGLE_ERROR = READINGS["perturbed"]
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
ROBOT = "uji"


# -- the robot, loaded once per worker process --------------------------------------------
@functools.cache
def _loaded(target: str, dirs: str) -> Embodiment:
    """The validated embodiment `target` as found with MPC_EMBODIMENTS = `dirs`. Reading and
    checking a description (strict YAML, the schema, the model) takes about 30 ms and a trial
    needs the description and two controllers' defaults, so a worker process reads each robot
    once for all its trials (it read it once for each of the three before: ~40 ms a worker)."""
    return require(target)


def _checked(target: str, implementation: str | None, dirs: str) -> Mapping[str, Any]:
    """The validated description (implementation None) or a controller's catalogue defaults;
    the caller copies it before changing it."""
    loaded = _loaded(target, dirs)
    return loaded.data if implementation is None else controller_defaults(loaded, implementation)


def robot_description(target: str = ROBOT) -> dict[str, Any]:
    """`description(target)`, checked once per process: a fresh copy the caller may change."""
    return copy.deepcopy(dict(_checked(target, None, os.environ.get(EMBODIMENTS_ENV, ""))))


def trial_params(implementation: str, overrides: Mapping[str, Any],
                 target: str = ROBOT) -> dict[str, Any]:
    """`controller_params(target, implementation, overrides)`, checked once per process."""
    defaults = _checked(target, implementation, os.environ.get(EMBODIMENTS_ENV, ""))
    return {**copy.deepcopy(defaults), **dict(overrides)}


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


# -- the planner's estimate ----------------------------------------------------------------
# A camera 0.7 m above the place, looking down: 0.51 m of table across 160 pixels (3.2 mm a
# pixel), 2 mm depth noise (Ravens adds ~3 mm). Shot before the robot enters the world, as a
# robot parked out of view; points more than 5 mm above the table (2.5 sigma of the noise) are
# kept; the largest connected region is the object.
CAMERA = DepthCamera([PLACE[0], PLACE[1], 0.7], [PLACE[0], PLACE[1], 0.0], size=160)
ABOVE_TABLE = 0.005


Estimate = tuple[np.ndarray, float, float]  # centre, highest point, width (m)


def _width(lo: np.ndarray, hi: np.ndarray) -> float:
    """The estimate's width across the hand: its larger horizontal extent."""
    return float(max(hi[0] - lo[0], hi[1] - lo[1]))


def bbox_estimate(world: Any, body: int) -> Estimate | None:
    """The exact bounding box's centre, highest point and width (the ideal cluster)."""
    lo, hi = bbox(world, body)
    return 0.5 * (lo + hi), float(hi[2]), _width(lo, hi)


def camera_estimate(world: Any, rng: np.random.Generator,
                    camera: DepthCamera = CAMERA) -> Estimate | None:
    """Sec. 5.2's pipeline on one object: depth image -> points above the table -> the largest
    cluster -> its bounding box: the centre (from the table up) and the top; None if none."""
    points, _ = camera.shot(world.client, rng)
    mask = points[..., 2] > ABOVE_TABLE
    found = clusters(points, mask)
    if not found:
        return None
    lo, hi = max(found, key=lambda c: len(c.points)).bounds()
    centre = 0.5 * (lo + hi)
    centre[2] = 0.5 * float(hi[2])  # the cluster sees the top; the object stands on the table
    return centre, float(hi[2]), _width(lo, hi)


ESTIMATORS = {"bbox": lambda world, body, rng: bbox_estimate(world, body),
              "camera": lambda world, body, rng: camera_estimate(world, rng)}


# -- one trial -----------------------------------------------------------------------------
def perturbation(rng: np.random.Generator,
                 bounds: bool | tuple[float, float] = True) -> tuple[np.ndarray, np.ndarray]:
    """Position error (m) and rotation error (roll, pitch, yaw degrees), uniform (Fig. 11)
    within `bounds` = (m, degrees); True is the `perturbed` reading, False no error (and no
    random draw)."""
    if bounds is True:
        bounds = READINGS["perturbed"]
    if not bounds or bounds == (0.0, 0.0):
        return np.zeros(3), np.zeros(3)
    dp, da = bounds
    return rng.uniform(-dp, dp, 3), rng.uniform(-da, da, 3)


def error_bounds(trial: Mapping[str, Any]) -> tuple[float, float]:
    """The trial's error bounds (m, degrees): its sweep magnitude or its reading."""
    if trial.get("magnitude_cm") is not None:
        cm = float(trial["magnitude_cm"])
        return cm / 100.0, DEG_PER_CM * cm
    return READINGS[str(trial.get("reading") or _dims(trial)[1])]


def pregrasp(centre: np.ndarray, top: float, d_pos: np.ndarray,
             d_rpy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (perturbed) top-grasp pre-grasp pose: error rotation (task axes) times DOWN."""
    err = pb.getQuaternionFromEuler(np.radians(d_rpy).tolist())
    _, quat = pb.multiplyTransforms([0, 0, 0], err, [0, 0, 0], DOWN)
    pos = np.array([centre[0], centre[1], top + STANDOFF]) + d_pos
    return pos, np.asarray(quat)


def place_object(name: str, rng: np.random.Generator,
                 spec: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The object's spec on the table at a random yaw (its roll and pitch kept) and +-1 cm."""
    spec = {"name": name, **(spec if spec is not None else OBJECTS[name])}
    roll, pitch = list(spec.get("orientation") or [0.0, 0.0, 0.0])[:2]
    spec["orientation"] = [float(roll), float(pitch), float(rng.uniform(-180.0, 180.0))]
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
    choice. Returns success, the statuses, the lift height, the errors applied and the
    estimate's error against the truth (evaluation only)."""
    rng = np.random.default_rng(int(trial["seed"]))
    name, controller = str(trial["object"]), _dims(trial)[0]
    spec = place_object(name, rng, trial.get("spec"))
    d_pos, d_rpy = perturbation(rng, error_bounds(trial))
    estimate_kind = str(trial.get("estimate", "bbox"))
    desc = robot_description()
    with World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0]}}, seed=int(trial["seed"])
               ) as world:
        body = world.add_body(spec)
        world.objects[name] = body
        settle(world, body)
        base = {"success": False, "error_position": d_pos.round(4).tolist(),
                "error_rpy": d_rpy.round(2).tolist(), "yaw": spec["orientation"][2]}
        seen = ESTIMATORS[estimate_kind](world, body, rng)
        if seen is None:
            return {**base, "grasp": "no estimate", "lift": None, "dz": 0.0,
                    "note": "the camera saw no object"}
        centre, top, width = seen
        truth = bbox_estimate(world, body)[0]
        base["estimate_error"] = round(float(np.linalg.norm((centre - truth)[:2])), 4)
        z0 = float(world.object_pose(name)[0][2])
        # nothing renders the robot (the camera shot is taken before it enters the world)
        robot = Robot(world, desc, visuals=False)
        return {**base, **_grasp_and_lift(world, robot, body, name, controller,
                                          (centre, top, width), d_pos, d_rpy, z0)}


def _warm() -> None:
    """What a worker loads before its first trial (run_campaign calls it once before forking
    its workers, who inherit it): the checked description and controllers' defaults and the
    hand's openings table (mpc.sim.robot.hands.base, computed when a Robot is built), ~0.1 s
    of CPU a worker."""
    for impl in (*IMPLEMENTATION.values(), "transport"):
        trial_params(impl, {})
    with World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0]}}) as world:
        Robot(world, robot_description(), visuals=False)


grasp_trial.warm = _warm  # type: ignore[attr-defined]


def _grasp_and_lift(world: Any, robot: Any, body: int, name: str, controller: str,
                    seen: Estimate, d_pos: np.ndarray, d_rpy: np.ndarray,
                    z0: float) -> dict[str, Any]:
    centre, top, width = seen
    pos, quat = pregrasp(centre, top, d_pos, d_rpy)
    q = robot.ik(pos, quat)
    if q is None:
        return {"grasp": "unreachable", "lift": None, "dz": 0.0, "note": "no IK"}
    robot.reset(q)
    robot.hand.command_shape("open")
    idle(world, 0.3)
    log: list[str] = []
    # The paper adds the error to "the approach vector generated by the visual system": what
    # the primitive is told about the object moves with it (the estimate the approach aims at
    # is off by the same position error), so no controller can undo the error by reading back
    # an exact estimate.
    aimed = np.asarray(centre) + d_pos
    estimate = {"position": aimed.round(4).tolist(), "orientation": [0, 0, 0, 1]}
    impl = IMPLEMENTATION[controller]
    params = trial_params(impl, {
        "object": name, "object_pose_estimate": estimate,
        "pregrasp_size": round(width + 2 * PREGRASP_MARGIN, 4),
        # Sec. 5.1's naive grasp: forward up to max_approach from the pregrasp pose (a
        # compiled task's grasp point, where the forward move would end, is the factory's)
        **({"approach_to": None} if impl == "naive_grasp" else {})})
    grasp = drive(world, robot, impl, params, log)
    lift = None
    if grasp == "success":
        up = robot.tool_pose()[0] + np.array([0.0, 0.0, LIFT])
        lift = drive(world, robot, "transport", trial_params("transport", {
            "mode": "guarded", "hold": True, "max_velocity": 0.15,
            "waypoints": [{"position": up.tolist(), "orientation": None}]}), log, max_time=10.0)
        idle(world, 1.0)
    dz = float(world.object_pose(name)[0][2]) - z0
    held = dz >= 0.05 and touching(world, robot, body)
    return {"success": bool(held and grasp == "success"), "grasp": grasp, "lift": lift,
            "dz": round(dz, 4), "sim_time": round(world.time, 3),
            "note": log[-1] if log else ""}


# -- a user's object set -------------------------------------------------------------------
OBJECT_KEYS = ("shape", "size", "mass", "mesh", "scale", "orientation", "friction",
               "spinning_friction", "rolling_friction", "color")


def load_objects(path: str | Path) -> dict[str, dict[str, Any]]:
    """The objects of a scene file (`schemas/scene.schema.json`), by name, as the campaign
    places them (position ignored: each stands at PLACE), once the set passes the check the
    CLI runs (`mpc.experiment.object_set.check_object_set`: a valid scene, at least one object,
    each one the campaign's robot can grasp at all). SceneError (MPC7xx, or the reader's
    MPC0xx) otherwise, whether the set comes from the CLI or the library (`run_grasp`)."""
    from mpc.experiment.object_set import check_object_set

    checked = check_object_set(path, object_rig())
    return {name: {k: o[k] for k in OBJECT_KEYS if k in o} for name, o in checked.items()}


def object_rig() -> Any:
    """The campaign's rig as the object-set check sees it (mpc.experiment.object_set.Rig)."""
    from mpc.experiment.object_set import Rig

    shapes = tuple(sorted({str(trial_params(impl, {})["hand_shape"]) for impl in IMPLEMENTATION.values()}))
    return Rig(PLACE, ROBOT, STANDOFF, bbox, pregrasp, robot_description, shapes)


def objects_digest(objects: Mapping[str, Any]) -> str:
    """A digest of an object set: a campaign directory holds the results of one set only."""
    text = json.dumps(objects, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


# -- the campaign --------------------------------------------------------------------------
def _condition_key(controller: str, condition: str, estimate: str) -> str:
    """`robust-perturbed`; the camera estimate adds `-camera` (bbox keys are unchanged)."""
    return f"{controller}-{condition}" + ("" if estimate == "bbox" else f"-{estimate}")


def trials(trials_per_condition: int = 10, objects: Sequence[str] | None = None, *,
           readings: Sequence[str] = CONDITIONS, sweep_trials: int = 0,
           estimate: str = "bbox",
           specs: Mapping[str, Mapping[str, Any]] | None = None) -> list[dict[str, Any]]:
    """Every trial: object x controller x reading x index, then object x controller x sweep
    magnitude x index (`sweep_trials` per point). `specs` is a user's object set (load_objects);
    its objects travel in the trials. The key names every dimension: controller, reading or
    magnitude, estimate."""
    names = list(objects or (specs or OBJECTS))
    known = specs if specs is not None else OBJECTS
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ValueError(f"unknown object(s) {', '.join(unknown)}; known: {', '.join(known)}")
    if estimate not in ESTIMATES:
        raise ValueError(f"unknown estimate {estimate!r}; choose one of {', '.join(ESTIMATES)}")
    extra = (lambda n: {"spec": dict(specs[n])}) if specs is not None else (lambda n: {})
    out = [{"experiment": EXPERIMENT, "condition": _condition_key(ctl, cond, estimate),
            "object": name, "index": i, "controller": ctl, "reading": cond,
            "estimate": estimate, **extra(name)}
           for name in names for ctl in CONTROLLERS for cond in readings
           for i in range(trials_per_condition)]
    out += [{"experiment": EXPERIMENT, "condition": _condition_key(ctl, f"sweep{cm:g}cm", estimate),
             "object": name, "index": i, "controller": ctl, "magnitude_cm": cm,
             "estimate": estimate, **extra(name)}
            for name in names for ctl in CONTROLLERS for cm in SWEEP_CM
            for i in range(sweep_trials)]
    return out


def _dims(trial: Mapping[str, Any]) -> tuple[str, str]:
    """(controller, condition): the trial's fields, or its condition key (older records)."""
    ctl, _, rest = str(trial["condition"]).partition("-")
    ctl = str(trial.get("controller") or ctl)
    if trial.get("magnitude_cm") is not None:
        return ctl, f"sweep{float(trial['magnitude_cm']):g}cm"
    return ctl, str(trial.get("reading") or rest.split("-")[0])


def summarize(records: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """Success rates per controller and reading, counts per object, the sweep (success against
    error magnitude, the readings included as its 0, 2.5 and 5 cm points) and the paper's
    Table 4."""
    counts: dict[str, dict[str, dict[str, list[int]]]] = {}
    errors = 0
    for rec in records:
        ctl, cond = _dims(rec["trial"])
        res = rec["result"]
        if "error" in res:  # a trial that raised is no grasp: counted apart, run again on resume
            errors += 1
            continue
        cell = counts.setdefault(rec["trial"]["object"], {}).setdefault(ctl, {}).setdefault(
            cond, [0, 0])
        cell[0] += bool(res.get("success"))
        cell[1] += 1
    totals = {(ctl, cond): [sum(per.get(ctl, {}).get(cond, [0, 0])[k] for per in counts.values())
                            for k in (0, 1)]
              for ctl in CONTROLLERS for cond in {c for p in counts.values() for b in p.values()
                                                  for c in b}}
    out: dict[str, Any] = {ctl: {cond: _ratio(*totals.get((ctl, cond), (0, 0)))
                                 for cond in CONDITIONS} for ctl in CONTROLLERS}
    out["sweep"] = _sweep(totals)
    out["per_object"] = {obj: {ctl: {cond: {"success": c[0], "trials": c[1]}
                                     for cond, c in by.items() if cond in READINGS}
                               for ctl, by in per.items()} for obj, per in counts.items()}
    out["trials"] = sum(c[1] for per in counts.values() for by in per.values()
                        for c in by.values())
    out["errors"] = errors
    out["paper"] = dict(PAPER)
    return out


def _ratio(ok: int, n: int) -> float | None:
    return round(ok / n, 4) if n else None


def _sweep(totals: Mapping[tuple[str, str], list[int]]) -> dict[str, list[dict[str, Any]]]:
    """Per controller, the points of success against error magnitude that have trials."""
    points = [(0.0, "nominal"), (2.5, "perturbed_half"), (5.0, "perturbed")]
    points += [(cm, f"sweep{cm:g}cm") for cm in SWEEP_CM]
    out: dict[str, list[dict[str, Any]]] = {}
    for ctl in CONTROLLERS:
        rows = []
        for cm, cond in sorted(points):
            ok, n = totals.get((ctl, cond), (0, 0))
            if n:
                rows.append({"magnitude_cm": cm, "angle_deg": DEG_PER_CM * cm, "success": ok,
                             "trials": n, "rate": _ratio(ok, n)})
        out[ctl] = rows
    return out


def write_outputs(out: Path, summary: Mapping[str, Any]) -> list[Path]:
    """OUT/summary.json, one Fig. 12 bar chart per reading and the sweep as a line chart (PNG),
    written atomically."""
    # the charts' module (Pillow's drawing and fonts, ~25 ms) only where charts are drawn: a
    # campaign's processes import this module to run trials
    from mpc.experiment.plots import bar_chart

    write_atomic(out / "summary.json", json_text(summary, indent=2, sort_keys=True) + "\n")
    paths = [out / "summary.json"]
    per = summary["per_object"]
    for cond in CONDITIONS:
        if not any(cond in by for p in per.values() for by in p.values()):
            continue
        groups = [(obj, [_rate(per[obj], ctl, cond) for ctl in CONTROLLERS]) for obj in per]
        path = out / f"grasp_{cond}.png"
        bounds = READINGS[cond]
        what = "nominal approach" if cond == "nominal" else (
            f"error up to {bounds[0] * 100:g} cm, {bounds[1]:g} deg")
        title = f"Grasp success per object, {what} (cf. Fig. 12)"
        write_atomic(path, bar_chart(groups, list(CONTROLLERS), title, "success rate"))
        paths.append(path)
    sweep = summary.get("sweep") or {}
    if any(len(rows) > 1 for rows in sweep.values()):
        paths.append(_write_sweep(out, sweep))
    return paths


def _write_sweep(out: Path, sweep: Mapping[str, Sequence[Mapping[str, Any]]]) -> Path:
    from mpc.experiment.plots import mean_std_chart

    xs = sorted({r["magnitude_cm"] for rows in sweep.values() for r in rows})
    series = []
    for ctl in CONTROLLERS:
        by = {r["magnitude_cm"]: r["rate"] for r in sweep.get(ctl, [])}
        series.append((ctl, [float(by.get(x, float("nan"))) for x in xs], [0.0] * len(xs)))
    png = mean_std_chart(xs, series, f"Grasp success against error magnitude ({DEG_PER_CM:g} "
                         "deg per cm)", "position error bound per axis (cm)", "success rate")
    write_atomic(out / "grasp_sweep.png", png)
    return out / "grasp_sweep.png"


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
    object_file: str | Path | None = None,
    estimate: str = "bbox",
    sweep_trials: int = 3,
    progress: Progress | None = None,
    backend: str = "process",
    address: str | None = None,
    trial_fn: Callable[[dict[str, Any]], dict[str, Any]] = grasp_trial,
) -> dict[str, Any]:
    """Run (or resume) the Sec. 5.1 campaign into OUT; returns the summary (also summary.json).

    `object_file` is a user's object set in the scene format, checked before any trial starts
    (SceneError); `estimate` is `bbox` or `camera`; `sweep_trials` trials per sweep point."""
    out = Path(out)
    specs = load_objects(object_file) if object_file is not None else None
    todo = trials(trials_per_condition, objects, sweep_trials=sweep_trials, estimate=estimate,
                  specs=specs)
    meta = {"objects": objects_digest(specs)} if specs is not None else {}
    records = run_campaign(out, todo, trial_fn, seed=seed, workers=workers, progress=progress,
                           backend=backend, address=address, meta=meta)
    summary = summarize(records)
    summary.update(seed=seed, trials_per_condition=trials_per_condition, estimate=estimate,
                   sweep_trials=sweep_trials, readings={k: {"position_m": v[0], "angle_deg": v[1]}
                                                        for k, v in READINGS.items()})
    if object_file is not None:
        summary["object_file"] = str(object_file)
    write_outputs(out, summary)
    return summary
