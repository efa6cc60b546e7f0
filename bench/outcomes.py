"""Benchmark: the grasp campaign's outcomes trial by trial, to pair two versions of the physics.

    .venv/bin/python bench/outcomes.py OUT.json [--readings nominal,perturbed] [--workers 2]
    .venv/bin/python bench/outcomes.py --compare BEFORE.json AFTER.json

Runs `mpc.experiment.grasp.trials(10, sweep_trials=0)` (the campaign's trials: ten objects,
naive and robust) for the given readings, campaign seed 0, and writes each trial's key, success,
grasp status and lift height to OUT.json. `--compare` prints the successes per condition of two
such files and the trials whose outcome changed.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path


def run(out: Path, readings: list[str], workers: int) -> None:
    from mpc.experiment.campaign import run_campaign
    from mpc.experiment.grasp import grasp_trial, trials

    todo = [t for t in trials(10, sweep_trials=0) if t["reading"] in readings]
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        records = run_campaign(Path(tmp), todo, grasp_trial, seed=0, workers=workers)
        wall = time.perf_counter() - t0
    rows = {r["key"]: {"success": bool(r["result"].get("success")),
                       "grasp": r["result"].get("grasp"), "dz": r["result"].get("dz"),
                       "condition": r["trial"]["condition"]} for r in records}
    out.write_text(json.dumps({"wall": wall, "trials": rows}, indent=1, sort_keys=True) + "\n")


def compare(before: Path, after: Path) -> None:
    a, b = (json.loads(p.read_text())["trials"] for p in (before, after))
    per: dict[str, list[int]] = {}
    for key, row in a.items():
        cell = per.setdefault(row["condition"], [0, 0, 0])
        cell[0] += row["success"]
        cell[1] += b[key]["success"]
        cell[2] += 1
    for cond, (x, y, n) in sorted(per.items()):
        print(f"{cond}: {x} -> {y} of {n}")
    changed = [k for k in a if a[k]["success"] != b[k]["success"]]
    print(f"{len(changed)} of {len(a)} trials changed outcome:")
    for k in changed:
        print(f"  {k}: {a[k]['success']} ({a[k]['grasp']}, dz {a[k]['dz']}) -> "
              f"{b[k]['success']} ({b[k]['grasp']}, dz {b[k]['dz']})")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", type=Path)
    ap.add_argument("--readings", default="nominal,perturbed")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--compare", nargs=2, type=Path)
    args = ap.parse_args()
    if args.compare:
        compare(*args.compare)
    else:
        run(args.out, args.readings.split(","), args.workers)


if __name__ == "__main__":
    main()
