"""Check: the grasp roll from a cluster's principal axis on a lying box (beyond the paper, Sec. 5.2).

    .venv/bin/python bench/box_roll.py [--seeds 3]

One lying 5 x 5 x 10 cm box in the box at a random yaw per seed; the vision pipeline's cluster
gives the pick point and principal axis; one pick closing across the short side (the
vision_plus roll) and one closing along the length, each in a fresh world of the same seed.
Prints a markdown table of what was removed (the referee: resting outside the box).
"""

from __future__ import annotations

import argparse

import numpy as np

from mpc.experiment.box_rig import INNER, Rig
from mpc.experiment.box_strategies import Action, Vision, closing_yaw
from mpc.experiment.empty_box import attempt
from mpc.experiment.grasp import OBJECTS


def lying_box(rng: np.random.Generator) -> dict:
    (x0, y0), (x1, y1) = INNER
    return {"name": "box", **OBJECTS["box"], "orientation": [90.0, 0.0, float(rng.uniform(-90, 90))],
            "position": [(x0 + x1) / 2, (y0 + y1) / 2, 0.3]}


def trial(seed: int, across: bool) -> tuple[bool, float]:
    rng = np.random.default_rng(seed)
    rig = Rig(rng, seed, contents=[lying_box(rng)])
    try:
        vision = Vision(rng)
        (cluster,) = vision.look(rig)
        yaw = closing_yaw(cluster.points)
        if not across:
            yaw = yaw - 90.0 if yaw > 0 else yaw + 90.0
        c = cluster.centroid
        attempt(rig, Action("pick", (float(c[0]), float(c[1])), yaw=yaw), 0)
        return not rig.remaining(), yaw
    finally:
        rig.world.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    args = ap.parse_args()
    rows = {"across the short side (principal-axis roll)": [], "along the length": []}
    for seed in range(args.seeds):
        for label, across in zip(rows, (True, False), strict=True):
            rows[label].append(trial(seed, across)[0])
    print("| closing | removed |")
    print("|---|---|")
    for label, ok in rows.items():
        print(f"| {label} | {sum(ok)}/{len(ok)} |")


if __name__ == "__main__":
    main()
