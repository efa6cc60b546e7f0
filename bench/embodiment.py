"""Benchmark: `mpc embodiment init` and `mpc embodiment check` for a 7-DOF arm (pybullet_data's
Panda; goals: init under 30 s, check under 10 s on 2 cores). Each command runs in a fresh
process, as a user runs it, so the times include Python's and pybullet's start.
Run: .venv/bin/python bench/embodiment.py [--repeat 3] [--urdf PATH]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pybullet_data

ROOT = Path(__file__).resolve().parents[1]


def timed(*args: str) -> float:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "mpc", *args], check=True, env=env,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--urdf", default=str(Path(pybullet_data.getDataPath()) / "franka_panda"
                                              / "panda.urdf"))
    args = parser.parse_args()
    inits, checks = [], []
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "bench_robot.yaml")
        for _ in range(args.repeat):  # interleaved: the machine's load hits both alike
            inits.append(timed("embodiment", "init", args.urdf, "--name", "bench_robot", "-o", out))
            checks.append(timed("embodiment", "check", out))
    print(f"| command | median of {args.repeat} | min | goal |")
    print("|---|---:|---:|---:|")
    print(f"| `mpc embodiment init` | {statistics.median(inits):.1f} s | {min(inits):.1f} s | 30 s |")
    print(f"| `mpc embodiment check` | {statistics.median(checks):.1f} s | {min(checks):.1f} s | 10 s |")


if __name__ == "__main__":
    main()
