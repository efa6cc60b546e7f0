"""Check: where the objects a box-emptying run leaves lie (Sec. 5.2), for given runs.

    .venv/bin/python bench/box_last.py explore:1430888079 random:4168365637 [--cap N]

--cap defaults to the campaign's (mpc.experiment.box_rig.ATTEMPT_CAP).

Each argument is STRATEGY:SEED (a trial's seed, as results.jsonl records it). Runs them two at
a time and prints per run how it ended, its attempts and probes, and per object left its
resting point, top and gap to the nearest wall (the referee's ground truth), then the last
attempts of its log.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import multiprocessing
from typing import Any

from mpc.experiment.box_rig import ATTEMPT_CAP
from mpc.experiment.empty_box import empty_box_trial


def one(arg: str, cap: int) -> tuple[str, dict[str, Any]]:
    name, seed = arg.split(":")
    return arg, empty_box_trial({"seed": int(seed), "condition": name, "attempt_cap": cap})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--cap", type=int, default=ATTEMPT_CAP)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--tail", type=int, default=6)
    args = ap.parse_args()
    ctx = multiprocessing.get_context("forkserver")
    with cf.ProcessPoolExecutor(args.workers, mp_context=ctx) as pool:
        for arg, res in pool.map(one, args.runs, [args.cap] * len(args.runs)):
            print(f"== {arg}: {res['ended']}, {res['total_attempts']} attempts, "
                  f"{res['probes']} probes, left {res['left_at']}")
            for e in res["log"][-args.tail:]:
                print("  ", e["action"], e["point"], e["yaw"], e["left"], e["final_state"],
                      e["removed"], e.get("probe"), e["notes"][-2:])


if __name__ == "__main__":
    main()
