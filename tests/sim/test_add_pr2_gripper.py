"""docs/ADD_A_ROBOT.md, "Other arms from pybullet_data": kuka_iiwa/model.urdf with pr2_gripper.urdf,
composed as the doc says, then init, check, compile and run of tasks/grasp_and_lift.xml from
another folder; and what init names that the doc warns of (the pads are the moving links, not
the fixed tips)."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pybullet_data
import pytest
import yaml

from mpc.cli import main

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(pybullet_data.getDataPath())


def _compose(folder: Path) -> Path:
    """The doc's composition: the gripper's links and joints appended, a fixed joint onto the
    flange, every mesh copied beside the URDF (relative paths)."""
    arm = ET.parse(DATA / "kuka_iiwa" / "model.urdf").getroot()
    shutil.copytree(DATA / "kuka_iiwa" / "meshes", folder / "meshes")
    for mesh in ("l_finger_collision.stl", "l_finger_tip.stl"):
        shutil.copy(DATA / mesh, folder)
    joint = ET.SubElement(arm, "joint", name="iiwa_to_pr2", type="fixed")
    ET.SubElement(joint, "parent", link="lbr_iiwa_link_7")
    ET.SubElement(joint, "child", link="gripper_pole")
    ET.SubElement(joint, "origin", xyz="0 0 0.045", rpy="0 -1.5707963 0")
    arm.extend(el for el in ET.parse(DATA / "pr2_gripper.urdf").getroot() if el.tag in ("link", "joint"))
    out = folder / "iiwa_pr2.urdf"
    ET.ElementTree(arm).write(out)
    return out


@pytest.mark.slow
def test_the_iiwa_with_the_pr2_gripper_as_the_doc_says(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    doc = (ROOT / "docs" / "ADD_A_ROBOT.md").read_text(encoding="utf-8")
    assert "pr2_gripper.urdf" in doc and "`rpy 0 -1.5708 0`" in doc
    model = tmp_path / "model"
    model.mkdir()
    urdf = _compose(model)
    monkeypatch.chdir(model)
    assert main(["embodiment", "init", str(urdf), "--name", "iiwapr2", "-o", "iiwapr2.yaml"]) == 0
    desc = yaml.safe_load((model / "iiwapr2.yaml").read_text(encoding="utf-8"))
    assert desc["sensors"]["wrist_ft"]["joint"] == "iiwa_to_pr2"
    # the doc: init names the moving links as pads, not the fixed tips below them
    assert desc["sensors"]["tactile"]["pads"] == ["left_gripper", "right_gripper"]
    assert main(["embodiment", "check", "iiwapr2.yaml"]) == 0
    assert main(["compile", str(ROOT / "tasks" / "grasp_and_lift.xml"), "--target", "iiwapr2.yaml",
                 "-o", str(tmp_path / "lift.json")]) == 0
    capsys.readouterr()
    monkeypatch.chdir(tmp_path)  # not the model's folder: the bundle runs from anywhere
    assert main(["run", str(tmp_path / "lift.json"), "--format", "json"]) == 0
    trace = json.loads(capsys.readouterr().out)
    (motion,) = trace["objects"].values()
    assert trace["final_state"] == "success_end"
    assert motion["final"]["position"][2] - motion["initial"]["position"][2] >= 0.10
