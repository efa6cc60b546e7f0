"""Experiment stage: Sec. 5.2, emptying a box with UJI by a pick-and-place loop (Figs. 14-17).

One run: a box (four static walls on the table) holding five objects at random poses; attempts
until the box is empty or ATTEMPT_CAP attempts. Each attempt is an ASM built as plain data
(Fig. 14: retract, approach from the top, grasp, lift, transport out of the box, release),
compiled with `mpc.lower.compile_asm` for uji and executed by the runner's FSM loop
(`mpc.sim.execution.runner.Execution`) in one World that lives through the whole run, so every attempt
starts from the state the previous one left. Three approach-vector strategies:

- `random`: top grasps at uniformly random points inside the known box;
- `explore`: blind exploration: probe points on a serpentine path over the box (Fig. 16a); at
  each, move down until contact (a compiled `place`: Eq. 4 stops at the wrist force) and compare
  the tool height there (proprioception) with the height at which the fingertips meet the
  known box bottom: higher means an object, and the approach goes over that contact point.
  The paper slides along the bottom between probes; here the hand lifts and probes again;
- `vision`: the arm parks out of view (a compiled move), a depth image (ER_TINY_RENDERER, 2 mm
  noise) from a camera above the box, the robot's own pixels removed (a model-based self
  filter), points outside the known box bounds removed (pass-through filter), the rest
  clustered (connected pixels); the approach goes over the centroid of a random cluster.

Attempts are counted per number of objects still in the box (Fig. 17). Whether an object left
the box is ground truth (the paper's human observer); the strategies never see it.
"""

from __future__ import annotations

import json
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mpc.asm.model import Asm, SpanTable
from mpc.diagnostics import DiagnosticError, Severity
from mpc.experiment.campaign import Progress, run_campaign
from mpc.experiment.grasp import OBJECTS
from mpc.experiment.plots import mean_std_chart
from mpc.fileio import write_atomic
from mpc.lower import compile_asm
from mpc.lower.embodiment import description
from mpc.sim.execution.runner import Execution, hardware_failure
from mpc.sim.execution.sequence import idle
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World, pb

__all__ = ["STRATEGIES", "empty_box_trial", "run_empty_box", "summarize"]

EXPERIMENT = "empty-box"
STRATEGIES = ("random", "explore", "vision")
N_OBJECTS = 5
ATTEMPT_CAP = 50
INNER = ((-0.02, 0.45), (0.38, 0.70))     # box inside, task frame x, y (m)
REACH = (0.065, 0.04)                      # the open hand's half extent in x, y: tool clear of walls
WALL_HEIGHT, WALL = 0.06, 0.01
BOTTOM = 0.0                               # box bottom height: the table
APPROACH_Z, SAFE_Z = 0.15, 0.25            # tool heights: above objects, above everything
DROP = (0.46, 0.47)                        # first drop point outside the box; then +y
PARK = (0.46, 0.42, 0.30)                  # the arm out of the camera's view of the box
DOWN_RPY = [180.0, 0.0, 0.0]               # tool z down, tool x along task x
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


def random_contents(rng: np.random.Generator) -> list[dict[str, Any]]:
    """Five objects at random poses with clearance to each other and the walls."""
    (x0, y0), (x1, y1) = INNER
    margin, spacing = 0.045, 0.075
    for _ in range(1000):
        xy = rng.uniform([x0 + margin, y0 + margin], [x1 - margin, y1 - margin], (N_OBJECTS, 2))
        d = np.linalg.norm(xy[:, None] - xy[None], axis=-1) + np.eye(N_OBJECTS)
        if d.min() >= spacing:
            break
    out = []
    for name, (x, y) in zip(CONTENTS, xy, strict=True):
        spec = {"name": name, **OBJECTS[name]}
        lying = spec["shape"] in ("box", "cylinder") and bool(rng.random() < 0.5)
        spec["orientation"] = [90.0 if lying else 0.0, 0.0, float(rng.uniform(-180, 180))]
        spec["position"] = [float(x), float(y), 0.3]
        out.append(spec)
    return out


def in_box(world: World, name: str) -> bool:
    """Ground truth (bookkeeping only): the object's centre is over the box (held or not)."""
    (x0, y0), (x1, y1) = INNER
    p = world.object_pose(name)[0]
    return bool(x0 <= p[0] <= x1 and y0 <= p[1] <= y1)


