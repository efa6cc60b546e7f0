"""Benchmark: grasp-campaign throughput (trials per minute) at 1 and 2 workers, as markdown.

    .venv/bin/python bench/campaign.py [--trials-per-condition N] [--objects box,duck] [--workers 1,2]

Each worker count runs the same trials (the same seeds) into a fresh temporary directory; the
efficiency is throughput(n) / (n * throughput(1)). Other load on the machine lowers it.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from mpc.experiment.campaign import run_campaign
from mpc.experiment.grasp import grasp_trial, trials


def measure(workers: int, per_condition: int, objects: list[str]) -> tuple[int, float, int]:
    """(trials, wall seconds, successes) of one fresh campaign with `workers` processes."""
    todo = trials(per_condition, objects, readings=("nominal", "perturbed"))
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        records = run_campaign(Path(tmp), todo, grasp_trial, seed=0, workers=workers)
        wall = time.perf_counter() - t0
    return len(records), wall, sum(bool(r["result"].get("success")) for r in records)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials-per-condition", type=int, default=2)
    ap.add_argument("--objects", default="box,cylinder")
    ap.add_argument("--workers", default="1,2")
    args = ap.parse_args()
    objects = args.objects.split(",")
    rows, base = [], None
    for n in [int(w) for w in args.workers.split(",")]:
        count, wall, ok = measure(n, args.trials_per_condition, objects)
        rate = 60.0 * count / wall
        base = base or rate / n
        rows.append(f"| {n} | {count} | {wall:.1f} | {rate:.1f} | {rate / (n * base):.2f} | {ok} |")
    print("| workers | trials | wall s | trials/min | parallel efficiency | successes |")
    print("|---|---|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
