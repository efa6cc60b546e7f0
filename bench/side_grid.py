"""Bench: side, tilted and top approaches to tall and small objects over each robot's reach.

For each robot, object, approach and position: what `mpc compile` says (accepted, MPC503,
MPC350 or another error), whether MPC503 is true (an independent IK check of the stand-off and
grasp poses the bundle holds, from home and from 64 random seeds over the joint ranges), and,
with `--run`, whether `mpc run` (seed 0) lifts the object >= 10 cm with it upright (< 15 deg)
when the tool rises LIFT (15 cm) from the grasp point.
A grid, not a test; its table is summarised in docs/APPROACHES.md.

    nice .venv/bin/python bench/side_grid.py [--run] [--workers 2] [--robots melfa,panda]
        [--objects can,box] [--approaches +x,-y] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np
import yaml

OBJECTS: dict[str, dict[str, Any]] = {
    "can": {"shape": "cylinder", "size": [0.03, 0.12], "mass": 0.15},
    "bottle": {"shape": "cylinder", "size": [0.03, 0.15], "mass": 0.15},
    "box": {"shape": "box", "size": [0.05, 0.05, 0.16], "mass": 0.15},
    "cube": {"shape": "box", "size": [0.04, 0.04, 0.04], "mass": 0.05},
}
H = 0.70710678
APPROACHES: dict[str, list[float]] = {
    "+x": [1, 0, 0], "-x": [-1, 0, 0], "+y": [0, 1, 0], "-y": [0, -1, 0],
    "t+y": [0, H, -H], "t+x": [H, 0, -H], "top": [0, 0, -1],
}
# where each robot's README/description says it reaches (its workspace box, tool down): the
# centre, the near and far edges, and the two x ends, 2 cm inside the box
POSITIONS: dict[str, list[tuple[float, float]]] = {
    "melfa": [(0.2, 0.55), (0.02, 0.5), (0.38, 0.6), (0.2, 0.64)],
    "panda": [(0.2, 0.55), (-0.08, 0.5), (0.48, 0.6), (0.2, 0.7)],
    "iiwa": [(0.2, 0.55), (-0.08, 0.5), (0.48, 0.6), (0.2, 0.7)],
    "uji": [(0.2, 0.55), (-0.08, 0.5), (0.48, 0.6), (0.2, 0.73)],
}
LIFT = 0.15  # m: the carry's rise; success needs >= 0.10 of it


def task(obj: str, approach: list[float], xy: tuple[float, float],
         grasp_z: float | None = None) -> dict[str, Any]:
    """The grid's task: grasp `obj` at `xy` along `approach` and lift the tool LIFT above the
    grasp point (`grasp_z`, the tool's height there; the object's centre until compiled: a
    grasp from above a tall object closes above its centre, nearer its top)."""
    sys.path.insert(0, "tests")
    from support import grasp_and_carry

    data = OBJECTS[obj]
    z = data["size"][1] / 2 if data["shape"] == "cylinder" else data["size"][2] / 2
    pos = [xy[0], xy[1], z]
    up = pos[2] if grasp_z is None else grasp_z
    return grasp_and_carry(f"grid_{obj}", {"name": obj, **data, "position": pos,
                                           "approach": approach},
                           [[pos[0], pos[1], round(up + LIFT, 6)]], carry="lift_object",
                           carry_timeout=15)


def compile_case(robot: str, obj: str, app: str, xy: tuple[float, float]) -> dict[str, Any]:
    from mpc.asm.read import read_bytes
    from mpc.lower import compile_asm

    asm, diags = read_bytes(yaml.safe_dump(task(obj, APPROACHES[app], xy)).encode(), "g.yaml")
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, robot)
    grasp = None if bundle is None else next(
        (s["params"].get("approach_to") for s in bundle["fsm"]["states"]
         if s["name"] == "grasp_object"), None)
    if grasp is not None and abs(grasp[2] - asm_z(obj)) > 1e-9:  # lift from the grasp point
        asm, diags = read_bytes(yaml.safe_dump(task(obj, APPROACHES[app], xy, grasp[2])).encode(),
                                "g.yaml")
        assert asm is not None, diags
        bundle, diags = compile_asm(asm, robot)
    codes = [d.code.code for d in diags if d.code.code.startswith(("MPC3", "MPC5"))]
    errors = [d.code.code for d in diags if d.level == "error"] if bundle is None else []
    out = {"robot": robot, "object": obj, "approach": app, "xy": list(xy), "codes": codes,
           "errors": errors, "bundle": bundle,
           "messages": [d.message for d in diags if d.code.code == "MPC503"]}
    if bundle is not None and "MPC503" in codes:  # is it true?
        out["ik"] = independent_ik(robot, bundle)
    return out


def asm_z(obj: str) -> float:
    """The object's centre height (m) as `task` places it."""
    data = OBJECTS[obj]
    return data["size"][1] / 2 if data["shape"] == "cylinder" else data["size"][2] / 2


