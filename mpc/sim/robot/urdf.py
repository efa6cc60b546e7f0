"""Simulation stage: what a URDF says, read as XML without pybullet (its joints and links, its
`<mimic>` joints, which links lack inertia), for the runner and for the static checks of a
description at compile time."""

from __future__ import annotations

import hashlib
import math
import re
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
    line: int = 0  # the line of its <joint> element in the URDF (0: unknown)

    @property
    def fixed(self) -> bool:
        return self.type == "fixed"

    @property
    def movable(self) -> bool:
        return self.type in ("revolute", "prismatic", "continuous")


class UrdfError(ValueError):
    """A file that is not a URDF mpc can read (the message says why)."""


MAX_URDF_LINKS = 1000  # pybullet_data's robots have < 100 links; beyond this no arm is described
URDF_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical")
_FORBIDDEN = re.compile(rb"<!(DOCTYPE|ENTITY)", re.IGNORECASE)


def _read(path: str | Path) -> bytes:
    """The URDF's bytes, read bounded (mpc.strictload.read_bounded: a FIFO, /dev/zero or a
    directory is refused, not read forever); UrdfError saying why not."""
    from mpc.diagnostics import DiagnosticError
    from mpc.strictload import read_bounded

    try:
        return read_bounded(path, MAX_URDF_BYTES, "URDF")
    except DiagnosticError as err:
        raise UrdfError(err.diagnostics[0].message) from None


def _parse(path: str | Path) -> Any:
    """The URDF's root element (`_read`); UrdfError with the file's line for bad XML."""
    return _parse_bytes(_read(path), Path(path).name)


def _parse_bytes(raw: bytes, name: str) -> Any:
    forbidden = _FORBIDDEN.search(raw)
    if forbidden:  # no entity expansion, no external reads: as for ASMs (mpc.asm.read_xml)
        line = raw.count(b"\n", 0, forbidden.start()) + 1
        raise UrdfError(f"{name}:{line}: <!{forbidden.group(1).decode().upper()}> is refused: a URDF "
                        "needs no DTD or entities")
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             huge_tree=False)
    try:
        root = etree.fromstring(raw, parser)
    except etree.XMLSyntaxError as err:
        where = f":{err.position[0]}" if err.position and err.position[0] else ""
        raise UrdfError(f"{name}{where} is not well-formed XML: {err.msg or err}") from None
    if root is None or root.tag != "robot":
        raise UrdfError(f"{name} is not a URDF (its root element is <{getattr(root, 'tag', None)}>)")
    return root


def read_bounded_urdf(path: Path) -> bytes:
    from mpc.strictload import read_bounded

    return read_bounded(path, MAX_URDF_BYTES, "URDF")


def _number(text: str | None) -> float | None:
    try:
        return float(text) if text is not None else None
    except ValueError:
        return math.nan


def _structure(root: Any, name: str) -> list[str]:
    """What makes a URDF unusable before pybullet reads it (pybullet crashed with a segmentation
    fault on a link that is its own parent or has two parents): names given twice, joints naming
    missing links, a link with two parents, a cycle, unknown joint types, numbers that are not
    finite, a negative mass or inertia, a moving joint's zero axis. Each message starts with
    `FILE:LINE:`; the first 10 are kept."""
    links = [e for e in root if e.tag == "link"]
    joints = [e for e in root if e.tag == "joint"]
    if len(links) > MAX_URDF_LINKS or len(joints) > MAX_URDF_LINKS:
        return [f"{name}: {len(links):,} links and {len(joints):,} joints, over the limit of "
                f"{MAX_URDF_LINKS:,} each"]
    out: list[str] = []
    link_names = _links(links, name, out)
    parent_of: dict[str, str] = {}
    seen: set[str] = set()
    for e in joints:
        _joint_problems(e, name, link_names, parent_of, seen, out)
    out.extend(_cycle(parent_of, name))
    return out[:10]


def _at(name: str, el: Any, text: str) -> str:
    return f"{name}:{el.sourceline}: {text}"


