"""docs/ADD_A_ROBOT.md, "Other arms from pybullet_data": gripper/wsg50_one_motor_gripper_new_free_base.sdf
composed onto kuka_iiwa/model.urdf as the doc says. Its moving jaws carry no collision shape, the
fingers fixed below them do: a pad reads its finger (the rigid group), `init` describes it, and
`check` reports the SDF's placeholder effort (max_force 1 N under the copied grip_force of 20 N);
with max_force edited it runs grasp_and_lift."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pybullet as pb
import pybullet_data
import pytest
import yaml
from support import assert_lifted, compose_urdf

from mpc.cli import main

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(pybullet_data.getDataPath())
SDF = DATA / "gripper" / "wsg50_one_motor_gripper_new_free_base.sdf"


def _pose(el: ET.Element | None) -> tuple[list[float], list[float]]:
    found = None if el is None else el.find("pose")
    v = [0.0] * 6 if found is None or not found.text else [float(x) for x in found.text.split()]
    return v[:3], list(pb.getQuaternionFromEuler(v[3:]))


def _origin(parent: ET.Element, xyz: list[float], q: list[float]) -> None:
    ET.SubElement(parent, "origin", xyz=" ".join(f"{v:.6g}" for v in xyz),
                  rpy=" ".join(f"{v:.6g}" for v in pb.getEulerFromQuaternion(q)))


def _text(el: ET.Element, path: str) -> str:
    found = el.find(path)
    assert found is not None and found.text is not None, path
    return found.text.strip()


def _compose(folder: Path) -> Path:
    """The doc's composition: every SDF link but `world` and every joint but `base_joint`, the
    SDF's model-frame poses turned into joint origins, a fixed joint onto the flange."""
    model = ET.parse(SDF).getroot().find(".//model")
    assert model is not None
    poses, parts = {}, []
    for link in model.findall("link"):
        name = str(link.get("name"))
        if name == "world":
            continue
        poses[name] = _pose(link)
        out = ET.Element("link", name=name)
        parts.append(out)
        inertial = link.find("inertial")
        if inertial is not None:
            i = ET.SubElement(out, "inertial")
            _origin(i, *_pose(inertial))
            ET.SubElement(i, "mass", value=_text(inertial, "mass"))
            ET.SubElement(i, "inertia", **{k: _text(inertial, f"inertia/{k}")
                                           for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")})
        for kind in ("visual", "collision"):
            for shape in link.findall(kind):
                e = ET.SubElement(out, kind)
                _origin(e, *_pose(shape))
                g = ET.SubElement(e, "geometry")
                if shape.find("geometry/box") is not None:
                    ET.SubElement(g, "box", size=_text(shape, "geometry/box/size"))
                else:
                    ET.SubElement(g, "mesh", filename=_text(shape, "geometry/mesh/uri"),
                                  scale=_text(shape, "geometry/mesh/scale"))
    for joint in model.findall("joint"):
        parent, child = _text(joint, "parent"), _text(joint, "child")
        if parent == "world":
            continue
        out = ET.Element("joint", name=str(joint.get("name")), type=str(joint.get("type")))
        parts.append(out)
        ET.SubElement(out, "parent", link=parent)
        ET.SubElement(out, "child", link=child)
        xyz, q = pb.multiplyTransforms(*pb.invertTransform(*poses[parent]), *poses[child])
        _origin(out, list(xyz), list(q))
        if joint.get("type") != "fixed":
            ET.SubElement(out, "axis", xyz=_text(joint, "axis/xyz"))
            ET.SubElement(out, "limit", **{k: _text(joint, f"axis/limit/{k}")
                                           for k in ("lower", "upper", "effort", "velocity")})
    return compose_urdf(folder, "kuka_iiwa/model.urdf",
                        ("iiwa_to_wsg", "lbr_iiwa_link_7", "base_link", "0 0 0.045", "0 0 0"),
                        parts, "iiwa_wsg50_one_motor.urdf", trees=["kuka_iiwa/meshes", "gripper/meshes"])


@pytest.mark.slow
def test_the_one_motor_wsg50_as_the_doc_says(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    doc = (ROOT / "docs" / "ADD_A_ROBOT.md").read_text(encoding="utf-8")
    assert "wsg50_one_motor_gripper_new_free_base.sdf" in doc
    urdf = _compose(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert main(["embodiment", "init", str(urdf), "--name", "iiwawsg1", "-o", "wsg.yaml"]) == 0
    text = (tmp_path / "wsg.yaml").read_text(encoding="utf-8")
    desc = yaml.safe_load(text)
    # the jaws are the pads; each reads the finger fixed below it (the comment says so)
    assert desc["sensors"]["tactile"]["pads"] == ["gripper_left", "gripper_right"]
    assert "gripper_left:\n# finger_left" in text or "gripper_left: finger_left" in text
    assert desc["hand"]["actuated"] == ["gripper_left_hinge_joint", "gripper_right_hinge_joint"]
    assert desc["hand"]["max_force"] == 1.0  # the SDF's effort
    capsys.readouterr()
    assert main(["embodiment", "check", "wsg.yaml"]) != 0
    assert "error[MPC203]" in capsys.readouterr().out
    desc["hand"]["max_force"] = 30.0  # the doc's one edit
    (tmp_path / "wsg30.yaml").write_text(yaml.safe_dump(desc), encoding="utf-8")
    assert main(["embodiment", "check", "wsg30.yaml"]) == 0
    assert main(["compile", str(ROOT / "tasks" / "grasp_and_lift.xml"), "--target", "wsg30.yaml",
                 "-o", "lift.json"]) == 0
    capsys.readouterr()
    assert main(["run", "lift.json", "--format", "json"]) == 0
    assert_lifted(json.loads(capsys.readouterr().out))
