"""Benchmark `mpc validate`: ASMs of 1,000 / 10,000 / 100,000 states, and the cold start on Fig. 2.

Run: .venv/bin/python bench/validate.py [--sizes 1000,10000,100000] [--repeat 10]
                                         [--warnings 10000,100000] [--print-repeat 3]
Each size runs in its own process; peak memory is that process's maximum resident set size.
`--warnings`: printing diagnostics, a chain whose every state draws a warning, validated with
`--format text` and `--format json` (interleaved, output to /dev/null); `--sizes ""` skips the rest.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from asms import chain, warning_chain  # noqa: E402

MEASURE = """
import resource, sys, time
t = time.perf_counter()
from mpc.cli import main
code = main(["validate", "--format", "json", sys.argv[1]])
wall = time.perf_counter() - t
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(f"{wall:.3f} {peak:.1f} {code}", file=sys.stderr)
"""


def write(n: int, kind: str, folder: Path) -> Path:
    from mpc.asm.write_xml import to_xml

    if kind == "warnings":
        path = folder / f"warnings{n}.xml"
        path.write_text(to_xml(warning_chain(n)))
        return path
    data = chain(n)
    path = folder / f"chain{n}.{kind}"
    if kind == "xml":
        path.write_text(to_xml(data))
    else:
        import yaml

        events = [{**t, "events": [e["type"] if e["type"] != "timeout" else {"timeout": {"duration": 10.0}}
                                   for e in t["events"]]} for t in data["transitions"]]
        path.write_text(yaml.safe_dump({"statemachine": {**data, "transitions": events}}, sort_keys=False))
    return path


def generate(n: int, kind: str, folder: Path) -> Path:
    """Write the file in a child process: a child inherits its parent's peak RSS figure on Linux
    (fork copies the accounting), so the parent must stay small for the figures to be true."""
    subprocess.run([sys.executable, __file__, "--write", f"{n},{kind},{folder}"], check=True, cwd=ROOT)
    return folder / (f"warnings{n}.xml" if kind == "warnings" else f"chain{n}.{kind}")


def measure(path: Path) -> tuple[float, float]:
    out = subprocess.run([sys.executable, "-c", MEASURE, str(path)], capture_output=True, text=True,
                         cwd=ROOT, check=False)
    wall, peak, _ = out.stderr.strip().splitlines()[-1].split()
    return float(wall), float(peak)


def timed(cmd: list[str]) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, capture_output=True, check=False, cwd=ROOT)
    return time.perf_counter() - t


def printing(sizes: list[int], repeat: int) -> None:
    """Text against JSON output of n - 1 warnings: medians of interleaved runs."""
    print("\n| states | warnings | text | json | text / json |")
    print("|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            path = str(generate(n, "warnings", Path(tmp)))
            runs: dict[str, list[float]] = {"text": [], "json": []}
            for _ in range(repeat):
                for fmt, times in runs.items():
                    t = time.perf_counter()
                    subprocess.run([sys.executable, "-m", "mpc", "validate", "--format", fmt, path],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT,
                                   check=False)
                    times.append(time.perf_counter() - t)
            text, json_ = statistics.median(runs["text"]), statistics.median(runs["json"])
            print(f"| {n:,} | {n - 1:,} | {text:.2f} s | {json_:.2f} s | {text / json_:.2f}x |",
                  flush=True)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--sizes", default="1000,10000,100000")
    parser.add_argument("--repeat", type=int, default=10)
    parser.add_argument("--warnings", default="10000,100000")
    parser.add_argument("--print-repeat", type=int, default=3)
    parser.add_argument("--write", help=argparse.SUPPRESS)  # internal: N,KIND,FOLDER
    args = parser.parse_args()
    if args.write:
        n, kind, folder = args.write.split(",", 2)
        write(int(n), kind, Path(folder))
        return
    if args.warnings:
        printing([int(n) for n in args.warnings.split(",")], args.print_repeat)
    if not args.sizes:
        return
    mpc = str(Path(sys.executable).with_name("mpc"))
    with tempfile.TemporaryDirectory() as tmp:
        print("| states | format | file size | validate wall | per 1k states | peak RSS |")
        print("|---:|---|---:|---:|---:|---:|")
        for n in map(int, args.sizes.split(",")):
            for kind in ("xml", "yaml"):
                path = generate(n, kind, Path(tmp))
                wall, peak = measure(path)
                size = path.stat().st_size / 2**20
                print(f"| {n:,} | {kind} | {size:.1f} MiB | {wall:.2f} s | {wall / n * 1000:.3f} s "
                      f"| {peak:.0f} MiB |", flush=True)
    fig2 = str(ROOT / "tasks" / "grasp_and_lift.xml")
    imports = [sys.executable, "-c", "import click, lxml.etree, jsonschema, networkx, yaml"]
    ours, theirs = [], []
    for _ in range(args.repeat):  # interleaved, so both see the same machine load
        ours.append(timed([mpc, "validate", fig2]))
        theirs.append(timed(imports))
    a, b = statistics.median(ours), statistics.median(theirs)
    print(f"\ncold start (median of {args.repeat}): mpc validate Fig. 2 {a * 1000:.0f} ms; "
          f"import click, lxml.etree, jsonschema, networkx, yaml {b * 1000:.0f} ms; ratio {a / b:.2f}")


if __name__ == "__main__":
    main()