def _links(links: list[Any], name: str, out: list[str]) -> set[str]:
    names: set[str] = set()
    for e in links:
        n = e.get("name")
        if not n or n in names:
            out.append(_at(name, e, f"the link '{n}' is declared twice" if n else "a <link> without a name"))
        names.add(str(n))
        inertial = e.find("inertial")
        mass = None if inertial is None else inertial.find("mass")
        value = None if mass is None else _number(mass.get("value"))
        if value is not None and not (math.isfinite(value) and value >= 0):
            out.append(_at(name, mass, f"link '{n}': mass {mass.get('value')!r} is not a number >= 0 (kg)"))
        inertia = None if inertial is None else inertial.find("inertia")
        for key in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz") if inertia is not None else ():
            v = _number(inertia.get(key))
            diagonal = key in ("ixx", "iyy", "izz")
            if v is not None and not (math.isfinite(v) and (v >= 0 or not diagonal)):
                want = "a number >= 0" if diagonal else "a finite number"
                out.append(_at(name, inertia, f"link '{n}': inertia {key}={inertia.get(key)!r} is not "
                               f"{want} (kg m^2)"))
    return names


def _joint_problems(e: Any, name: str, links: set[str], parent_of: dict[str, str], seen: set[str],
                    out: list[str]) -> None:
    n, kind = e.get("name"), e.get("type")
    if not n or n in seen:
        out.append(_at(name, e, f"the joint '{n}' is declared twice" if n else "a <joint> without a name"))
    seen.add(str(n))
    if kind not in URDF_JOINT_TYPES:
        out.append(_at(name, e, f"joint '{n}': type {kind!r} is not one of {', '.join(URDF_JOINT_TYPES)}"))
    ends = {role: (None if e.find(role) is None else e.find(role).get("link"))
            for role in ("parent", "child")}
    for role, link in ends.items():
        if link is None or link not in links:
            out.append(_at(name, e, f"joint '{n}' has no <{role} link=...>" if link is None else
                           f"joint '{n}': its {role} link '{link}' is not declared"))
    parent, child = ends["parent"], ends["child"]
    if parent is not None and child is not None and child in parent_of:
        out.append(_at(name, e, f"joint '{n}': the link '{child}' already has the parent "
                       f"'{parent_of[child]}' (a link has at most one parent)"))
    elif parent is not None and child is not None:
        parent_of[child] = parent
    checks = [("limit", k) for k in ("lower", "upper", "effort", "velocity")]
    checks += [("mimic", "multiplier"), ("mimic", "offset")]
    for tag, key in checks:
        # lower > upper is pybullet's way of writing "no limit" (cube_no_rotation.urdf); the
        # static checks read it so (mpc.lower.model_check._range)
        el = e.find(tag)
        v = None if el is None else _number(el.get(key))
        if v is not None and not math.isfinite(v):
            out.append(_at(name, el, f"joint '{n}': {tag} {key}={el.get(key)!r} is not a finite number"))
    axis = e.find("axis")
    if axis is not None and axis.get("xyz") is not None and kind in ("revolute", "continuous", "prismatic"):
        xyz = [_number(t) for t in str(axis.get("xyz")).split()]
        if len(xyz) != 3 or not all(v is not None and math.isfinite(v) for v in xyz) or not any(xyz):
            out.append(_at(name, axis, f"joint '{n}': axis {axis.get('xyz')!r} is not three finite "
                           "numbers, not all 0"))


def _cycle(parent_of: dict[str, str], name: str) -> list[str]:
    """A link that is its own ancestor (parent_of maps each child link to its parent)."""
    for start, first in parent_of.items():
        chain, link = {start}, first
        while link in parent_of and link not in chain:
            chain.add(link)
            link = parent_of[link]
        if link in chain:
            return [f"{name}: the links {', '.join(sorted(chain))} form a cycle (a link is its own ancestor)"]
    return []


