"""Lowering: `mpc embodiment check`, a description checked against its model loaded in pybullet
(after the static checks that `mpc compile` runs): the workspace's centre and corners reachable
by IK with a top-down tool and with a side approach, the hand's joints moving the fingertips,
links without inertia; every finding at the YAML key it concerns."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from mpc.diagnostics import (
    INIT_HAND,
    MODEL_LOAD,
    NO_INERTIA,
    SIDE_UNREACHABLE,
    UNREACHABLE_WORKSPACE,
    Diagnostic,
)
from mpc.lower.embodiment import finding_at, load_embodiment
from mpc.lower.model_check import Finding, model_path
from mpc.strictload import load_yaml

MIN_TRAVEL = 0.002  # m: a finger joint moving its pad less than this over its shapes moves nothing


def check(file: str) -> list[Diagnostic]:
    """Every finding of `mpc embodiment check FILE`: the loader's (strict YAML, schema,
    references, static model checks), then the model's, sorted by position."""
    embodiment, diags = load_embodiment(file)
    if embodiment is None:
        return diags
    source = Path(file)
    spans = load_yaml(source.read_bytes(), embodiment.file).spans
    return [finding_at(spans, path, code, msg, hint)
            for path, code, msg, hint in model_findings(embodiment.data, source.parent)]


def model_findings(data: Mapping[str, Any], base: Path) -> Iterator[Finding]:
    from mpc.sim.robot.robot import resolve_urdf
    from mpc.sim.world.world import pb

    urdf = str(data["model"]["urdf"])
    path = model_path(data, base)
    try:
        loadable = resolve_urdf(urdf if urdf.startswith("pybullet_data:") else str(path), base)
        from mpc.sim.robot.probe import Probe

        tf = data.get("task_frame") or {}
        probe = Probe(loadable, tf.get("base_position", (0, 0, 0)),
                      tf.get("base_orientation", (0, 0, 0)))
    except (pb.error, OSError, ValueError) as err:
        yield ("model", "urdf"), MODEL_LOAD, str(err), (
            "fix the model so that pybullet loads it")
        return
    with probe:
        yield from _inertia(probe, path)
        yield from _fingertips(probe, data["hand"], (data["sensors"].get("tactile") or {}))
        yield from _workspace(probe, data)


def _inertia(probe: Any, path: Path) -> Iterator[Finding]:
    """Links behind movable joints with no <inertial> (pybullet then invents 1 kg and a unit
    inertia) or with mass 0 (pybullet does not move them)."""
    from mpc.sim.robot.urdf import Urdf, UrdfError

    try:
        missing = set(Urdf(path).without_inertia) if path.suffix.lower() == ".urdf" else set()
    except UrdfError:
        missing = set()
    light = [j.child for j in probe.joints
             if j.movable and (j.child in missing or not probe.has_inertia(j.index))]
    if light:
        yield ("model", "urdf"), NO_INERTIA, (
            f"links without inertia behind movable joints: {', '.join(light)}"), (
            "give each an <inertial> (mass, inertia) in the URDF: without one pybullet "
            "assumes 1 kg and a unit inertia, with mass 0 it does not move the link")


def _fingertips(probe: Any, hand: Mapping[str, Any], tactile: Mapping[str, Any]) -> Iterator[Finding]:
    shapes = hand.get("shapes") or {}
    pads = [p for p in tactile.get("pads") or [] if p in probe.links]
    if "open" not in shapes or "closed" not in shapes or len(pads) < 2:
        return
    import numpy as np

    joints = [n for n in hand["joints"] if n in probe.by_name]
    if len(joints) != len(hand["joints"]):
        return
    spread = []  # the pads' mean distance from their centroid, open and closed
    for shape in ("open", "closed"):
        probe.set(dict(zip(joints, shapes[shape], strict=False)))
        centres = np.array([probe.centre(probe.links[p]) for p in pads])
        spread.append(float(np.linalg.norm(centres - centres.mean(axis=0), axis=1).mean()))
    if spread[0] - spread[1] < MIN_TRAVEL:
        yield ("hand", "shapes", "closed"), INIT_HAND, (
            f"from `open` to `closed` the fingertips ({', '.join(pads)}) come "
            f"{spread[0] - spread[1]:+.4f} m closer together: the hand's joints do not close "
            "them"), (
            "give closed targets that bring the pads together, or name the joints that move "
            "them in hand.joints")


# what to edit; `init` sizes the workspace for a top-down tool only (docs/ADD_A_ROBOT.md), so a
# side approach missed on init's own output is to be edited, not re-inferred
_REACH_HINT = {
    "top-down": "shrink the workspace box (workspace.min, workspace.max) or move "
                "task_frame.base_position nearer it; `mpc embodiment init` sizes one that is reached",
    "side": "a side approach (approach not 0 0 -1) at these points will not be reached: if your "
            "tasks use one, bring workspace.min/max in from the points listed or move "
            "task_frame.base_position nearer them (init sizes the box for a top-down tool only); "
            "for top-down tasks this is only a warning"}


def _workspace(probe: Any, data: Mapping[str, Any]) -> Iterator[Finding]:
    from mpc.sim.robot.probe import Reach
    from mpc.sim.robot.robot import tool_frame

    arm = data["arm"]
    tool = tool_frame(arm["tool"])
    chain = probe.chain(tool["link"], arm["joints"], tool["xyz"], tool["rpy"])
    base = (data.get("task_frame") or {}).get("base_position", (0, 0, 0))
    reach = Reach(probe, chain, arm["joints"], base)
    ws = data["workspace"]
    missed = reach.missed(ws["min"], ws["max"])
    for approach, code in (("top-down", UNREACHABLE_WORKSPACE), ("side", SIDE_UNREACHABLE)):
        points = [p for p, a in missed if a == approach]
        if points:
            shown = "; ".join(f"({', '.join(f'{v:.3f}' for v in p)})" for p in points[:4])
            more = f" and {len(points) - 4} more" if len(points) > 4 else ""
            yield ("workspace",), code, (
                f"IK finds no {approach} pose of the tool at {len(points)} of the workspace's "
                f"centre and corners: {shown}{more}"), _REACH_HINT[approach]

