"""Benchmark: lowering time for generated ASMs of 1,000 / 10,000 / 100,000 states.

Each ASM is a chain of move states with a path, every one with a success transition to the next
and a timeout to the failure state. Run: .venv/bin/python bench/compile.py [--target melfa]
[--sizes 1000,10000,100000]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from asms import chain

from mpc import bundle
from mpc.asm.model import Asm, SpanTable
from mpc.lower import load_embodiment, lower


def measure(n: int, target: str) -> tuple[float, float, float, int]:
    """Seconds to build the model, to lower it, to build and dump the bundle; bundle bytes."""
    embodiment, _ = load_embodiment(target)
    assert embodiment is not None
    data = chain(n)
    t0 = time.perf_counter()
    asm = Asm.from_data(data, SpanTable(f"chain{n}.yaml"))
    t1 = time.perf_counter()
    fsm, diags = lower(asm, embodiment)
    t2 = time.perf_counter()
    assert fsm is not None, diags[:3]
    text = bundle.dumps(bundle.build(asm, fsm, embodiment, b""))
    t3 = time.perf_counter()
    return t1 - t0, t2 - t1, t3 - t2, len(text)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", default="melfa")
    parser.add_argument("--sizes", default="1000,10000,100000")
    args = parser.parse_args()
    print(f"target {args.target}")
    print(f"{'states':>8}  {'model s':>8}  {'lower s':>8}  {'bundle s':>8}  {'us/state':>8}  "
          f"{'MB':>7}")
    for n in (int(s) for s in args.sizes.split(",")):
        model, low, out, size = measure(n, args.target)
        per = (model + low + out) / n * 1e6
        print(f"{n:>8}  {model:>8.3f}  {low:>8.3f}  {out:>8.3f}  {per:>8.1f}  {size / 1e6:>7.1f}")


if __name__ == "__main__":
    main()
