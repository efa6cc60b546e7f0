"""Lowering: `mpc embodiment init`, a complete starting description of a robot from its model,
written as commented YAML (what was inferred and how); the mapping and the controller catalogue
are those of the closest shipped robot."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from mpc.diagnostics import (
    BAD_ENCODING,
    INIT_ARM,
    INIT_HAND,
    INIT_WORKSPACE,
    MODEL_LOAD,
    UNKNOWN_MODEL_JOINT,
    UNKNOWN_MODEL_LINK,
    Code,
    DiagnosticError,
    Span,
)
from mpc.lower.embodiment import list_embodiments, require

# InferError.what -> code
_CODES: dict[str, Code] = {"arm": INIT_ARM, "hand": INIT_HAND, "fingers": INIT_HAND,
                           "still": INIT_HAND, "workspace": INIT_WORKSPACE,
                           "joint": UNKNOWN_MODEL_JOINT, "link": UNKNOWN_MODEL_LINK}


def _joint_span(path: Path, joint: str | None) -> Span | None:
    """The file:line:col of the URDF's `<joint name="JOINT"`, None when not found (the file
    was read and checked before the inference, so it is XML text of at most 16 MiB)."""
    import re

    if joint is None:
        return None
    text = path.read_text(encoding="utf-8", errors="replace")
    found = re.search(r"<joint\s[^>]*?name\s*=\s*[\"']" + re.escape(joint) + r"[\"']", text)
    if found is None:
        return None
    line = text.count("\n", 0, found.start()) + 1
    return Span(str(path), line, found.start() - (text.rfind("\n", 0, found.start()) + 1) + 1)


def model_reference(urdf: Path, out_dir: Path) -> str:
    """How the description names its model: `pybullet_data:PATH` for a model in pybullet_data
    (it runs anywhere), relative to its MPC_MODEL_PATH folder for one there, else the path
    relative to the description's folder (models outside it need MPC_MODEL_PATH: MPC314)."""
    import pybullet_data

    from mpc.sim.world import models

    data = Path(pybullet_data.getDataPath()).resolve()
    real = urdf.resolve()
    if real.is_relative_to(data):
        return f"pybullet_data:{real.relative_to(data).as_posix()}"
    for root in models.search_path():  # MPC_MODEL_PATH: relative to the folder holding it
        if real.is_relative_to(root) and not real.is_relative_to(out_dir.resolve()):
            return real.relative_to(root).as_posix()
    return Path(os.path.relpath(real, out_dir.resolve())).as_posix()


def closest_robot(kind: str, joints: int, sensors: set[str]) -> str:
    """The shipped robot whose catalogue a new one starts from: same hand kind, every sensor
    the new one has, then the nearest number of hand joints, then by name."""
    scored = []
    for name in list_embodiments():
        data = require(name).data
        have = set(data.get("sensors") or {})
        if data["hand"]["kind"] != kind:
            continue
        scored.append((len(sensors - have), abs(len(data["hand"]["joints"]) - joints), name))
    if not scored:
        raise DiagnosticError.of(INIT_HAND, f"no shipped robot has a {kind} hand to copy a "
                                 "catalogue from", hint="write controllers, primitives and "
                                 "events by hand (docs/ADD_A_ROBOT.md)")
    return min(scored)[2]


