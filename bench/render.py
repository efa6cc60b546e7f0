"""Benchmark of the render stage: DOT source and SVG time for ASMs of 10/100/1000 states.

    .venv/bin/python bench/render.py [--sizes 10 100 1000] [--no-svg] [--out DIR]
"""

from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from mpc.asm.vocabulary import PRIMITIVE, PRIMITIVES
from mpc.render import render_to_file, to_dot, to_mermaid


def synthetic_asm(n: int) -> dict[str, Any]:
    """A chain of n-2 primitive states, each with a failure branch, then success/failure ends."""
    body = max(n - 2, 1)
    states: list[dict[str, Any]] = []
    for i in range(body):
        kind = PRIMITIVES[i % len(PRIMITIVES)]
        state: dict[str, Any] = {"name": f"s{i:04d}_{kind}", "type": kind}
        spec = PRIMITIVE[kind]
        if spec.arm_motion and "movement" in spec.parameters:
            state["movement"] = "guarded"
        if "path" in spec.required:
            state["path"] = [{"position": [0.1 * (i % 5), 0.5, 0.2]}]
        states.append(state)
    states += [{"name": "success_end", "type": "success"}, {"name": "fail_end", "type": "failure"}]
    transitions = []
    for i in range(body):
        nxt = states[i + 1]["name"] if i + 1 < body else "success_end"
        transitions.append(
            {"origin": states[i]["name"], "destination": nxt, "events": [{"type": "success"}]}
        )
        transitions.append(
            {"origin": states[i]["name"], "destination": "fail_end",
             "events": [{"type": "timeout", "duration": 10.0}]}
        )  # fmt: skip
    return {"name": f"chain_{n}", "initial": states[0]["name"], "states": states,
            "transitions": transitions}  # fmt: skip


def _time(fn: Any) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000])
    parser.add_argument("--no-svg", action="store_true", help="skip layout with the dot program")
    parser.add_argument("--out", type=Path, default=Path("/tmp"), help="where SVGs go")
    args = parser.parse_args()
    svg = not args.no_svg and shutil.which("dot") is not None
    print(f"{'states':>7} {'edges':>6} {'DOT (ms)':>9} {'Mermaid (ms)':>13} {'SVG (s)':>8}")
    for n in args.sizes:
        asm = synthetic_asm(n)
        t_dot = _time(lambda asm=asm: to_dot(asm)) * 1e3
        t_mmd = _time(lambda asm=asm: to_mermaid(asm)) * 1e3
        out = args.out / f"mpc_bench_render_{n}.svg"
        t_svg = f"{_time(lambda asm=asm, out=out: render_to_file(asm, out)):8.2f}" if svg else (
            f"{'-':>8}"
        )
        print(f"{len(asm['states']):>7} {len(asm['transitions']):>6} {t_dot:>9.1f} "
              f"{t_mmd:>13.1f} {t_svg}")  # fmt: skip
    if not svg:
        print("(SVG skipped: no 'dot' program or --no-svg)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
