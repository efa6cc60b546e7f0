"""Bad input to `mpc embodiment init` and `check`: a URDF that does not load, names the model
lacks, a hand whose joints do not move the fingertips, an unreachable workspace. Each is a coded
diagnostic with a hint and exit 1, never an internal error (MPC999)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mpc.cli import main

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "cli"


def _run(capsys: pytest.CaptureFixture[str], *args: object) -> tuple[int, list[dict[str, object]]]:
    capsys.readouterr()
    code = main([str(a) for a in args] + ["--format", "json"])
    out = json.loads(capsys.readouterr().out)
    return code, out["diagnostics"] if isinstance(out, dict) else out


Result = tuple[int, list[dict[str, object]]]


def _init(capsys: pytest.CaptureFixture[str], urdf: Path, tmp_path: Path) -> Result:
    return _run(capsys, "embodiment", "init", urdf, "--name", "x", "-o", tmp_path / "x.yaml")


@pytest.mark.parametrize(("urdf", "code"), [
    ("broken.urdf", "MPC330"), ("noarm.urdf", "MPC338"), ("one_finger.urdf", "MPC339"),
    ("still_fingers.urdf", "MPC339"), ("tiny_arm.urdf", "MPC340")])
def test_init_refuses_a_model_it_cannot_describe(urdf: str, code: str, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    status, diags = _init(capsys, GOLDEN / urdf, tmp_path)
    assert status == 1
    assert [d["code"] for d in diags] == [code]
    assert diags[0]["hint"]
    assert not (tmp_path / "x.yaml").exists()


def test_pybullets_own_message_is_shown(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _, diags = _init(capsys, GOLDEN / "broken.urdf", tmp_path)
    assert "cannot find 'meshes/missing.stl'" in str(diags[0]["message"])


@pytest.mark.parametrize("text", ["", "not xml at all", "<robot name='r'><link name='a'/></robot>",
                                  "<robot name='r'><joint name='j' type='revolute'/></robot>",
                                  "<sdf version='1.6'/>", "\x00\xff" * 100])
def test_init_of_garbage_is_a_diagnostic(text: str, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    urdf = tmp_path / "garbage.urdf"
    urdf.write_bytes(text.encode("latin-1"))
    status, diags = _init(capsys, urdf, tmp_path)
    assert status == 1
    # bytes that are not UTF-8 are MPC002, as in every reader (they were "MPC339 utf-8")
    assert diags and all(str(d["code"]).startswith("MPC3") or d["code"] == "MPC002" for d in diags)


def test_init_of_a_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, diags = _init(capsys, tmp_path / "nowhere.urdf", tmp_path)
    assert (status, [d["code"] for d in diags]) == (1, ["MPC007"])  # as every missing input


def test_init_names_a_tool_or_hand_the_model_lacks(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    import pybullet_data

    panda = Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"
    status, diags = _run(capsys, "embodiment", "init", panda, "--name", "x", "-o",
                         tmp_path / "x.yaml", "--hand", "panda_finger_joint1,gripper")
    assert (status, [d["code"] for d in diags]) == (1, ["MPC331"])
    assert "panda_finger_joint2" in str(diags[0]["hint"])


def test_check_reports_every_name_the_model_lacks(capsys: pytest.CaptureFixture[str]) -> None:
    status, diags = _run(capsys, "embodiment", "check", GOLDEN / "names.yaml")
    assert status == 1
    assert sorted(d["code"] for d in diags) == ["MPC331", "MPC332", "MPC333", "MPC334"]
    assert all(d["line"] for d in diags)  # each at its key in the YAML
    hints = {d["code"]: d["hint"] for d in diags}
    assert hints["MPC331"] == "did you mean 'panda_joint4'?"


def test_compile_runs_the_static_checks_without_pybullet(tmp_path: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    task = Path(__file__).resolve().parents[2] / "tasks" / "grasp_and_lift.xml"
    status, diags = _run(capsys, "compile", task, "--target", GOLDEN / "names.yaml",
                         "-o", tmp_path / "b.json")
    assert status == 1
    assert {"MPC331", "MPC332", "MPC333", "MPC334"} <= {d["code"] for d in diags}


def test_check_reports_the_model(capsys: pytest.CaptureFixture[str]) -> None:
    status, diags = _run(capsys, "embodiment", "check", GOLDEN / "reach.yaml")
    assert status == 1
    assert sorted(d["code"] for d in diags) == ["MPC335", "MPC336", "MPC337", "MPC339"]
    hints = {d["code"]: d["hint"] for d in diags}
    # init sizes the box for a top-down tool only: on its own output MPC336 says what to edit,
    # not "run init" (user8 had just run it)
    assert "embodiment init" not in hints["MPC336"] and "workspace.min" in hints["MPC336"]


def test_compile_checks_the_model_without_loading_pybullet(tmp_path: Path) -> None:
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[2]
    code = ("import sys; from mpc.cli import main; "
            f"main(['compile', {str(root / 'tasks' / 'grasp_and_lift.xml')!r}, '--target', "
            f"{str(GOLDEN / 'names.yaml')!r}, '-o', {str(tmp_path / 'b.json')!r}]); "
            "print('pybullet' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=root,
                         check=False).stdout
    assert "MPC331" in out and out.splitlines()[-1] == "False"


def _edited_melfa(tmp_path: Path, edit: object, urdf_edit: object = None) -> Path:
    """A user's copy of melfa.yaml (and its model beside it), changed by `edit`."""
    import yaml

    from mpc.lower.embodiment import description
    from mpc.resources import data_dir

    data = description("melfa")
    data["name"] = "mymelfa"
    edit(data)  # type: ignore[operator]
    urdf = (data_dir("embodiments") / "models" / "melfa.urdf").read_text(encoding="utf-8")
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "melfa.urdf").write_text(
        urdf_edit(urdf) if urdf_edit else urdf, encoding="utf-8")  # type: ignore[operator]
    path = tmp_path / "mymelfa.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def test_a_joint_named_twice_is_an_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    def twice(data: dict) -> None:  # type: ignore[type-arg]
        data["arm"]["joints"][1] = data["arm"]["joints"][0]
        data["arm"]["joints"][3] = data["hand"]["joints"][0]

    status, diags = _run(capsys, "embodiment", "check", _edited_melfa(tmp_path, twice))
    assert status == 1
    assert [(d["code"], d["line"] is not None) for d in diags] == [("MPC307", True)] * 2
    assert "names 'joint1' again" in str(diags[0]["message"])
    assert "finger_left_joint' again: it is already in arm.joints" in str(diags[1]["message"])


