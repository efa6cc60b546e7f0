"""Check: which grasp preshape picks the box's objects (Sec. 5.2's rig, the BH8-282 hand).

    .venv/bin/python bench/box_pick.py [--seeds 3] [--shapes pinch_grasp cylindrical]

Each of the rig's five objects alone in the box per seed (the box and the cylinder lying on odd
seeds, a random yaw), picked once at the vision pipeline's cluster centroid with the fixed roll,
the hand opened to the rig's blind PREGRASP (0.14 m), once per grasp shape, each in a fresh world of the
same seed. Prints a markdown table of what was removed (the referee: resting outside the box).
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from mpc.experiment import box_rig
from mpc.experiment.box_rig import CONTENTS, DROP, Rig, pick_asm
from mpc.experiment.box_strategies import Vision, reachable
from mpc.experiment.grasp import OBJECTS


def alone(name: str, seed: int, rng: np.random.Generator) -> dict[str, Any]:
    (x0, y0), (x1, y1) = box_rig.INNER
    spec = {"name": name, **OBJECTS[name]}
    lying = spec["shape"] in ("box", "cylinder") and seed % 2 == 1
    spec["orientation"] = [90.0 if lying else 0.0, 0.0, float(rng.uniform(-180, 180))]
    spec["position"] = [(x0 + x1) / 2, (y0 + y1) / 2, 0.3]
    return spec


def trial(name: str, seed: int, shape: str) -> bool:
    rng = np.random.default_rng(seed)
    rig = Rig(rng, seed, contents=[alone(name, seed, rng)])
    try:
        (cluster,) = Vision(rng).look(rig)
        x, y = reachable(cluster.centroid[:2])
        data = pick_asm(rig.here(), x, y, DROP)
        for state in data["states"]:
            if state["type"] == "grasp":
                state["hand_shape"] = shape
        rig.execute(data)
        return not rig.remaining()
    finally:
        rig.world.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--shapes", nargs="+", default=["pinch_grasp", "cylindrical"])
    args = ap.parse_args()
    print("| object | " + " | ".join(args.shapes) + " |")
    print("|---|" + "---|" * len(args.shapes))
    totals = dict.fromkeys(args.shapes, 0)
    for name in CONTENTS:
        cells = []
        for shape in args.shapes:
            ok = sum(trial(name, seed, shape) for seed in range(args.seeds))
            totals[shape] += ok
            cells.append(f"{ok}/{args.seeds}")
        print(f"| {name} | " + " | ".join(cells) + " |")
    n = args.seeds * len(CONTENTS)
    print("| all | " + " | ".join(f"{totals[s]}/{n}" for s in args.shapes) + " |")


if __name__ == "__main__":
    main()