def _limit(element: Any, key: str) -> float | None:
    limit = element.find("limit")
    if limit is None or limit.get(key) is None:
        return None
    try:
        return float(limit.get(key))
    except ValueError:
        return None


# URDFs read, by file name and content digest: a campaign's every trial loads the same robot
# (two reads a trial: the runner's check and its mimic joints, ~1.5 ms each). Bounded: a
# process that reads many descriptions (the static checks of a test run) keeps the latest.
_READ: dict[tuple[str, bytes], tuple[Any, ...]] = {}
_READ_MAX = 64


def _read_model(name: str, digest: bytes, raw: bytes) -> tuple[Any, ...]:
    """(problems, links, links without inertia, joints, mimic couplings) of the URDF `raw`
    named `name` (its messages say the name), from _READ when these bytes were read before."""
    key = (name, digest)
    hit = _READ.get(key)
    if hit is not None:
        return hit
    root = _parse_bytes(raw, name)
    problems = tuple(_structure(root, name))
    links = tuple(str(e.get("name")) for e in root.iter("link") if e.get("name"))
    without_inertia = tuple(str(e.get("name")) for e in root.iter("link")
                            if e.get("name") and e.find("inertial") is None)
    joints: dict[str, UrdfJoint] = {}
    mimics: list[dict[str, Any]] = []
    for e in root.iter("joint"):
        if e.getparent() is not root or e.get("name") is None:
            continue  # <transmission> children are named joints too
        parent, child = e.find("parent"), e.find("child")
        joints[str(e.get("name"))] = UrdfJoint(
            str(e.get("name")), str(e.get("type", "")),
            "" if parent is None else str(parent.get("link", "")),
            "" if child is None else str(child.get("link", "")),
            _limit(e, "lower"), _limit(e, "upper"), int(e.sourceline or 0))
        mimic = e.find("mimic")
        if mimic is not None and mimic.get("joint") is not None:
            ratio, offset = _number(mimic.get("multiplier", "1")), _number(mimic.get("offset", "0"))
            mimics.append({  # a number that is not one is among the problems
                "joint": e.get("name"), "follows": mimic.get("joint"),
                "ratio": ratio if ratio is not None and math.isfinite(ratio) else 1.0,
                "offset": offset if offset is not None and math.isfinite(offset) else 0.0})
    out = (problems, links, without_inertia, joints, tuple(mimics))
    if len(_READ) >= _READ_MAX:
        _READ.pop(next(iter(_READ)))
    _READ[key] = out
    return out


class Urdf:
    """The joints and links of a URDF file, in file order; UrdfError when it cannot be read."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        raw = _read(path)
        read = _read_model(self.path.name, hashlib.sha256(raw).digest(), raw)
        problems, links, without_inertia, joints, mimics = read
        self.problems: list[str] = list(problems)  # see _structure; [] when usable
        self.links: list[str] = list(links)
        self.without_inertia: list[str] = list(without_inertia)
        self.joints: dict[str, UrdfJoint] = dict(joints)
        self._mimics: list[dict[str, Any]] = [dict(m) for m in mimics]

    def missing_meshes(self, data_root: Path | None = None) -> list[str]:
        """`FILE:LINE: ...` for each <mesh filename> found neither where pybullet looks beside
        the URDF (relative, or `package://NAME/...` with NAME beside it) nor in `data_root`
        (pybullet_data, where package:// and relative meshes are also looked up); at most 10."""
        root = etree.fromstring(read_bounded_urdf(self.path))
        out: list[str] = []
        for mesh in root.iter("mesh"):
            name = str(mesh.get("filename") or "")
            rel = name.removeprefix("package://")
            places = [Path(rel)] if Path(rel).is_absolute() else \
                [self.path.parent / rel, *([data_root / rel] if data_root is not None else [])]
            if name and not any(p.is_file() for p in places) and len(out) < 10:
                out.append(f"{self.path.name}:{mesh.sourceline}: the mesh '{name}' does not exist "
                           "(looked beside the URDF and in pybullet_data)")
        return out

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