def test_a_home_beyond_one_turn_of_a_joint_without_limits(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    def huge(data: dict) -> None:  # type: ignore[type-arg]
        data["arm"]["home"][5] = 1e308

    def continuous(urdf: str) -> str:
        return urdf.replace('<joint name="joint6" type="revolute">',
                            '<joint name="joint6" type="continuous">')

    status, diags = _run(capsys, "embodiment", "check", _edited_melfa(tmp_path, huge, continuous))
    assert (status, [d["code"] for d in diags]) == (1, ["MPC334"])
    assert "no limits: one turn either way" in str(diags[0]["message"])


def test_init_of_an_sdf_says_how_to_compose_a_urdf(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    import pybullet_data

    sdf = Path(pybullet_data.getDataPath()) / "kuka_iiwa" / "kuka_with_gripper2.sdf"
    status, diags = _init(capsys, sdf, tmp_path)
    assert (status, [d["code"] for d in diags]) == (1, ["MPC330"])
    assert "not a URDF" in str(diags[0]["message"]) and "iiwa_wsg50.urdf" in str(diags[0]["hint"])


def _inverted(tmp_path: Path, joints: str) -> Path:
    """The Panda's URDF with the limits of the `joints` ("arm", "hand") swapped (lower > upper:
    pybullet's "no limit")."""
    import re

    text = (Path(__file__).resolve().parents[2] / "embodiments" / "models" / "panda.urdf").read_text()
    lines = text.splitlines(keepends=True)
    joint = ""
    for k, line in enumerate(lines):
        named = re.search(r'<joint name="([^"]+)"', line)
        joint = named.group(1) if named else joint
        if ("finger" in joint) == (joints == "hand"):
            lines[k] = re.sub(r'lower="([^"]*)" upper="([^"]*)"', r'lower="\2" upper="\1"', line)
    urdf = tmp_path / "inverted.urdf"
    urdf.write_text("".join(lines))
    return urdf


def test_init_refuses_a_finger_slide_without_limits_at_its_joint(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Every limit inverted (the hostile sweep's case, which ran past 20 s under load and then
    wrote fingertips 0.81 m apart read off an invented +-pi m travel): the prismatic finger
    has no travel to read, so init says so at its <joint> line, in well under 10 s."""
    import time

    urdf = _inverted(tmp_path, "hand")
    text = urdf.read_text()
    start = time.perf_counter()
    status, diags = _init(capsys, urdf, tmp_path)
    assert time.perf_counter() - start < 10.0
    assert (status, [d["code"] for d in diags]) == (1, ["MPC339"])
    line = text[:text.index('<joint name="panda_finger_joint1"')].count("\n") + 1
    assert (diags[0]["line"], diags[0]["column"]) == (line, 3)
    assert "'panda_finger_joint1' has no limits" in str(diags[0]["message"])
    assert "<limit lower=" in str(diags[0]["hint"])
    assert not (tmp_path / "x.yaml").exists()


def test_a_revolute_joint_without_limits_turns_one_turn_either_way(tmp_path: Path) -> None:
    """The arm's revolute joints with inverted limits are continuous ones to the inference:
    their travel is -pi..pi (what the IK and the home search use), the URDF's numbers unused."""
    import math

    from mpc.sim.robot.probe import Probe
    from mpc.sim.robot.robot import resolve_urdf

    urdf = resolve_urdf(str(_inverted(tmp_path, "arm")), tmp_path)  # its meshes: pybullet_data
    with Probe(urdf, (0.0, 0.0, 0.0), (0.0, 0.0, 90.0)) as probe:
        arm = probe.by_name["panda_joint4"]
        assert not arm.limited and arm.range == (-math.pi, math.pi)
        finger = probe.by_name["panda_finger_joint1"]
        assert finger.limited and finger.range == (0.0, 0.04)
