"""docs/ADD_A_ROBOT.md, "Other arms from pybullet_data": kuka_iiwa/model.urdf with pr2_gripper.urdf,
composed as the doc says, then init, check, compile and run of tasks/grasp_and_lift.xml from
another folder, and of a 4 cm cube stacked on a 5 cm one: init names the moving links as pads,
each a rigid group with the fixed tip below it (the pad reads both; the tool frame is found from
the tips' ends), and its output runs both as written."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pybullet_data
import pytest
from support import assert_lifted, compose_urdf, init_robot

from mpc.cli import main

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(pybullet_data.getDataPath())


def _compose(folder: Path) -> Path:
    """The doc's composition: the gripper's links and joints appended, a fixed joint onto the
    flange, every mesh copied beside the URDF (relative paths)."""
    gripper = ET.parse(DATA / "pr2_gripper.urdf").getroot()
    return compose_urdf(folder, "kuka_iiwa/model.urdf",
                        ("iiwa_to_pr2", "lbr_iiwa_link_7", "gripper_pole", "0 0 0.045", "0 -1.5707963 0"),
                        [el for el in gripper if el.tag in ("link", "joint")], "iiwa_pr2.urdf",
                        trees=["kuka_iiwa/meshes"], files=["l_finger_collision.stl", "l_finger_tip.stl"])


@pytest.mark.slow
def test_the_iiwa_with_the_pr2_gripper_as_the_doc_says(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    doc = (ROOT / "docs" / "ADD_A_ROBOT.md").read_text(encoding="utf-8")
    assert "pr2_gripper.urdf" in doc and "`rpy 0 -1.5708 0`" in doc
    model = tmp_path / "model"
    _, desc = init_robot(model, _compose, "iiwapr2", monkeypatch)
    assert desc["sensors"]["wrist_ft"]["joint"] == "iiwa_to_pr2"
    # the doc: init names the moving links as pads; each reads the fixed tip below it too
    assert desc["sensors"]["tactile"]["pads"] == ["left_gripper", "right_gripper"]
    # the tool point 2 cm back from the tips' ends (the pads' rigid groups), not the moving
    # links' (0.3111 m when a pad was its link alone: the tips then reached 34 mm past it)
    assert desc["arm"]["tool"]["xyz"][2] == pytest.approx(0.334, abs=0.002)
    assert main(["embodiment", "check", "iiwapr2.yaml"]) == 0
    (tmp_path / "stack.yaml").write_text(STACK, encoding="utf-8")
    for task, out in ((ROOT / "tasks" / "grasp_and_lift.xml", "lift.json"),
                      (tmp_path / "stack.yaml", "stack.json")):
        assert main(["compile", str(task), "--target", "iiwapr2.yaml", "-o", str(tmp_path / out)]) == 0
    capsys.readouterr()
    monkeypatch.chdir(tmp_path)  # not the model's folder: the bundle runs from anywhere
    assert main(["run", str(tmp_path / "lift.json"), "--format", "json"]) == 0
    assert_lifted(json.loads(capsys.readouterr().out))
    assert main(["run", str(tmp_path / "stack.json"), "--format", "json"]) == 0
    trace = json.loads(capsys.readouterr().out)
    assert trace["final_state"] == "success_end"
    top = trace["objects"]["b"]["final"]["position"]
    assert top[:2] == pytest.approx([0.1, 0.6], abs=0.01)  # on cube a
    assert top[2] == pytest.approx(0.05 + 0.02, abs=0.005)  # its centre 2 cm above a's top


# a 4 cm cube (b) picked from above and stacked on a 5 cm one (a): the fixed tips, which reach
# past the moving links, must close on b, not press into the table beside it (they did when the
# tool frame was found from the moving links alone: "no stable grasp")
STACK = """\
statemachine:
  name: stack_b_on_a
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: a, shape: box, size: [0.05, 0.05, 0.05], mass: 0.1, position: [0.1, 0.6, 0.025],
         approach: [0, 0, -1]}
      - {name: b, shape: box, size: [0.04, 0.04, 0.04], mass: 0.05, position: [0.3, 0.6, 0.02],
         approach: [0, 0, -1]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: b, distance: 0.12}
    - {name: preshape, type: move, movement: guarded, hand_shape: parallel_preshape, object: b, velocity: 0.1}
    - {name: grasp, type: grasp, object: b}
    - {name: lift, type: transport, movement: guarded, object: b,
       path: [{position: [0.3, 0.6, 0.2]}], velocity: 0.15}
    - {name: carry, type: transport, movement: guarded, object: b,
       path: [{position: [0.1, 0.6, 0.2]}], velocity: 0.15}
    - {name: put_down, type: place, movement: guarded, object: b, velocity: 0.05, force_threshold: 3}
    - {name: let_go, type: release, hand_shape: open, distance: 0.08}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: preshape, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: preshape, destination: grasp, events: [success]}
    - {origin: preshape, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: grasp, destination: lift, events: [success, grasp_stable]}
    - {origin: grasp, destination: fail_end, events: [failure]}
    - {origin: grasp, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: lift, destination: carry, events: [success, grasp_stable]}
    - {origin: lift, destination: fail_end, events: [grasp_lost]}
    - {origin: lift, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: carry, destination: put_down, events: [success, grasp_stable]}
    - {origin: carry, destination: fail_end, events: [grasp_lost]}
    - {origin: carry, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: put_down, destination: let_go, events: [success]}
    - {origin: put_down, destination: fail_end, events: [failure]}
    - {origin: put_down, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: let_go, destination: success_end, events: [success]}
    - {origin: let_go, destination: fail_end, events: [{timeout: {duration: 10}}]}
"""


def test_the_hands_pad_faces_are_the_tips(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Hand.pad_opening (the release's and the pregrasp sizes' pad-to-pad distance) reads each
    pad's rigid group where it meets the object, the fixed tip's box, not the pincer link's
    origin, its pivot: 103.8 mm open and 10.0 mm closed between the tips' inner faces (20.0 mm,
    the pivots, in both before); `opening.opening` (the compiler's, over the tips' last 1.5 cm
    by closest points) says 106.0 mm open."""
    from mpc.lower import opening
    from mpc.lower.embodiment import require
    from mpc.sim.robot.robot import Robot
    from mpc.sim.world.world import World

    _, data = init_robot(tmp_path, _compose, "iiwapr2", monkeypatch)
    hand = Robot(World({}, seed=0), data, base_dir=tmp_path).hand
    widths = {}
    for shape in ("open", "closed"):
        hand._opening_at(hand.shape_targets(shape))
        widths[shape] = hand.pad_opening()
    assert widths["open"] == pytest.approx(0.1038, abs=0.001)
    assert widths["closed"] == pytest.approx(0.0100, abs=0.001)
    span = opening.opening(require(str(tmp_path / "iiwapr2.yaml")), "open")
    assert span == pytest.approx(0.1060, abs=0.001)  # None before: the pads' boxes overlapped
