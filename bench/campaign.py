"""Benchmark: grasp-campaign throughput (trials per minute) at 1 and 2 workers, as markdown.

    .venv/bin/python bench/campaign.py [--trials-per-condition N] [--objects box,duck]
                                       [--workers 1,2] [--baseline TREE] [--repeat R]

Each worker count runs the same trials (the same seeds) into a fresh temporary directory; the
efficiency is throughput(n) / (n * throughput(1)). Other load on the machine lowers it.

`--baseline TREE` (a checkout of the code to compare against, e.g. `git worktree add /tmp/base
main`) measures before (TREE's mpc) and after (this tree's mpc) interleaved: for each repeat and
worker count, one campaign of each in a fresh process, so both see the same load; the table
gives both rates and their ratio (the median over the repeats), and the CPU seconds a trial took
(the campaign's process, its fork server if any and its workers, forked by either: what other
load on the machine changes least).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve()


def measure(workers: int, per_condition: int, objects: list[str]) -> tuple[int, float, int]:
    """(trials, wall seconds, successes) of one fresh campaign with `workers` processes."""
    from mpc.experiment.campaign import run_campaign
    from mpc.experiment.grasp import grasp_trial, trials

    try:
        todo = trials(per_condition, objects, readings=("nominal", "perturbed"))
    except TypeError:  # a tree from before the readings (its conditions: these two)
        todo = trials(per_condition, objects)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        records = run_campaign(Path(tmp), todo, grasp_trial, seed=0, workers=workers)
        wall = time.perf_counter() - t0
    return len(records), wall, sum(bool(r["result"].get("success")) for r in records)


def pool_cpu() -> float:
    """CPU seconds of this process and of the campaign's workers: those it forked itself and
    reaped (getrusage of its children: a tree that forks its workers) and those a fork server
    forked and reaped (the server's own and its children's, Linux /proc; the server itself is
    not yet reaped, so nothing counts twice)."""
    import resource
    from multiprocessing import forkserver

    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    own = time.process_time() + children.ru_utime + children.ru_stime
    pid = getattr(forkserver._forkserver, "_forkserver_pid", None)
    stat = Path(f"/proc/{pid}/stat")
    if pid is None or not stat.exists():
        return own
    time.sleep(0.3)  # the server reaps its workers on SIGCHLD
    fields = stat.read_text().rsplit(")", 1)[1].split()
    ticks = sum(int(fields[k]) for k in (11, 12, 13, 14))  # utime stime cutime cstime
    return own + ticks / os.sysconf("SC_CLK_TCK")


def measure_in(tree: Path, workers: int, per_condition: int, objects: list[str]
               ) -> tuple[int, float, int, float]:
    """`measure` in a fresh process whose `mpc` is the one in `tree` (imports and all), and the
    CPU seconds it took with its fork server and workers (what other load changes least)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tree), os.environ.get(
        "PYTHONPATH", "")]).rstrip(os.pathsep)}
    out = subprocess.run(
        [sys.executable, str(HERE), "--one", str(workers), "--trials-per-condition",
         str(per_condition), "--objects", ",".join(objects)],
        env=env, cwd=tree, check=True, capture_output=True, text=True).stdout
    count, wall, ok, cpu = json.loads(out.strip().splitlines()[-1])
    return int(count), float(wall), int(ok), float(cpu)


def table(workers: list[int], per_condition: int, objects: list[str]) -> list[str]:
    """The plain benchmark: one campaign per worker count, in this process."""
    rows, base = [], None
    for n in workers:
        count, wall, ok = measure(n, per_condition, objects)
        rate = 60.0 * count / wall
        base = base or rate / n
        rows.append(f"| {n} | {count} | {wall:.1f} | {rate:.1f} | {rate / (n * base):.2f} | {ok} |")
    return ["| workers | trials | wall s | trials/min | parallel efficiency | successes |",
            "|---|---|---|---|---|---|", *rows]


def compare(baseline: Path, workers: list[int], per_condition: int, objects: list[str],
            repeat: int) -> list[str]:
    """Before (`baseline`) and after (this tree), interleaved; medians over `repeat` rounds."""
    after = HERE.parent.parent
    rates: dict[tuple[str, int], list[float]] = {}
    cpu: dict[tuple[str, int], list[float]] = {}
    ok: dict[tuple[str, int], int] = {}
    for _ in range(repeat):
        for n in workers:
            for side, tree in (("before", baseline), ("after", after)):
                count, wall, good, seconds = measure_in(tree, n, per_condition, objects)
                rates.setdefault((side, n), []).append(60.0 * count / wall)
                cpu.setdefault((side, n), []).append(seconds / count)
                ok[(side, n)] = good
    rows = ["| workers | before trials/min | after trials/min | after / before | "
            "CPU s a trial before, after | successes before, after |", "|---|---|---|---|---|---|"]
    for n in workers:
        b, a = (statistics.median(rates[(s, n)]) for s in ("before", "after"))
        ratios = [y / x for x, y in zip(rates[("before", n)], rates[("after", n)], strict=True)]
        cb, ca = (statistics.median(cpu[(s, n)]) for s in ("before", "after"))
        rows.append(f"| {n} | {b:.1f} | {a:.1f} | {statistics.median(ratios):.2f} | "
                    f"{cb:.3f}, {ca:.3f} | {ok[('before', n)]}, {ok[('after', n)]} |")
    rows.append("")
    rows.append("rounds (trials/min, before / after): " + "; ".join(
        f"{n} workers: " + ", ".join(f"{x:.1f}/{y:.1f}" for x, y in zip(
            rates[("before", n)], rates[("after", n)], strict=True)) for n in workers))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials-per-condition", type=int, default=2)
    ap.add_argument("--objects", default="box,cylinder")
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--baseline", type=Path, help="a checkout to compare against (before)")
    ap.add_argument("--repeat", type=int, default=1, help="interleaved rounds with --baseline")
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)  # internal: one campaign, JSON
    args = ap.parse_args()
    objects = args.objects.split(",")
    if args.one is not None:
        print(json.dumps([*measure(args.one, args.trials_per_condition, objects), pool_cpu()]))
        return
    workers = [int(w) for w in args.workers.split(",")]
    if args.baseline is None:
        lines = table(workers, args.trials_per_condition, objects)
    else:
        lines = compare(args.baseline.resolve(), workers, args.trials_per_condition, objects,
                        args.repeat)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
