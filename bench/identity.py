"""Bench: a digest of everything a grasp trial and an `mpc run` ask of pybullet, to show that a
change to the code around the physics changed none of it.

    .venv/bin/python bench/identity.py [--out FILE]

Before anything is built, every pybullet function that changes a simulation (loads, creates,
resets, motor commands, dynamics, parameters, steps) is wrapped in the module, so both
BulletClient and World.fast go through the wrapper. Each call's name and arguments (floats at
full precision, arrays as lists, the client id and resetSimulation left out so a reused
client hashes alike, the tree's directory written `<tree>` so two worktrees hash alike) go
into the run's sha256, and after every stepSimulation so do every body's base pose and velocity
and every joint's position and velocity: equal digests are equal commands and equal states,
step by step. Runs 24 grasp trials (box, thin box, cylinder; naive and robust; nominal and
+-5 cm; 2 each; campaign seed 0) and `mpc run` of grasp_and_lift.xml on melfa, uji, panda and
iiwa and pick_and_place.xml on uji and panda; prints one JSON object: per run the digest, the
number of calls and the record (a trial's result, a trace less its wall time). Compare two
trees' outputs with `diff`.

`--ignore NAME[,NAME...]` leaves those functions' calls out of the digest (and the count): for
a change that adds a call which must leave every state alone (a collision filter), run both
trees with it; every step's states are still hashed.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pybullet as pb

PREFIXES = ("load", "create", "reset", "set", "change", "remove", "step", "apply",
            "enable", "configure")
ROOT = Path(__file__).resolve().parent.parent
# the tree's own directory, left out of paths (a URDF's, loadURDF's first argument): two
# worktrees of the same code give the same digest
TREE = str(ROOT)


def canon(value: Any) -> Any:
    """A value as JSON at full precision (repr of floats; numpy arrays and scalars as lists)."""
    if isinstance(value, np.ndarray):
        return canon(value.tolist())
    if isinstance(value, np.generic):
        return canon(value.item())
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return [canon(v) for v in value]
    if isinstance(value, dict):
        return {str(k): canon(v) for k, v in sorted(value.items())}
    if isinstance(value, str):
        return value.replace(TREE, "<tree>")
    return value if isinstance(value, (int, bool, type(None))) else repr(value)


class Digest:
    def __init__(self) -> None:
        self.h = hashlib.sha256()
        self.calls = 0

    def add(self, item: Any) -> None:
        self.h.update(json.dumps(item, separators=(",", ":")).encode())
        self.calls += 1


CURRENT = [Digest()]
IGNORED: set[str] = set()


def _state(cid: int) -> list[Any]:
    out = []
    real = {n: getattr(pb, "_real_" + n, getattr(pb, n)) for n in (
        "getNumBodies", "getBodyUniqueId", "getBasePositionAndOrientation",
        "getBaseVelocity", "getNumJoints", "getJointStates")}
    for i in range(real["getNumBodies"](physicsClientId=cid)):
        b = real["getBodyUniqueId"](i, physicsClientId=cid)
        row = [b, real["getBasePositionAndOrientation"](b, physicsClientId=cid),
               real["getBaseVelocity"](b, physicsClientId=cid)]
        n = real["getNumJoints"](b, physicsClientId=cid)
        if n:
            row.append([s[:2] for s in real["getJointStates"](b, list(range(n)),
                                                               physicsClientId=cid)])
        out.append(row)
    return out


def _wrap(name: str) -> None:
    real = getattr(pb, name)

    def call(*args: Any, **kwargs: Any) -> Any:
        cid = kwargs.pop("physicsClientId", 0)
        out = real(*args, physicsClientId=cid, **kwargs)
        item: list[Any] = [name, canon(args), canon(kwargs)]
        if name.startswith(("load", "create")):
            item.append(canon(out))
        if name == "stepSimulation":
            item.append(canon(_state(cid)))
        if name not in IGNORED:
            CURRENT[0].add(item)
        return out

    setattr(pb, "_real_" + name, real)
    setattr(pb, name, call)


def install() -> None:
    for name in dir(pb):
        if name.startswith(PREFIXES) and callable(getattr(pb, name)) and name not in (
                "setAdditionalSearchPath", "setTimeOut", "resetSimulation"):
            _wrap(name)


def grasp_runs() -> dict[str, Any]:
    from mpc.experiment import grasp
    from mpc.experiment.campaign import _prepare

    todo = _prepare(grasp.trials(2, ["box", "thin_box", "cylinder"],
                                 readings=("nominal", "perturbed")), 0)
    out = {}
    for trial in todo:
        CURRENT[0] = Digest()
        result = grasp.grasp_trial(trial)
        out[f"{trial['key']}"] = {"digest": CURRENT[0].h.hexdigest(), "calls": CURRENT[0].calls,
                                  "result": canon(result)}
    return out


def run_runs() -> dict[str, Any]:
    from mpc.sim.execution import runner

    out = {}
    for task, robot in (("grasp_and_lift.xml", "melfa"), ("grasp_and_lift.xml", "uji"),
                        ("grasp_and_lift.xml", "panda"), ("grasp_and_lift.xml", "iiwa"),
                        ("pick_and_place.xml", "uji"), ("pick_and_place.xml", "panda")):
        bundle = json.loads((ROOT / "tests/golden/bundles" / f"{task}.{robot}.json").read_text())
        CURRENT[0] = Digest()
        trace = runner.run(bundle)
        trace.pop("wall_time_s", None)
        out[f"{task}.{robot}"] = {"digest": CURRENT[0].h.hexdigest(),
                                  "calls": CURRENT[0].calls,
                                  "trace": hashlib.sha256(json.dumps(
                                      canon(trace), sort_keys=True).encode()).hexdigest()}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path)
    ap.add_argument("--ignore", default="", help="functions whose calls are not hashed (a,b)")
    args = ap.parse_args()
    IGNORED.update(n for n in args.ignore.split(",") if n)
    install()
    text = json.dumps({"grasp": grasp_runs(), "run": run_runs()}, indent=1, sort_keys=True)
    if args.out:
        args.out.write_text(text + "\n")
    else:
        sys.stdout.write(text + "\n")


if __name__ == "__main__":
    main()
