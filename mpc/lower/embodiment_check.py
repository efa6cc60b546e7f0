"""Lowering: the checks of an embodiment description that its schema cannot express, run at
compile time so a description that would fail in the runner does not compile: vector lengths
against the joint lists, the lowering hook, the model's location, and a name that only the
shipped description may carry. (Every controller default the factory reads is required by the
schema's params_NAME, the one list of them.)"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from functools import cache
from pathlib import Path
from typing import Any

from mpc.diagnostics import (
    BAD_EMBODIMENT,
    BAD_VALUE,
    EMB_LENGTH,
    EMB_MODEL_PATH,
    EMB_SHIPPED_NAME,
    EMB_UNKNOWN_HOOK,
    Code,
    DiagnosticError,
)
from mpc.resources import data_dir

Finding = tuple[Code, tuple[Any, ...], str, str]


def problems(data: Mapping[str, Any], file: str, source: Path | None) -> Iterator[Finding]:
    """Every finding of a schema-valid description shown as `file`, read from the path `source`
    (None for bytes from elsewhere: models are then relative to `file`'s folder)."""
    yield from _duplicates(data)
    yield from _lengths(data)
    yield from _grip(data)
    yield from _hook(data)
    yield from _model(data, file, source.parent if source is not None else Path(file).parent)
    yield from _shipped_name(data, source)


def _duplicates(data: Mapping[str, Any]) -> Iterator[Finding]:
    """Each joint once: in arm.joints, in hand.joints, and not in both (a joint named twice
    would be driven by two controllers, or give the arm's chain a wrong number of joints)."""
    seen: dict[str, str] = {}
    for part in ("arm", "hand"):
        for k, name in enumerate(data[part]["joints"]):
            if name in seen:
                yield BAD_EMBODIMENT, (part, "joints", k), (
                    f"{part}.joints names '{name}' again: it is already in {seen[name]}"), (
                    "name each joint once: the arm's from the base to the wrist, the hand's after "
                    "them")
            else:
                seen[name] = f"{part}.joints (item {k})"


def _length(path: tuple[Any, ...], values: Any, joints: list[str], what: str) -> Iterator[Finding]:
    if values is not None and len(values) != len(joints):
        yield EMB_LENGTH, path, (
            f"{what} has {len(values)} values for {len(joints)} joints"), (
            f"give one value per joint, in the order of {'/'.join(map(str, path[:1]))} joints")


def _lengths(data: Mapping[str, Any]) -> Iterator[Finding]:
    arm, hand = data["arm"], data["hand"]
    yield from _length(("arm", "home"), arm.get("home"), arm["joints"], "arm.home")
    yield from _length(("arm", "max_joint_velocity"), arm.get("max_joint_velocity"),
                       arm["joints"], "arm.max_joint_velocity")
    for shape, targets in (hand.get("shapes") or {}).items():
        yield from _length(("hand", "shapes", shape), targets, hand["joints"],
                           f"the hand shape '{shape}'")


def _grip(data: Mapping[str, Any]) -> Iterator[Finding]:
    """A controller's default grip_force the hand cannot press (above `hand.max_force`, N a
    finger): its grasps never settle ("no stable grasp" at run time), as MPC203 says of a
    state's own grip_force at compile time. `init` copies the catalogue's grip and takes
    max_force from the URDF's effort, which a model may hold as a placeholder (pybullet_data's
    WSG-50 SDF gives its fingers 1 N)."""
    most = data["hand"].get("max_force")
    if most is None:
        return
    for name, entry in data["controllers"].items():
        grip = (entry.get("defaults") or {}).get("grip_force")
        if isinstance(grip, int | float) and float(grip) > float(most):
            yield BAD_VALUE, ("controllers", name, "defaults", "grip_force"), (
                f"controller '{name}' grips with {float(grip):g} N by default, but the hand "
                f"presses at most {float(most):g} N a finger (hand.max_force)"), (
                "set hand.max_force to what the finger motors press (the data sheet's force; "
                "for a revolute drive its torque over hand.levers), or lower grip_force")


def _hook(data: Mapping[str, Any]) -> Iterator[Finding]:
    from mpc.lower.hooks import load_hook

    name = data.get("lowering_hook")
    if name is not None and load_hook(str(name)) is None:
        yield EMB_UNKNOWN_HOOK, ("lowering_hook",), f"there is no lowering hook '{name}'", (
            "name a module of mpc/lower/hooks/, or remove lowering_hook")


def _model(data: Mapping[str, Any], file: str, base: Path) -> Iterator[Finding]:
    from mpc.sim.world import models

    urdf = str(data["model"]["urdf"])
    try:
        models.resolve(urdf, base, file)
    except DiagnosticError as err:
        d = err.diagnostics[0]
        yield EMB_MODEL_PATH, ("model", "urdf"), d.message, d.hint or ""


@cache
def _shipped(name: str) -> Any:
    from mpc.strictload import load_yaml

    return load_yaml((data_dir("embodiments") / f"{name}.yaml").read_bytes(),
                     f"embodiments/{name}.yaml").data


def _shipped_name(data: Mapping[str, Any], source: Path | None) -> Iterator[Finding]:
    name = data["name"]
    shipped = data_dir("embodiments") / f"{name}.yaml"
    if not shipped.is_file():
        return
    if (source is not None and source.resolve() == shipped.resolve()) or _shipped(name) == data:
        return
    yield EMB_SHIPPED_NAME, ("name",), (
        f"'{name}' is the name of a shipped embodiment, but this description differs from "
        f"embodiments/{name}.yaml"), (
        "give your description a name of its own (bundles and traces name their target by it)")
