"""Simulation stage: what a URDF says, read as XML without pybullet (its joints and links, its
`<mimic>` joints, which links lack inertia), for the runner and for the static checks of a
description at compile time."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from lxml import etree

MAX_URDF_BYTES = 16 * 1024 * 1024  # the largest pybullet_data URDF is under 1 MiB


@dataclass(frozen=True)
class UrdfJoint:
    """A joint as the URDF declares it: type, parent and child links, limits (None if absent)."""

    name: str
    type: str
    parent: str
    child: str
    lower: float | None
    upper: float | None

    @property
    def fixed(self) -> bool:
        return self.type == "fixed"

    @property
    def movable(self) -> bool:
        return self.type in ("revolute", "prismatic", "continuous")


class UrdfError(ValueError):
    """A file that is not a URDF mpc can read (the message says why)."""


def _parse(path: str | Path) -> Any:
    size = Path(path).stat().st_size
    if size > MAX_URDF_BYTES:
        raise UrdfError(f"{Path(path).name} is {size} bytes, over the {MAX_URDF_BYTES} limit")
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             huge_tree=False)
    try:
        root = etree.parse(str(path), parser).getroot()
    except (etree.XMLSyntaxError, OSError) as err:
        raise UrdfError(f"{Path(path).name} is not well-formed XML: {err}") from None
    if root.tag != "robot":
        raise UrdfError(f"{Path(path).name} is not a URDF (its root element is <{root.tag}>)")
    return root


def _limit(element: Any, key: str) -> float | None:
    limit = element.find("limit")
    if limit is None or limit.get(key) is None:
        return None
    try:
        return float(limit.get(key))
    except ValueError:
        return None


class Urdf:
    """The joints and links of a URDF file, in file order; UrdfError when it cannot be read."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        root = _parse(path)
        self.links: list[str] = [str(e.get("name")) for e in root.iter("link") if e.get("name")]
        self.without_inertia: list[str] = [
            str(e.get("name")) for e in root.iter("link")
            if e.get("name") and e.find("inertial") is None]
        self.joints: dict[str, UrdfJoint] = {}
        self._mimics: list[dict[str, Any]] = []
        for e in root.iter("joint"):
            if e.getparent() is not root or e.get("name") is None:
                continue  # <transmission> children are named joints too
            parent, child = e.find("parent"), e.find("child")
            self.joints[str(e.get("name"))] = UrdfJoint(
                str(e.get("name")), str(e.get("type", "")),
                "" if parent is None else str(parent.get("link", "")),
                "" if child is None else str(child.get("link", "")),
                _limit(e, "lower"), _limit(e, "upper"))
            mimic = e.find("mimic")
            if mimic is not None and mimic.get("joint") is not None:
                self._mimics.append({"joint": e.get("name"), "follows": mimic.get("joint"),
                                     "ratio": float(mimic.get("multiplier", 1.0)),
                                     "offset": float(mimic.get("offset", 0.0))})

    @cached_property
    def movable(self) -> list[str]:
        return [n for n, j in self.joints.items() if j.movable]

    @property
    def mimics(self) -> list[dict[str, Any]]:
        return [dict(m) for m in self._mimics]


def mimic_joints(path: str | Path) -> list[dict[str, Any]]:
    """The URDF's mimic joints as couplings `{joint, follows, ratio, offset}`
    (q_joint = ratio * q_follows + offset, URDF's multiplier and offset); [] for a non-URDF."""
    if Path(path).suffix.lower() != ".urdf":
        return []
    return Urdf(path).mimics
