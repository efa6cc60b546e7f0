"""Lowering: the static checks of an embodiment description against its model, read as XML
(no pybullet): every joint and link it names exists and has the right type, and home lies
within the arm's limits (hand shapes may press past a finger's stop). `mpc compile` runs them;
`mpc embodiment check` adds the checks that need the model loaded (mpc.lower.embodiment_probe)."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from mpc.diagnostics import (
    HOME_LIMITS,
    MODEL_JOINT_TYPE,
    MODEL_LOAD,
    UNKNOWN_MODEL_JOINT,
    UNKNOWN_MODEL_LINK,
    Code,
    did_you_mean,
)

Finding = tuple[tuple[Any, ...], Code, str, str | None]  # (key path, code, message, hint)
LIMIT_SLACK = 1e-6  # rad or m: a target on the limit is within it
UNLIMITED_TURN = 2.0 * math.pi  # rad: the range of a revolute joint without limits


def model_path(data: Mapping[str, Any], base: Path) -> Path:
    """The model file a description names (`pybullet_data:PATH` or relative to `base`)."""
    from mpc.diagnostics import DiagnosticError
    from mpc.sim.world import models

    urdf = str(data["model"]["urdf"])
    try:
        return models.resolve(urdf, base)  # beside the description, pybullet_data, MPC_MODEL_PATH
    except DiagnosticError:  # outside them (MPC314, reported by embodiment_check) or missing
        if urdf.startswith(models.PYBULLET_PREFIX):
            return models.pybullet_root() / urdf[len(models.PYBULLET_PREFIX):]
        return (base / urdf).resolve()


def problems(data: Mapping[str, Any], base: Path) -> Iterator[Finding]:
    """Every static finding of a schema-valid description whose relative paths start at `base`."""
    from mpc.sim.robot.urdf import Urdf, UrdfError

    path = model_path(data, base)
    if not path.is_file():
        yield ("model", "urdf"), MODEL_LOAD, f"the model {data['model']['urdf']} does not exist", (
            "model.urdf is relative to the description's folder, or pybullet_data:PATH")
        return
    if path.suffix.lower() != ".urdf":
        return  # an SDF or MJCF: pybullet reads it, mpc's static reader does not
    try:
        urdf = Urdf(path)
    except UrdfError as err:
        yield ("model", "urdf"), MODEL_LOAD, str(err), "give a URDF file"
        return
    for problem in urdf.problems:  # checked before pybullet reads it: some of these crash it
        yield ("model", "urdf"), MODEL_LOAD, f"the model is not a usable URDF: {problem}", (
            "fix the URDF at that line (every link declared once with at most one parent, masses "
            "and inertias >= 0, finite numbers, a moving joint's axis not 0 0 0)")
    if urdf.problems:
        return
    from mpc.sim.world.models import pybullet_root

    for problem in urdf.missing_meshes(pybullet_root()):  # pybullet refuses to load the model
        yield ("model", "urdf"), MODEL_LOAD, f"the model is not loadable: {problem}", (
            "mesh paths are relative to the URDF, or package://NAME/... with NAME beside it or "
            "in pybullet_data (docs/ADD_A_ROBOT.md, 1. The model)")
    yield from _arm(data["arm"], urdf)
    yield from _sensors(data.get("sensors") or {}, data["arm"], urdf)
    yield from _hand(data["hand"], urdf)


def _joint(path: tuple[Any, ...], name: str, urdf: Any, *, movable: bool | None) -> Iterator[Finding]:
    joint = urdf.joints.get(name)
    if movable is True and joint is not None and joint.movable:
        yield from _inverted(path, joint, urdf)
    if joint is None:
        names = list(urdf.movable if movable else urdf.joints)
        yield path, UNKNOWN_MODEL_JOINT, f"the model has no joint '{name}'", (
            did_you_mean(name, names) or f"its {'movable ' if movable else ''}joints are "
            f"{', '.join(names)}")
    elif movable is True and not joint.movable:
        yield path, MODEL_JOINT_TYPE, f"'{name}' is a {joint.type} joint; it must move", (
            f"the movable joints are {', '.join(urdf.movable)}")
    elif movable is False and not joint.fixed:
        fixed = [n for n, j in urdf.joints.items() if j.fixed]
        yield path, MODEL_JOINT_TYPE, (f"'{name}' is a {joint.type} joint; the wrist F/T is read "
                                       "on a fixed joint, or on the arm's last joint"), (
            f"the fixed joints are {', '.join(fixed)}" if fixed else
            "name the arm's last joint (its reaction is the wrench between arm and hand), or "
            "add a fixed joint between the flange and the hand to the URDF")


def _inverted(path: tuple[Any, ...], joint: Any, urdf: Any) -> Iterator[Finding]:
    """A revolute or prismatic joint the description drives whose URDF limits are inverted
    (lower > upper). pybullet reads that as "no limit" (pybullet_data writes it only for
    cube_no_rotation.urdf's virtual joints, never for a robot's), so the joint would travel
    without a stop: a prismatic finger or slide has no travel to read (`mpc embodiment init`
    refuses it, MPC338/MPC339), and a revolute joint would turn through the arm's own links. A
    swapped pair is the likely cause; a joint that really turns without limits is a
    `continuous` one, which the URDF says by its type."""
    if joint.type not in ("revolute", "prismatic") or joint.lower is None or joint.upper is None:
        return
    if joint.lower <= joint.upper:
        return
    at = f":{joint.line}" if joint.line else ""
    yield path, HOME_LIMITS, (
        f"the {joint.type} joint '{joint.name}' has inverted limits in {urdf.path.name}{at}: "
        f"lower {joint.lower:g} > upper {joint.upper:g}, which pybullet reads as no limit"), (
        f"swap them (lower=\"{joint.upper:g}\" upper=\"{joint.lower:g}\")"
        + ("; a joint that turns without limits is type=\"continuous\"" if joint.type == "revolute"
           else ": a slide's travel must be known"))


def _link(path: tuple[Any, ...], name: str, urdf: Any) -> Iterator[Finding]:
    if name not in urdf.links:
        yield path, UNKNOWN_MODEL_LINK, f"the model has no link '{name}'", (
            did_you_mean(name, urdf.links) or f"its links are {', '.join(urdf.links)}")


def _tool_link(tool: Any) -> str:
    return tool if isinstance(tool, str) else str(tool["link"])


def _arm(arm: Mapping[str, Any], urdf: Any) -> Iterator[Finding]:
    for k, name in enumerate(arm["joints"]):
        yield from _joint(("arm", "joints", k), name, urdf, movable=True)
    yield from _link(("arm", "flange"), arm["flange"], urdf)
    tool = arm["tool"]
    yield from _link(("arm", "tool") if isinstance(tool, str) else ("arm", "tool", "link"),
                     _tool_link(tool), urdf)
    yield from _limits(("arm", "home"), arm.get("home") or [], arm["joints"], urdf, "home")


def _range(joint: Any) -> tuple[float, float, bool] | None:
    """The values a joint's target may take: its URDF limits, or one turn either way for a
    revolute joint without limits (a continuous one: beyond that the same posture is written
    with a larger number, and a huge one loses the angle to rounding); (low, high, whether
    those are the URDF's limits), None for other joints."""
    limited = joint.lower is not None and joint.upper is not None and joint.lower <= joint.upper
    if joint.type in ("revolute", "prismatic") and limited:
        return joint.lower, joint.upper, True
    if joint.type in ("revolute", "continuous"):
        return -UNLIMITED_TURN, UNLIMITED_TURN, False
    return None


def _limits(path: tuple[Any, ...], values: list[Any], joints: list[str], urdf: Any,
            what: str) -> Iterator[Finding]:
    for k, (name, value) in enumerate(zip(joints, values, strict=False)):
        joint = urdf.joints.get(name)
        span = None if joint is None else _range(joint)
        if span is None:
            continue
        if not span[0] - LIMIT_SLACK <= float(value) <= span[1] + LIMIT_SLACK:
            limits = f"limits [{span[0]}, {span[1]}]" if span[2] else \
                f"range [{-UNLIMITED_TURN:.4f}, {UNLIMITED_TURN:.4f}] (no limits: one turn either way)"
            yield (*path, k), HOME_LIMITS, (
                f"{what}: {value} for '{name}' is outside its {limits}"), (
                "give a value within the URDF's limits")


def _sensors(sensors: Mapping[str, Any], arm: Mapping[str, Any], urdf: Any) -> Iterator[Finding]:
    ft = sensors.get("wrist_ft")
    if ft:  # a fixed joint, or the arm's last joint (a hand hung straight on the arm's last link)
        last = ft["joint"] == arm["joints"][-1]
        yield from _joint(("sensors", "wrist_ft", "joint"), ft["joint"], urdf,
                          movable=None if last else False)
    for k, pad in enumerate((sensors.get("tactile") or {}).get("pads") or []):
        yield from _link(("sensors", "tactile", "pads", k), pad, urdf)
    for pad, links in ((sensors.get("tactile") or {}).get("links") or {}).items():
        for k, link in enumerate(links):
            yield from _link(("sensors", "tactile", "links", pad, k), link, urdf)


def _hand(hand: Mapping[str, Any], urdf: Any) -> Iterator[Finding]:
    for k, name in enumerate(hand["joints"]):
        yield from _joint(("hand", "joints", k), name, urdf, movable=True)
    for k, c in enumerate(hand.get("couplings") or []):
        for key in ("joint", "follows"):
            yield from _joint(("hand", "couplings", k, key), c[key], urdf, movable=True)
    for k, loop in enumerate(hand.get("loops") or []):
        for key in ("parent", "child"):
            yield from _link(("hand", "loops", k, key), loop[key], urdf)
    for k, link in enumerate(hand.get("rubber_links") or []):
        yield from _link(("hand", "rubber_links", k), link, urdf)
    spread = hand.get("spread") or {}
    for key in ("joint", "mirror"):
        if key in spread:
            yield from _joint(("hand", "spread", key), spread[key], urdf, movable=True)
