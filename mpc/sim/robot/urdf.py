"""Simulation stage: what a URDF says that pybullet does not report (its `<mimic>` joints)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from lxml import etree


def mimic_joints(path: str | Path) -> list[dict[str, Any]]:
    """The URDF's mimic joints as couplings `{joint, follows, ratio, offset}`
    (q_joint = ratio * q_follows + offset, URDF's multiplier and offset); [] for a non-URDF."""
    if Path(path).suffix.lower() != ".urdf":
        return []
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    root = etree.parse(str(path), parser).getroot()
    out = []
    for joint in root.iter("joint"):
        mimic = joint.find("mimic")
        if mimic is None or joint.get("name") is None or mimic.get("joint") is None:
            continue
        out.append({"joint": joint.get("name"), "follows": mimic.get("joint"),
                    "ratio": float(mimic.get("multiplier", 1.0)),
                    "offset": float(mimic.get("offset", 0.0))})
    return out
