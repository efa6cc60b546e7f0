"""Simulation stage: run traces, plain JSON-serialisable dicts, and their text for people.

A trace (`runner.run`'s result) holds, in ASM vocabulary so a task planner can reason about it:
`outcome` (success / failure), `final_state`, `reason`, `visited` (ASM states in order),
`transitions` ([{index, origin, destination, events, time}]), `states` (one entry per visit:
entered, left, controller, implementation, status, the controller's notes), `injected`,
`objects` ({name: {initial, final}} ground-truth poses of the objects and of the obstacles that
have a mass), `obstacles` (the same for every obstacle, static ones included: a user checks that
a wall was not moved), `sim_time_s`, `wall_time_s`, `seed`,
`bundle_sha256`, `target`, `task`, `scene`, `noise`, `max_time_s`. Everything but `wall_time_s`
is a function of bundle + scene + seed (floats rounded to 6 decimals).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np

FORMAT = "mpc-trace"
VERSION = "1.0"
DIGITS = 6


def rounded(value: Any, digits: int = DIGITS) -> Any:
    """`value` with every float rounded (numpy scalars and arrays become plain lists/floats)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, np.floating | float):
        v = round(float(value), digits)
        return 0.0 if v == 0 else v  # no "-0.0"
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, Mapping):
        return {str(k): rounded(v, digits) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [rounded(v, digits) for v in value]
    return value


def pose_data(pose: tuple[Iterable[float], Iterable[float]]) -> dict[str, list[float]]:
    """{position, orientation} of a (position, quaternion) pair, rounded."""
    pos, orn = pose
    return {"position": rounded(list(pos)), "orientation": rounded(list(orn))}


class Executed(Protocol):
    """What a trace records of an execution (mpc.sim.execution.runner.Execution after `execute`)."""

    outcome: str | None
    reason: str
    visits: list[dict[str, Any]]
    transitions: list[dict[str, Any]]
    injected: list[dict[str, Any]]


def build(bundle: Mapping[str, Any], execution: Executed, *, seed: int, scene: str,
          noise: Mapping[str, float], max_time: float,
          objects: Mapping[str, Mapping[str, Any]], sim_time: float, wall: float,
          obstacles: Mapping[str, Mapping[str, Any]] | None = None) -> dict[str, Any]:
    """The trace of `execution` (the one trace builder: `runner.run` and experiments use it).

    `objects` maps each tracked object to its `{initial, final}` poses (pose_data), `obstacles`
    each obstacle (static ones too); `scene` says where the world came from; `wall` is the wall
    time of the execution in seconds."""
    return {
        "format": FORMAT, "version": VERSION,
        "task": bundle["asm"].get("name") or Path(bundle["source"]["file"]).stem,
        "target": bundle["target"], "bundle_sha256": bundle["integrity"], "seed": seed,
        "scene": scene, "noise": rounded(dict(noise)), "max_time_s": rounded(float(max_time)),
        "outcome": execution.outcome, "final_state": execution.visits[-1]["state"],
        "reason": execution.reason,
        "visited": [v["asm_state"] for v in execution.visits],
        "transitions": execution.transitions,
        "states": execution.visits,
        "injected": execution.injected,
        "objects": {n: dict(poses) for n, poses in objects.items()},
        "obstacles": {n: dict(poses) for n, poses in (obstacles or {}).items()},
        "sim_time_s": rounded(sim_time), "wall_time_s": round(wall, 3),
    }


def object_motion(initial: Mapping[str, Any], final: Mapping[str, Any],
                  names: Sequence[str]) -> dict[str, dict[str, Any]]:
    """`{name: {initial, final}}` for the objects `names`, from two snapshots of poses."""
    return {n: {"initial": initial[n], "final": final[n]} for n in names}


def dumps(trace: Mapping[str, Any]) -> str:
    """A trace's file text: JSON, keys sorted, 2-space indent, trailing newline; a non-finite
    number (a pose after a physics blow-up) is null (mpc.fileio.finite)."""
    from mpc.fileio import json_text

    return json_text(trace, indent=2, sort_keys=True) + "\n"


def write(path: str | Path, trace: Mapping[str, Any]) -> None:
    """Write a trace file by the output rule of mpc.fileio (`mpc run --trace`, experiments)."""
    from mpc.fileio import write_atomic

    write_atomic(path, dumps(trace))


def without_wall_time(trace: Mapping[str, Any]) -> dict[str, Any]:
    """The deterministic part of a trace (everything but `wall_time_s`)."""
    return {k: v for k, v in trace.items() if k != "wall_time_s"}


# --- text -------------------------------------------------------------------------------------


def _vec(v: Iterable[float]) -> str:
    return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"


def _state_line(visit: Mapping[str, Any], after: Mapping[str, Any] | None, width: int) -> str:
    what = visit.get("primitive") or ""
    if visit.get("implementation"):
        what = f"{what} -> {visit['implementation']}"
    elif visit.get("terminal"):
        what = f"{visit['terminal']} state"
    line = f"{visit['entered']:8.3f} s  {visit['state']:<{width}}  {what}"
    if after is not None:
        line += f"   (after {' + '.join(after['events'])})"
    return line


def _motion_lines(kind: str, bodies: Mapping[str, Any]) -> list[str]:
    lines = []
    for name, poses in bodies.items():
        p0, p1 = poses["initial"]["position"], poses["final"]["position"]
        moved = float(np.linalg.norm(np.subtract(p1, p0)))
        lines.append(f"{kind} {name}: {_vec(p0)} -> {_vec(p1)}, moved {moved:.3f} m")
    return lines


def trace_text(trace: Mapping[str, Any], *, notes: bool = True) -> str:
    """A run for people: each state entered with its time and the events that moved the run
    on to it, the controllers' notes (when `notes`), the outcome and the objects' motion."""
    head = (f"{trace.get('task') or 'task'} on {trace.get('target')}, seed {trace.get('seed')}"
            f" ({trace.get('scene')})")
    lines = [head]
    visits = list(trace.get("states") or [])
    width = max([len(v["state"]) for v in visits] + [8])
    transitions = list(trace.get("transitions") or [])
    for k, visit in enumerate(visits):  # every visit after the first follows a transition
        after = transitions[k - 1] if 0 < k <= len(transitions) else None
        lines.append(_state_line(visit, after, width))
        for inj in visit.get("injected") or []:
            lines.append(f"{'':12}{inj['time']:8.3f} injected {inj['fault']}")
        if notes:
            lines.extend(f"{'':12}{note}" for note in visit.get("notes") or [])
    lines.append(f"outcome: {trace.get('outcome')}: {trace.get('reason')}")
    sim, wall = float(trace.get("sim_time_s") or 0.0), float(trace.get("wall_time_s") or 0.0)
    rtf = f" ({sim / wall:.1f}x real time)" if wall > 0 else ""
    lines.append(f"simulated {sim:.2f} s in {wall:.2f} s{rtf}")
    lines.extend(_motion_lines("object", trace.get("objects") or {}))
    lines.extend(_motion_lines("obstacle", trace.get("obstacles") or {}))
    return "\n".join(lines) + "\n"