def init_description(urdf: str | Path, name: str, out: str | Path, *, tool: str | None = None,
                     hand: Sequence[str] | None = None) -> tuple[str, dict[str, Any]]:
    """The YAML text of a starting description and the data it holds; DiagnosticError (with
    pybullet's own message when the model does not load) for a model it cannot describe."""
    from mpc.sim.robot.infer import InferError, infer
    from mpc.sim.robot.robot import resolve_urdf
    from mpc.sim.robot.urdf import UrdfError
    from mpc.sim.world.world import pb

    path = Path(urdf)
    where = Span.of_file(str(urdf))
    if not path.is_file():
        raise DiagnosticError.of(MODEL_LOAD, f"the model {urdf} does not exist", where,
                                 "give the path of a URDF file")
    if path.suffix.lower() in (".sdf", ".world", ".mjcf") or path.name.endswith(".xml"):
        raise DiagnosticError.of(
            MODEL_LOAD, f"{path.name} is not a URDF: `init` reads one URDF holding the arm and "
            "the hand (an SDF or MJCF file may hold several bodies)", where,
            "compose a URDF of the arm and the hand: embodiments/models/iiwa_wsg50.urdf is "
            "kuka_iiwa/kuka_with_gripper2.sdf composed that way (docs/ADD_A_ROBOT.md, 1. The model)")
    try:
        found = infer(resolve_urdf(str(path.resolve()), path.parent), tool=tool, hand=hand)
    except pb.error as err:
        raise DiagnosticError.of(MODEL_LOAD, str(err), where,
                                 "fix the URDF so that pybullet loads it (mesh paths may be "
                                 "relative to it or package://NAME/...)") from None
    except UrdfError as err:  # pybullet loaded it, mpc's strict XML reader does not
        raise DiagnosticError.of(MODEL_LOAD, str(err), where,
                                 "fix the file's XML (an <?xml version=\"1.0\"?> declaration, "
                                 "one <robot> root)") from None
    except UnicodeDecodeError as err:  # a ValueError whose args[0] is only "utf-8"
        raise DiagnosticError.of(BAD_ENCODING, f"{path.name} is not UTF-8 text (byte 0x"
                                 f"{err.object[err.start]:02x} at offset {err.start}): not a URDF",
                                 where, "give the URDF file (XML text) of the robot") from None
    except (InferError, ValueError, KeyError) as err:
        code = _CODES.get(getattr(err, "what", ""), INIT_HAND)
        hint = getattr(err, "hint", None) or "write that part of the description by hand"
        at = _joint_span(path, getattr(err, "joint", None)) or where
        raise DiagnosticError.of(code, str(err.args[0] if err.args else err), at, hint) from None
    sensors = {"tactile", "joint_encoders", "wrist_ft"}
    source = closest_robot(found.hand.kind, len(found.hand.joints), sensors)
    data = _description(found, name, model_reference(path, Path(out).parent), require(source).data)
    return _yaml_text(data, found, source, path.name), data


def _description(found: Any, name: str, model: str, source: Mapping[str, Any]) -> dict[str, Any]:
    hand = found.hand
    sensors: dict[str, Any] = {"wrist_ft": {"joint": found.wrist_ft}}
    sensors["tactile"] = {"pads": list(hand.pads)}
    sensors["joint_encoders"] = {}
    primitives = {k: (None if v and not set(v["requires"]) <= _capabilities(sensors) else v)
                  for k, v in source["primitives"].items()}
    kind = "parallel gripper" if hand.kind == "parallel" else "three-finger hand"
    hook = {"lowering_hook": source["lowering_hook"]} if "lowering_hook" in source else {}
    return {
        "name": name,
        "summary": f"{name}: {len(found.arm)}-DOF arm, {len(hand.joints)}-joint {kind}, "
                   "wrist force-torque",
        "model": {"urdf": model}, **hook,
        "task_frame": {"base_position": found.base_position,
                       "base_orientation": found.base_orientation},
        "workspace": {"min": found.workspace[0], "max": found.workspace[1]},
        "arm": {"joints": found.arm, "flange": found.flange, "tool": found.tool,
                "home": found.home, "max_joint_velocity": found.max_joint_velocity},
        "sensors": sensors,
        "controllers": source["controllers"],
        "primitives": primitives,
        "events": source["events"],
        "hand": _hand(hand, source["hand"]),
    }


def _capabilities(sensors: Mapping[str, Any]) -> set[str]:
    from mpc.asm import vocabulary

    return set(vocabulary.BASE_CAPABILITIES) | set(sensors)