def build_world(rng: np.random.Generator, seed: int) -> World:
    """The table, the box and its contents, dropped in and settled."""
    world = World({"surface": SURFACE, "obstacles": walls()}, seed=seed)
    c = world.client
    for spec in random_contents(rng):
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


def _failed(states: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """A primitive that fails ends the attempt at once (the `failure` event), instead of its
    state waiting for its timeout with the arm still."""
    return [_tr(s["name"], "fail_end", "failure") for s in states
            if s["type"] not in ("success", "failure")]


def _env(x: float, y: float, z: float) -> dict[str, Any]:
    """The planner's estimate: an object somewhere below the approach point, grasped from above."""
    return {"surface": SURFACE, "objects": [
        {"name": "estimate", "shape": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1,
         "position": [x, y, z], "orientation": [0, 0, 0], "approach": [0, 0, -1]}],
        "obstacles": walls()}


def _moves(here: Sequence[float], x: float, y: float) -> list[dict[str, Any]]:
    (lx, ly, _), (hx, hy, _) = WORKSPACE  # straight up, kept inside the workspace
    up = [float(np.clip(here[0], lx, hx)), float(np.clip(here[1], ly, hy)), SAFE_Z]
    return [
        _state("retract", "move", movement="guarded", hand_shape="open",
               path=[{"position": up}]),
        _state("approach", "move", movement="free", hand_shape="open",
               path=[{"position": [x, y, APPROACH_Z], "orientation": DOWN_RPY}]),
    ]


def pick_asm(here: Sequence[float], x: float, y: float, drop: Sequence[float]) -> dict[str, Any]:
    """Fig. 14 as ASM data: retract, approach over (x, y), grasp, lift, transport out, release."""
    states = [*_moves(here, x, y),
              _state("grasp", "grasp", hand_shape="cylindrical", object="estimate"),
              _state("lift", "transport", movement="guarded", path=[{"position": [x, y, SAFE_Z]}]),
              _state("transport", "transport", movement="guarded",
                     path=[{"position": [drop[0], drop[1], 0.18]}]),
              _state("release", "release", distance=0.05),
              _state("success_end", "success"), _state("fail_end", "failure")]
    trs = [_tr("retract", "approach", "success"), _tr("retract", "fail_end", _timeout(10)),
           _tr("approach", "grasp", "success"), _tr("approach", "fail_end", _timeout(15)),
           _tr("grasp", "lift", "success", "grasp_stable"), _tr("grasp", "fail_end", "grasp_lost"),
           _tr("grasp", "fail_end", _timeout(40)),
           _tr("lift", "transport", "success", "grasp_stable"),
           _tr("lift", "fail_end", "grasp_lost"), _tr("lift", "fail_end", _timeout(10)),
           _tr("transport", "release", "success", "grasp_stable"),
           _tr("transport", "fail_end", "grasp_lost"), _tr("transport", "fail_end", _timeout(15)),
           _tr("release", "success_end", "success"), _tr("release", "fail_end", _timeout(10))]
    trs += _failed(states)
    return {"name": "empty_box_pick", "initial": "retract", "environment": _env(x, y, 0.03),
            "states": states, "transitions": trs}


def probe_asm(here: Sequence[float], x: float, y: float) -> dict[str, Any]:
    """Blind exploration's probe: retract, approach over (x, y), move down until contact."""
    states = [*_moves(here, x, y),
              _state("touch", "place", movement="guarded", force_threshold=3.0),
              _state("success_end", "success"), _state("fail_end", "failure")]
    trs = [_tr("retract", "approach", "success"), _tr("retract", "fail_end", _timeout(10)),
           _tr("approach", "touch", "success"), _tr("approach", "fail_end", _timeout(15)),
           _tr("touch", "success_end", "success"), _tr("touch", "fail_end", _timeout(10))]
    trs += _failed(states)
    return {"name": "empty_box_probe", "initial": "retract", "environment": _env(x, y, 0.03),
            "states": states, "transitions": trs}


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

    def __init__(self, rng: np.random.Generator, seed: int) -> None:
        self.world = build_world(rng, seed)
        self.desc = description("uji")
        self.robot = Robot(self.world, self.desc)
        self.hardware = hardware_failure(self.desc)
        self.sim_budget = 90.0
        c, body = self.world.client, self.robot.id
        hand = [k for k in range(self.robot.flange_link + 1, c.getNumJoints(body))
                if c.getCollisionShapeData(body, k)]   # links past the flange that can touch
        lowest = min(c.getAABB(body, k)[0][2] for k in hand)
        self.tip_below_tool = float(self.robot.tool_pose()[0][2] - lowest)

    def execute(self, data: Mapping[str, Any]) -> dict[str, Any]:
        """Compile and run one ASM from where the world is now; a short trace of it."""
        bundle = compile_data(data)
        run = Execution(self.world, self.robot, bundle["fsm"],
                        max_time=self.world.time + self.sim_budget, injections=[],
                        hardware=self.hardware)
        run.execute()
        return {"outcome": run.outcome, "final_state": run.visits[-1]["state"],
                "visited": [v["state"] for v in run.visits], "reason": run.reason,
                "notes": [v["notes"][-1][:140] for v in run.visits if v["notes"]],
                "tool": [round(float(v), 3) for v in self.here()]}

    def here(self) -> np.ndarray:
        return self.robot.tool_pose()[0]

    def remaining(self) -> list[str]:
        return [n for n in self.world.objects if in_box(self.world, n)]


# -- strategies ----------------------------------------------------------------------------
def random_points(rng: np.random.Generator) -> Callable[[Rig], tuple[float, float] | None]:
    (x0, y0), (x1, y1) = INNER

    def next_point(rig: Rig) -> tuple[float, float] | None:
        del rig
        x, y = rng.uniform([x0 + REACH[0], y0 + REACH[1]], [x1 - REACH[0], y1 - REACH[1]])
        return float(x), float(y)

    return next_point


def serpentine(step: float = 0.05) -> list[tuple[float, float]]:
    """Probe points row by row, alternating direction (Fig. 16a)."""
    (x0, y0), (x1, y1) = INNER
    xs = np.linspace(x0 + REACH[0], x1 - REACH[0], int((x1 - x0 - 2 * REACH[0]) / step) + 1)
    ys = np.linspace(y0 + REACH[1], y1 - REACH[1], int((y1 - y0 - 2 * REACH[1]) / step) + 1)
    return [(float(x), float(y)) for k, y in enumerate(ys)
            for x in (xs if k % 2 == 0 else xs[::-1])]


class Explorer:
    """Blind exploration: probe along the serpentine until a contact is above the bottom."""

    def __init__(self) -> None:
        self.points = serpentine()
        self.i = 0
        self.probes = 0
        self.failed_here = 0

    def __call__(self, rig: Rig) -> tuple[float, float] | None:
        empty_run = 0
        while empty_run < len(self.points) and self.probes < 400:
            x, y = self.points[self.i]
            trace = rig.execute(probe_asm(rig.here(), x, y))
            self.probes += 1
            height = float(rig.here()[2]) - rig.tip_below_tool - BOTTOM
            if trace["outcome"] == "success" and height > 0.012 and self.failed_here < 2:
                self.failed_here += 1
                return x, y
            self.i, self.failed_here = (self.i + 1) % len(self.points), 0
            empty_run += 1
        return None

    def picked(self) -> None:
        self.failed_here = 0


class Vision:
    """A depth camera above the box; pass-through filter by the known box; clustering."""

    def __init__(self, rng: np.random.Generator, size: int = 128) -> None:
        self.rng, self.size = rng, size
        (x0, y0), (x1, y1) = INNER
        self.centre = [(x0 + x1) / 2, (y0 + y1) / 2, 0.0]
        self.view = pb.computeViewMatrix([self.centre[0], self.centre[1], 0.9], self.centre,
                                         [0, 1, 0])
        self.proj = pb.computeProjectionMatrixFOV(40.0, 1.0, 0.3, 1.5)

    def points(self, rig: Rig) -> np.ndarray:
        """The point cloud (N x 3, task frame) inside the box bounds, above its bottom."""
        n = self.size
        _, _, _, depth, _ = rig.world.client.getCameraImage(
            n, n, self.view, self.proj, renderer=pb.ER_TINY_RENDERER)
        d = np.asarray(depth, dtype=float).reshape(n, n)
        near, far = 0.3, 1.5
        lin = far * near / (far - (far - near) * d) + self.rng.normal(0.0, 0.002, d.shape)
        d = (far + near - 2 * near * far / lin) / (far - near)  # noisy depth, back to NDC z
        u, v = np.meshgrid((np.arange(n) + 0.5) / n * 2 - 1, 1 - (np.arange(n) + 0.5) / n * 2)
        ndc = np.stack([u, v, d, np.ones_like(d)], axis=-1).reshape(-1, 4)
        inv = np.linalg.inv(np.asarray(self.proj).reshape(4, 4).T @
                            np.asarray(self.view).reshape(4, 4).T)
        world = ndc @ inv.T
        pts = (world[:, :3] / world[:, 3:]).reshape(n, n, 3)
        return pts

    def self_filter(self, rig: Rig) -> np.ndarray:
        """Pixels showing the robot itself (a model-based self filter), as a mask."""
        n = self.size
        seg = rig.world.client.getCameraImage(n, n, self.view, self.proj,
                                              renderer=pb.ER_TINY_RENDERER)[4]
        return np.asarray(seg).reshape(n, n) == rig.robot.id

    def clusters(self, rig: Rig) -> list[np.ndarray]:
        pts = self.points(rig)
        (x0, y0), (x1, y1) = INNER
        m = 0.015  # the walls' inner faces and top edges (pixels ~5 mm, 2 mm depth noise)
        x, y, z = pts[..., 0], pts[..., 1], pts[..., 2]
        mask = (~self.self_filter(rig) & (x > x0 + m) & (x < x1 - m) & (y > y0 + m)
                & (y < y1 - m) & (z > BOTTOM + 0.008) & (z < WALL_HEIGHT + 0.12))
        return [pts[lab] for lab in label(mask) if lab.sum() >= 20]

    def __call__(self, rig: Rig) -> tuple[float, float] | None:
        rig.execute(park_asm(rig.here()))
        found = self.clusters(rig)
        if not found:
            return None
        c = found[int(self.rng.integers(len(found)))].mean(axis=0)
        return float(c[0]), float(c[1])


def label(mask: np.ndarray) -> list[np.ndarray]:
    """Connected components (4-neighbour) of a boolean image, as boolean masks."""
    seen = np.zeros_like(mask, dtype=bool)
    out = []
    h, w = mask.shape
    for i, j in zip(*np.nonzero(mask), strict=True):
        if seen[i, j]:
            continue
        comp = np.zeros_like(mask, dtype=bool)
        queue = deque([(i, j)])
        seen[i, j] = True
        while queue:
            a, b = queue.popleft()
            comp[a, b] = True
            for da, db in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                p, q = a + da, b + db
                if 0 <= p < h and 0 <= q < w and mask[p, q] and not seen[p, q]:
                    seen[p, q] = True
                    queue.append((p, q))
        out.append(comp)
    return out


def reachable(point: tuple[float, float]) -> tuple[float, float]:
    """The point moved inside the region where the open hand clears the walls."""
    (x0, y0), (x1, y1) = INNER
    return (float(np.clip(point[0], x0 + REACH[0], x1 - REACH[0])),
            float(np.clip(point[1], y0 + REACH[1], y1 - REACH[1])))


# -- one run -------------------------------------------------------------------------------
def empty_box_trial(trial: Mapping[str, Any]) -> dict[str, Any]:
    """Empty one box with one strategy; attempts per number of objects left, and the log."""
    seed = int(trial["seed"])
    rng = np.random.default_rng(seed)
    strategy = str(trial["condition"])
    cap = int(trial.get("attempt_cap", ATTEMPT_CAP))
    rig = Rig(rng, seed)
    try:
        choose: Any = {"random": lambda: random_points(rng), "explore": Explorer,
                       "vision": lambda: Vision(rng)}[strategy]()
        attempts = {str(k): 0 for k in range(N_OBJECTS, 0, -1)}
        log: list[dict[str, Any]] = []
        left = rig.remaining()
        removed = N_OBJECTS - len(left)
        while left and sum(attempts.values()) < cap:
            point = choose(rig)
            if point is None:
                break
            point = reachable(point)
            attempts[str(len(left))] += 1
            drop = (DROP[0], DROP[1] + 0.05 * (removed % 6))
            trace = rig.execute(pick_asm(rig.here(), point[0], point[1], drop))
            now = rig.remaining()
            gone = sorted(set(left) - set(now))
            removed += len(gone)
            log.append({"point": [round(point[0], 4), round(point[1], 4)], "left": len(left),
                        "outcome": trace["outcome"], "final_state": trace["final_state"],
                        "removed": gone, "reason": trace["reason"][:120],
                        "notes": trace["notes"], "tool": trace["tool"],
                        "time": round(rig.world.time, 2)})
            if gone and hasattr(choose, "picked"):
                choose.picked()
            left = now
        return {"strategy": strategy, "emptied": not left, "left": len(left),
                "attempts": attempts, "total_attempts": sum(attempts.values()),
                "probes": getattr(choose, "probes", 0), "log": log,
                "sim_time": round(rig.world.time, 2),
                "ended": "empty" if not left else (
                    "attempt cap" if sum(attempts.values()) >= cap else "strategy found nothing")}
    finally:
        rig.world.close()


# -- the campaign --------------------------------------------------------------------------
def trials(runs: int = 10, strategies: Sequence[str] | None = None,
           attempt_cap: int = ATTEMPT_CAP) -> list[dict[str, Any]]:
    names = list(strategies or STRATEGIES)
    bad = [s for s in names if s not in STRATEGIES]
    if bad:
        raise ValueError(f"unknown strategy {bad[0]!r}; known: {', '.join(STRATEGIES)}")
    return [{"experiment": EXPERIMENT, "condition": s, "object": "box5", "index": i,
             "attempt_cap": attempt_cap} for s in names for i in range(runs)]


def summarize(records: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Per strategy: runs, emptied, and mean/std attempts per number of objects left (Fig. 17)."""
    out: dict[str, Any] = {}
    for s in STRATEGIES:
        res = [r["result"] for r in records if r["trial"]["condition"] == s
               and "error" not in r["result"]]
        if not res:
            continue
        per: dict[str, Any] = {}
        for k in range(N_OBJECTS, 0, -1):
            # runs that made attempts with k objects left (a run that stopped there gives a
            # lower bound)
            vals = [r["attempts"][str(k)] for r in res
                    if r["left"] < k or (r["left"] == k and r["attempts"][str(k)])]
            per[str(k)] = {"mean": round(float(np.mean(vals)), 3) if vals else None,
                           "std": round(float(np.std(vals)), 3) if vals else None,
                           "runs": len(vals)}
        out[s] = {"runs": len(res), "emptied": sum(bool(r["emptied"]) for r in res),
                  "attempts_per_objects_left": per,
                  "mean_total_attempts": round(float(np.mean([r["total_attempts"]
                                                               for r in res])), 3),
                  "ended": {e: sum(r["ended"] == e for r in res)
                            for e in sorted({r["ended"] for r in res})}}
    out["errors"] = sum("error" in r["result"] for r in records)
    out["paper"] = {"runs_per_strategy": 10, "emptied": "10/10 for every strategy",
                    "note": "Fig. 17: vision needs the fewest attempts; blind random's std "
                            "with one object left is 39.32"}
    return out


def write_outputs(out: Path, summary: Mapping[str, Any]) -> None:
    """OUT/summary.json and Fig. 17 (mean +- std attempts per objects left) as PNG."""
    write_atomic(out / "summary.json", json.dumps(summary, indent=2, sort_keys=True) + "\n")
    xs = list(range(N_OBJECTS, 0, -1))
    series = []
    for s in STRATEGIES:
        per = summary.get(s, {}).get("attempts_per_objects_left")
        if per:
            series.append((s, [_num(per[str(k)]["mean"]) for k in xs],
                           [_num(per[str(k)]["std"]) for k in xs]))
    png = mean_std_chart(xs, series, "Attempts to lift an object vs objects in the box "
                         "(cf. Fig. 17)", "objects remaining", "attempts")
    write_atomic(out / "empty_box_attempts.png", png)


def _num(v: float | None) -> float:
    return float("nan") if v is None else float(v)


def run_empty_box(
    out: Path,
    *,
    trials_per_condition: int = 10,
    seed: int = 0,
    workers: int | None = None,
    strategies: Sequence[str] | None = None,
    attempt_cap: int = ATTEMPT_CAP,
    progress: Progress | None = None,
    backend: str = "process",
    address: str | None = None,
) -> dict[str, Any]:
    """Run (or resume) the Sec. 5.2 campaign into OUT: `trials_per_condition` runs per
    strategy; returns the summary (also OUT/summary.json and OUT/empty_box_attempts.png)."""
    out = Path(out)
    records = run_campaign(out, trials(trials_per_condition, strategies, attempt_cap),
                           empty_box_trial, seed=seed, workers=workers, progress=progress,
                           backend=backend, address=address)
    summary = summarize(records)
    summary.update(seed=seed, runs_per_strategy=trials_per_condition, attempt_cap=attempt_cap)
    write_outputs(out, summary)
    return summary
