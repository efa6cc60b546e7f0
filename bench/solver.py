"""Benchmark: how far the contact solver is from converged, by iterations or residual threshold.

    .venv/bin/python bench/solver.py [--trials-per-condition N] [--objects box,cylinder]
                                     [--iterations 20,30,40,50,r1e-6,r1e-5,r1e-4] [--every K]

Runs grasp trials (the campaign's, with the world's solver settings) and every K physics steps,
from the same saved state, steps once with all 50 sweeps (pybullet's residual threshold 1e-7,
which a step seldom meets) and once with each setting: an iteration count, or `rX`, a residual
threshold X with 50 sweeps at most (the world's is mpc.sim.world.world.SOLVER_RESIDUAL). It
compares what the robot's sensors read after the step: each fingertip pad's summed contact
normal force (N), the wrist joint's reaction force (N), the joint velocities (rad/s, m/s) and
the object's velocity (m/s). `50` is a control: a restored state steps the same. The table
gives the 99th percentile and the maximum difference over the sampled steps, and the mean time
of a step with each setting.
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from mpc.experiment.campaign import _prepare
from mpc.experiment.grasp import grasp_trial, robot_description, trials
from mpc.sim.world import world as world_module

BASE = 50
RESIDUAL = 1e-7  # pybullet's default solverResidualThreshold
REFERENCE = {"numSolverIterations": BASE, "solverResidualThreshold": RESIDUAL}


def setting(text: str) -> dict[str, float]:
    """`30` (iterations) or `r1e-5` (residual threshold, at BASE iterations at most)."""
    if text.startswith("r"):
        return {"solverResidualThreshold": float(text[1:])}
    return {"numSolverIterations": int(text)}


def readings(c: Any, robot: int, obj: int, pads: list[int], ft: int) -> np.ndarray:
    """[pad normal forces..., |wrist reaction force|, joint velocities..., object velocity]."""
    forces = [sum(p[9] for p in c.getContactPoints(bodyA=robot, linkIndexA=k)) for k in pads]
    reaction = np.linalg.norm(c.getJointState(robot, ft)[2][:3])
    joints = [j for j in range(c.getNumJoints(robot)) if c.getJointInfo(robot, j)[2] != 4]
    qd = [s[1] for s in c.getJointStates(robot, joints)]
    v = np.linalg.norm(c.getBaseVelocity(obj)[0])
    return np.array([*forces, reaction, *qd, v])


class Probe:
    """A pre-step hook comparing one step at BASE iterations with one at each N."""

    def __init__(self, world: Any, iterations: list[int], every: int) -> None:
        self.world, self.iterations, self.every = world, iterations, every
        self.runs = [{}, *iterations]  # the first is the reference, the rest compared to it
        self.samples: list[list[np.ndarray]] = [[] for _ in self.runs]
        self.times: list[list[float]] = [[] for _ in self.runs]
        self.layout: tuple[int, int, list[int], int] | None = None

    def _find(self) -> tuple[int, int, list[int], int] | None:
        c = self.world.fast
        bodies = [c.getBodyUniqueId(i) for i in range(c.getNumBodies())]
        robot = max(bodies, key=c.getNumJoints)
        if c.getNumJoints(robot) == 0:
            return None
        desc = robot_description()
        links = {c.getJointInfo(robot, j)[12].decode(): j for j in range(c.getNumJoints(robot))}
        joints = {c.getJointInfo(robot, j)[1].decode(): j for j in range(c.getNumJoints(robot))}
        pads = [links[p] for p in desc["sensors"]["tactile"]["pads"]]
        obj = next(b for b in self.world.objects.values())
        return robot, obj, pads, joints[desc["sensors"]["wrist_ft"]["joint"]]

    def __call__(self) -> None:
        if self.world.tick % self.every:
            return
        self.layout = self.layout or self._find()
        if self.layout is None:
            return
        c = self.world.fast
        state = c.saveState()
        try:
            for k, n in enumerate(self.runs):
                c.setPhysicsEngineParameter(**{**REFERENCE, **n})
                t0 = time.perf_counter()
                c.stepSimulation()
                self.times[k].append(time.perf_counter() - t0)
                self.samples[k].append(readings(c, *self.layout))
                c.restoreState(state)
        finally:
            c.setPhysicsEngineParameter(numSolverIterations=BASE,  # the world's own settings
                                        solverResidualThreshold=world_module.SOLVER_RESIDUAL)
            c.removeState(state)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials-per-condition", type=int, default=1)
    ap.add_argument("--objects", default="box,cylinder")
    ap.add_argument("--iterations", default="20,30,40,50,r1e-6,r1e-5,r1e-4",
                    help="iteration counts, and residual thresholds as rX")
    ap.add_argument("--every", type=int, default=7)
    args = ap.parse_args()
    iterations = [setting(n) for n in args.iterations.split(",")]
    probes: list[Probe] = []
    real_init = world_module.World.__init__

    def init(self: Any, *a: Any, **k: Any) -> None:  # every trial's world gets a probe
        real_init(self, *a, **k)
        probes.append(Probe(self, iterations, args.every))
        self.add_pre_step(probes[-1])

    world_module.World.__init__ = init  # type: ignore[method-assign]
    todo = _prepare(trials(args.trials_per_condition, args.objects.split(","),
                           readings=("nominal", "perturbed")), 0)
    for trial in todo:
        grasp_trial(trial)
    npad = 3
    print(f"{len(todo)} trials, a step sampled every {args.every}: differences against "
          f"{BASE} iterations (99th percentile / max)")
    print("| solver | pad force N | wrist force N | joint velocity | object velocity m/s "
          "| step us |")
    print("|---|---|---|---|---|---|")
    base = np.concatenate([np.array(p.samples[0]) for p in probes if p.samples[0]])
    for k, label in enumerate(args.iterations.split(","), start=1):
        other = np.concatenate([np.array(p.samples[k]) for p in probes if p.samples[k]])
        d = np.abs(other - base)
        cols = [d[:, :npad].ravel(), d[:, npad], d[:, npad + 1:-1].ravel(), d[:, -1]]
        step = 1e6 * np.mean([t for p in probes for t in p.times[k]])
        print(f"| {label} | " + " | ".join(f"{np.percentile(x, 99):.3g} / {x.max():.3g}"
                                       for x in cols) + f" | {step:.0f} |")


if __name__ == "__main__":
    main()