def _three_finger(hand: Any, source: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {"kind": "three_finger", "closing_axis": [1, 0, 0],
                           "fallbacks": dict(source.get("fallbacks") or {}),
                           "joints": list(hand.joints), "fingers": hand.fingers,
                           "spread": hand.spread, "opposition": hand.opposition,
                           "shapes": hand.shapes}
    for key in ("pad_friction", "max_force"):
        if key in source:
            out[key] = source[key]
    out["max_speed"] = round(hand.max_speed, 3)
    return out


def _hand(hand: Any, source: Mapping[str, Any]) -> dict[str, Any]:
    if hand.kind == "three_finger":
        return _three_finger(hand, source)
    out: dict[str, Any] = {"kind": "parallel", "fallbacks": dict(source.get("fallbacks") or {}),
                           "joints": list(hand.joints)}
    if getattr(hand, "palm_depth", None) is not None:
        out["palm_depth"] = hand.palm_depth
    if list(hand.actuated) != list(hand.joints):
        out["actuated"] = list(hand.actuated)
    if hand.couplings:
        out["couplings"] = hand.couplings
    if hand.loops:
        out["loops"] = hand.loops
    out["fingers"] = hand.fingers
    out["opposition"] = [{"sides": [["left"], ["right"]]}]
    out["shapes"] = {"open": hand.open, "closed": hand.closed,
                     "parallel_preshape": hand.open, "parallel": hand.closed}
    if hand.levers:
        out["levers"] = hand.levers
    out["max_force"] = round(hand.max_force, 3)
    out["max_speed"] = round(hand.max_speed, 3)
    if "pad_friction" in source:
        out["pad_friction"] = source["pad_friction"]
    return out


class _Dumper(yaml.SafeDumper):
    """Plain YAML: no anchors or aliases (mpc's reader refuses them, MPC005)."""

    def ignore_aliases(self, data: Any) -> bool:
        return True


def _dump(data: Any) -> str:
    return yaml.dump(data, Dumper=_Dumper, default_flow_style=None, sort_keys=False, width=100,
                     allow_unicode=True)


def _block(key: str, value: Any, comment: str | None = None) -> str:
    import textwrap

    lines = textwrap.wrap(comment, 98) if comment else []
    text = _dump({key: value})
    if not isinstance(value, Mapping | list):  # `name: x`, not `{name: x}`
        text = f"{key}: {_dump(value).removesuffix(chr(10) + '...' + chr(10)).strip()}\n"
    return "".join(f"# {line}\n" for line in lines) + text


def _hand_comment(hand: Any) -> str:
    if hand.kind == "three_finger":
        return (f"hand: the movable joints after the arm ({', '.join(hand.joints)}); fingers: "
                "each branch's proximal and distal joints and its fingertip link, the two the "
                "spread joint turns first (F1, F2), the one opposing them last (F3); open = "
                "each curl joint's end of travel where its fingertip is farthest from the "
                "approach axis, closed = the other end, the preshapes a quarter of the way "
                "(a starting point: set them for your objects), spherical = the spread that "
                "puts the fingertips 120 degrees apart; tool x points from F1 and F2 to F3 "
                "(closing_axis)")
    gap_open, gap_closed = hand.gap
    return (f"hand: the movable joints after the arm ({', '.join(hand.joints)}); each finger's "
            "first joint drives (actuated), the other coupled joints are passive: URDF <mimic> "
            "joints geared to their leaders"
            + (f", drives geared together ({', '.join(c['joint'] for c in hand.couplings)})"
               if hand.couplings else "")
            + ("; loops: the linkage's four-bar loops the URDF leaves open (a link without a "
               "pad and a finger link that keep a point in common over the travel), closed by "
               "point constraints" if hand.loops else "")
            + (f"; held at their shapes' targets: {', '.join(hand.held)}" if hand.held else "")
            + "; closed = where the fingertips come nearest over each drive's travel, open = "
            f"10 cm wider or the far end of it (fingertips {gap_open:.3f} m apart open, "
            f"{gap_closed:.3f} m closed, between their centres); levers (m): how fast each "
            "revolute drive's fingertip closes per unit of its speed, through the linkage, "
            "where it touches a 5 cm box; max_force (N per pad) and max_speed: the URDF's "
            "effort (over the lever, at most 50 N) and velocity of the drive joints")


def _pads_comment(hand: Any) -> str:
    below = getattr(hand, "fixed_below", None) or {}
    if not below:
        return "tactile pads: the fingertip links"
    return ("tactile pads: the fingertip links, each with the links fixed below it, whose "
            "contacts it reads too and whose extent the tool frame takes (" + "; ".join(
                f"{pad}: {', '.join(links)}" for pad, links in below.items()) + ")")


def _grip_comment(data: Mapping[str, Any]) -> str:
    """A warning in the hand's comment when the copied catalogue grips harder than the URDF's
    effort lets the hand press (`mpc embodiment check` reports it as MPC203)."""
    most = float(data["hand"].get("max_force") or 0.0)
    grips = [float(e["defaults"]["grip_force"]) for e in data["controllers"].values()
             if isinstance((e.get("defaults") or {}).get("grip_force"), int | float)]
    if not grips or max(grips) <= most:
        return ""
    return (f"; EDIT max_force: {most:g} N is less than the copied grip_force of "
            f"{max(grips):g} N (the URDF's effort may be a placeholder): set the motors' force")


def _yaml_text(data: Mapping[str, Any], found: Any, source: str, model_name: str) -> str:
    hand = found.hand
    parts = [
        f"# {data['name']}: written by `mpc embodiment init {model_name}` from the model alone.\n"
        "# Every value below was inferred; each comment says how. Check it with\n"
        f"# `mpc embodiment check {data['name']}.yaml` and see docs/ADD_A_ROBOT.md.\n",
        _block("name", data["name"]),
        _block("summary", data["summary"]),
        _block("model", data["model"], "the model: pybullet_data:PATH, or a path relative to "
               "this file's folder or to a folder of MPC_MODEL_PATH (models elsewhere are "
               "refused)"),
        *([_block("lowering_hook", data["lowering_hook"], f"copied from embodiments/{source}"
                  ".yaml with its catalogue below")] if "lowering_hook" in data else []),
        _block("task_frame", data["task_frame"],
               "the base at the near edge of the table, facing +y (like the shipped robots), "
               f"moved nearer the task region for a short arm (top-down reach "
               f"{found.notes['reach']} m)"),
        _block("workspace", data["workspace"],
               "where the tool reaches pointing down (m, task frame): a box centred on the task "
               "region, its width, top and depth grown in 5 cm steps while IK reaches its "
               "centre and corners"),
        _block("arm", data["arm"],
               "arm: the serial chain of movable joints from the base until the model branches "
               "into fingers; flange = its last link; tool = that link plus the grasp centre "
               "between the fingertips, 20 mm back from their ends (xyz m, rpy "
               "degrees); home = IK with the tool pointing down above the workspace; "
               "max_joint_velocity = the URDF's limits (use the data sheet's if those are "
               "placeholders)"),
        _block("sensors", data["sensors"],
               ("wrist_ft: the fixed joint nearest the hand; " if found.notes["ft"] == "fixed" else
                "wrist_ft: the arm's last joint (the URDF has no fixed joint between the arm and "
                "the hand): its reaction is the wrench between arm and hand, in tool axes, but "
                "for the torque about that joint's axis, which its motor carries (add a fixed "
                "joint to the URDF for all six axes); ") + _pads_comment(hand)),
        f"# --- lowering: copied from embodiments/{source}.yaml (the closest shipped robot: a "
        f"{'parallel gripper' if hand.kind == 'parallel' else 'three-finger hand'}) ---\n",
        _block("controllers", data["controllers"]),
        _block("primitives", data["primitives"]),
        _block("events", data["events"]),
        _block("hand", data["hand"], _hand_comment(hand) + _grip_comment(data)),
    ]
    return "".join(parts)
