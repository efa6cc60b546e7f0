"""docs/ADD_A_ROBOT.md, "Other arms from pybullet_data": r2d2.urdf's gripper (the PR2's pincers,
their pivots 2 cm off the axis, each with a fixed tip) on xarm/xarm6_robot.urdf, composed as the
doc says, then init, check, compile and run. The hand's opening is measured where a grasp holds
the object (between the tips' inner faces over the pads' last 1.5 cm): 128.9 mm open, where the
pads' boxes, which span from the pivots to the tips, gave 8.2 mm and every task that describes
its objects was refused (MPC350). A 4 cm cube stacked on a 5 cm one and a 5 x 5 x 10 cm box
placed on a block then run to success as written."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pybullet_data
import pytest
from support import compose_urdf, init_robot
from test_add_pr2_gripper import STACK  # tests/sim is on the path (rootdir conftest)

from mpc.cli import main
from mpc.lower import opening
from mpc.lower.embodiment import require

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(pybullet_data.getDataPath())
GRIPPER = ("gripper_pole", "left_gripper", "left_tip", "right_gripper", "right_tip")


def _compose(folder: Path) -> Path:
    """The doc's composition: r2d2's gripper links and the joints below the pole appended to
    the xArm6, a fixed joint from `link6` to `gripper_pole` (`rpy 0 -1.5708 0`: the pole's x,
    along which the fingers point, onto the flange's z), the meshes copied beside the URDF."""
    parts = []
    for el in ET.parse(DATA / "r2d2.urdf").getroot():
        child = el.find("child")
        if (el.tag == "link" and el.get("name") in GRIPPER) or (
                el.tag == "joint" and child is not None and child.get("link") in GRIPPER[1:]):
            parts.append(el)
    return compose_urdf(folder, "xarm/xarm6_robot.urdf",
                        ("xarm_to_gripper", "link6", "gripper_pole", "0 0 0", "0 -1.5707963 0"),
                        parts, "xarm_r2d2.urdf", trees=["xarm/xarm_description"],
                        files=["l_finger.stl", "l_finger_tip.stl"])


def _box(width: float) -> str:
    """STACK with its picked cube `width` m across (from above the jaws close across it)."""
    return STACK.replace("size: [0.04, 0.04, 0.04]", f"size: [{width}, {width}, 0.04]")


@pytest.fixture
def described(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    doc = (ROOT / "docs" / "ADD_A_ROBOT.md").read_text(encoding="utf-8")
    assert "r2d2.urdf" in doc and "xarm/xarm6_robot.urdf" in doc
    path, desc = init_robot(tmp_path / "model", _compose, "xarmr2", monkeypatch)
    assert desc["sensors"]["tactile"]["pads"] == ["left_gripper", "right_gripper"]
    assert main(["embodiment", "check", "xarmr2.yaml"]) == 0
    return path


def test_the_pincers_open_where_the_object_is_held(described: Path, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    span = opening.opening(require(str(described)), "parallel_preshape")
    assert span == pytest.approx(0.1289, abs=0.001)  # the boxes' 8.2 mm before
    for width, code in ((0.04, 0), (round(span + 0.005, 3), 1)):
        task = tmp_path / f"cube_{width}.yaml"
        task.write_text(_box(width), encoding="utf-8")
        capsys.readouterr()
        assert main(["compile", str(task), "--target", str(described), "-o",
                     str(tmp_path / "out.json")]) == code
        out = capsys.readouterr()
        assert ("MPC350" in out.out + out.err) == bool(code), (width, out)


@pytest.mark.slow
def test_a_stack_and_a_place_run_as_written(described: Path, tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "stack.yaml").write_text(STACK, encoding="utf-8")
    place = ROOT / "tests" / "sim" / "tasks" / "place_on_block.yaml"
    for task in (tmp_path / "stack.yaml", place):
        assert main(["compile", str(task), "--target", str(described), "-o",
                     str(tmp_path / f"{task.stem}.json")]) == 0
    capsys.readouterr()
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(tmp_path / "stack.json"), "--format", "json"]) == 0
    trace = json.loads(capsys.readouterr().out)
    assert trace["final_state"] == "success_end"
    top = trace["objects"]["b"]["final"]["position"]
    assert top[:2] == pytest.approx([0.1, 0.6], abs=0.01)  # on cube a
    assert top[2] == pytest.approx(0.05 + 0.02, abs=0.005)
    assert main(["run", str(tmp_path / "place_on_block.json"), "--format", "json"]) == 0
    trace = json.loads(capsys.readouterr().out)
    assert trace["final_state"] == "success_end"
    box = trace["objects"]["box"]["final"]["position"]
    assert box == pytest.approx([0.0, 0.5, 0.06 + 0.05], abs=0.01)  # on the 6 cm block


@pytest.mark.slow
def test_a_two_centimetre_cube_is_lifted_with_the_tips_clear_of_the_table(
        described: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """The pincers' tips swing 8 mm deeper closing than open (33 mm past the tool point against
    25 mm): the close stand-off's surface floor (`approach.tips_in`) puts the tool 3.8 cm above
    the cube's centre, not the 2 cm guarded stand-off, at which the right tip pressed ~53 N into
    the table and the grasp ended "no stable grasp in 5.0 s"."""
    task = ROOT / "tests" / "sim" / "tasks" / "small_cube.yaml"
    assert main(["compile", str(task), "--target", str(described), "-o",
                 str(tmp_path / "cube.json")]) == 0
    capsys.readouterr()
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(tmp_path / "cube.json"), "--format", "json"]) == 0
    trace = json.loads(capsys.readouterr().out)
    assert trace["final_state"] == "success_end", trace["reason"]
    assert trace["objects"]["dice"]["final"]["position"][2] > 0.01 + 0.10  # lifted >= 10 cm