def independent_ik(robot: str, bundle: dict[str, Any]) -> dict[str, bool]:
    """Whether the arm reaches the approach (stand-off) and preshape (close) waypoints, from
    home and 64 random seeds (numpy DLS, 400 iterations, 1e-4 tolerance)."""
    from mpc.lower import reach
    from mpc.lower.embodiment import require
    from mpc.sim.robot.robot import quat_to_matrix

    emb = require(robot)
    p = reach.probe(emb)
    r = p.robot
    lo, hi = r.lower[r._arm_dof], r.upper[r._arm_dof]
    rng = np.random.default_rng(1)
    seeds = [r.home, *(lo + (hi - lo) * rng.uniform(0, 1, len(lo)) for _ in range(64))]
    out = {}
    for state in bundle["fsm"]["states"][:2]:
        wps = state["params"].get("waypoints") or []
        if not wps:
            continue
        w = wps[-1]
        rot = quat_to_matrix(w["orientation"]) if w.get("orientation") else None
        ok = False
        for s in seeds:
            _, err = r.chain.ik(w["position"], rot, s, lo, hi, iterations=400)
            if err < 1e-4:
                ok = True
                break
        out[state["name"]] = ok
    return out


def one_case(robot: str, obj: str, app: str, xy: tuple[float, float],
             ran: bool) -> dict[str, Any]:
    r = compile_case(robot, obj, app, xy)
    if ran and r["bundle"] is not None and robot != "uji":
        r["run"] = run_case(r)
    r.pop("bundle")
    return r


def run_case(case: dict[str, Any]) -> dict[str, Any]:
    from support import tilt_deg

    from mpc.sim.execution.runner import run

    trace = run(case["bundle"], seed=0, max_time=60)
    o = trace["objects"][case["object"]]
    p0, p1 = (np.array(o[k]["position"]) for k in ("initial", "final"))
    lift = float(p1[2] - p0[2])
    tilt = tilt_deg(o["final"]["orientation"])
    return {"outcome": trace["outcome"], "reason": trace.get("reason"), "lift": round(lift, 3),
            "tilt": round(tilt, 1), "ok": lift >= 0.10 and tilt < 15}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--robots", default="melfa,panda,iiwa,uji")
    ap.add_argument("--objects", default=",".join(OBJECTS))
    ap.add_argument("--approaches", default=",".join(APPROACHES))
    ap.add_argument("--positions", default="")
    ap.add_argument("--json", default="")
    a = ap.parse_args()
    sys.path.insert(0, "tests")
    cases = []
    for robot in a.robots.split(","):
        pos = POSITIONS[robot]
        if a.positions:
            pos = [pos[int(k)] for k in a.positions.split(",")]
        for obj in a.objects.split(","):
            for app in a.approaches.split(","):
                for xy in pos:
                    cases.append((robot, obj, app, xy))
    results = []
    with ProcessPoolExecutor(a.workers) as ex:  # each case compiled and run in one task
        for r in ex.map(one_case, *zip(*cases, strict=True), [a.run] * len(cases)):
            results.append(r)
            show(r)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)


def show(r: dict[str, Any]) -> None:
    """One line: robot, object, approach, position, what compile said, the independent IK
    (approach stand-off, close stand-off: y/n) of an MPC503 case, and the run."""
    run = r.get("run")
    said = "refused " + ",".join(r["errors"]) if r["errors"] else (
        "MPC503" if "MPC503" in r["codes"] else "ok")
    ik = r.get("ik", {})
    ran = "" if run is None else (
        f"{'LIFT' if run['ok'] else 'fail'} {run['lift']:.3f} m {run['tilt']:.0f} deg "
        f"{(run['reason'] or '')[:70]}")
    print(f"{r['robot']:6} {r['object']:6} {r['approach']:4} {r['xy']!s:13} "
          f"{said:14} ik={''.join('y' if v else 'n' for v in ik.values()):3} {ran}", flush=True)


if __name__ == "__main__":
    main()
