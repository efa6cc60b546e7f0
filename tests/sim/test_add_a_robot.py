"""docs/ADD_A_ROBOT.md, followed literally: `mpc embodiment init` on a URDF, `mpc embodiment
check`, `mpc compile`, `mpc run` of tasks/grasp_and_lift.xml, for pybullet_data's Panda and
xArm6 (a six-joint linkage gripper), the iiwa's composed model and the three-finger UJI
hand's; and a user's folder of robots (`--embodiments`, MPC_EMBODIMENTS)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pybullet_data
import pytest
from support import Pusher

from mpc.cli import main
from mpc.lower.embodiment import list_embodiments
from mpc.resources import data_dir

ROOT = Path(__file__).resolve().parents[2]
TASK = ROOT / "tasks" / "grasp_and_lift.xml"
DOC = ROOT / "docs" / "ADD_A_ROBOT.md"
MODELS = {"mypanda": Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf",
          "myxarm": Path(pybullet_data.getDataPath()) / "xarm" / "xarm6_with_gripper.urdf",
          "myiiwa": data_dir("embodiments") / "models" / "iiwa_wsg50.urdf",
          "myuji": data_dir("embodiments") / "models" / "uji.urdf"}  # a three-finger hand


def _mpc(*args: str) -> int:
    return main([str(a) for a in args])


def test_the_doc_shows_these_commands() -> None:
    text = DOC.read_text(encoding="utf-8")
    for command in ("mpc embodiment init", "mpc embodiment check", "mpc compile", "mpc run",
                    "--embodiments", "MPC_EMBODIMENTS", "MPC_MODEL_PATH"):
        assert command in text, command


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(MODELS))
def test_from_a_urdf_to_a_successful_run(name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPC_MODEL_PATH", str(MODELS[name].parent))
    assert _mpc("embodiment", "init", MODELS[name], "--name", name, "-o", f"{name}.yaml") == 0
    text = (tmp_path / f"{name}.yaml").read_text(encoding="utf-8")
    assert text.startswith(f"# {name}: written by `mpc embodiment init")
    assert _mpc("embodiment", "check", f"{name}.yaml") == 0
    assert _mpc("compile", TASK, "--target", f"{name}.yaml", "-o", "lift.json") == 0
    capsys.readouterr()
    other = tmp_path / "elsewhere"
    other.mkdir()
    monkeypatch.chdir(other)  # the bundle names its model by path and hash: it runs from here
    assert _mpc("run", tmp_path / "lift.json", "--format", "json") == 0
    trace = json.loads(capsys.readouterr().out)
    assert trace["final_state"] == "success_end"
    (motion,) = trace["objects"].values()
    assert motion["final"]["position"][2] - motion["initial"]["position"][2] >= 0.10


@pytest.mark.slow
def test_a_folder_of_robots(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                            capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "robots"
    folder.mkdir()
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("MPC_EMBODIMENTS", raising=False)
    assert _mpc("embodiment", "init", MODELS["mypanda"], "--name", "mypanda",
                "-o", folder / "mypanda.yaml") == 0
    capsys.readouterr()
    assert _mpc("targets", "--task", TASK, "--embodiments", folder, "--format", "json") == 0
    rows = {r["target"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["mypanda"]["compiles"]
    monkeypatch.setenv("MPC_EMBODIMENTS", str(folder))
    assert _mpc("compile", TASK, "--target", "mypanda", "-o", "lift.json") == 0
    assert _mpc("explain", "--target", "mypanda") == 0
    assert re.search(r"mypanda", capsys.readouterr().out)


@pytest.mark.slow
@pytest.mark.parametrize("name", list_embodiments())
def test_every_shipped_robot_checks_clean(name: str) -> None:
    """`mpc embodiment check` finds no error in a shipped description: its workspace is where
    the tool reaches pointing down (side-approach findings are warnings)."""
    from mpc.diagnostics import Severity
    from mpc.lower.embodiment_probe import check

    found = check(str(data_dir("embodiments") / f"{name}.yaml"))
    assert [d.message for d in found if d.level is Severity.ERROR] == []


def test_targets_reports_a_description_that_does_not_load(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A user's broken description is a warning at its file:line:col; the rest are listed."""
    (tmp_path / "broken.yaml").write_text("name: broken\nworkspce: 1\n", encoding="utf-8")
    assert _mpc("targets", "--embodiments", tmp_path) == 0
    out, err = capsys.readouterr()
    assert "broken.yaml:2:1: warning[MPC307]" in err and "did you mean 'workspace'?" in err
    assert "panda" in out and "broken" not in out
    assert _mpc("targets", "--embodiments", tmp_path, "--format", "json") == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["panda"]["loads"] and not rows["broken"]["loads"]
    assert {d["severity"] for d in rows["broken"]["diagnostics"]} == {"warning"}


def _fingers_on_the_arm(folder: Path) -> Path:
    """The shipped Panda model with its fingers hung straight on panda_link7 (the palm's two
    fixed joints composed into the finger joints' origins): no fixed joint between the arm
    and the fingers."""
    text = (data_dir("embodiments") / "models" / "panda.urdf").read_text(encoding="utf-8")
    for finger in ("panda_leftfinger", "panda_rightfinger"):
        text = text.replace(f'<parent link="panda_hand"/>\n    <child link="{finger}"/>\n'
                            '    <origin rpy="0 0 0" xyz="0 0 0.0584"/>',
                            f'<parent link="panda_link7"/>\n    <child link="{finger}"/>\n'
                            '    <origin rpy="0 0 -0.785398163397" xyz="0 0 0.1654"/>')
    assert text.count('<parent link="panda_link7"/>') == 3
    path = folder / "panda_bare.urdf"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.slow
def test_a_wrist_ft_without_a_fixed_joint(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    """No fixed joint between arm and hand: init puts the F/T on the arm's last joint, check
    accepts it, and it reads a push on a finger like the shipped Panda's fixed-joint F/T."""
    from mpc.lower.embodiment import description
    from mpc.sim.robot.robot import Robot, quat_to_matrix
    from mpc.sim.world.world import World

    urdf = _fingers_on_the_arm(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert _mpc("embodiment", "init", urdf, "--name", "bare", "-o", "bare.yaml") == 0
    assert "wrist_ft: the arm's last joint" in (tmp_path / "bare.yaml").read_text(encoding="utf-8")
    assert _mpc("embodiment", "check", "bare.yaml") == 0
    capsys.readouterr()
    data = description(str(tmp_path / "bare.yaml"))
    assert data["sensors"]["wrist_ft"] == {"joint": "panda_joint7"}
    readings = []
    for robot_data, folder in ((data, tmp_path), (description("panda"), None)):
        with World({"objects": []}, seed=0) as world:
            robot = Robot(world, robot_data, base_dir=folder)
            robot.hold_position()
            for _ in range(120):
                world.step()
            robot.tare()
            # 10 N on the inner face of the open finger on tool +y, pressed outwards from
            # between the fingers (a contact can only push)
            tool, quat = robot.tool_pose()
            rot = quat_to_matrix(quat)
            pad = max((int(p) for p in robot.hand.pad_links if p is not None),
                      key=lambda p, r=robot: float((rot.T @ (np.array(
                          r.client.getLinkState(r.id, p)[0]) - tool))[1]))
            face = np.array(robot.client.getLinkState(robot.id, pad)[0])
            face[2] = tool[2]
            out = (face - tool) / np.linalg.norm(face - tool)
            Pusher(world, robot.id, pad, face, 10.0 * out, reach=float(np.linalg.norm(face - tool)),
                   slider=True)
            for _ in range(240):
                world.step()
            readings.append(robot.wrist_wrench()[:3])
            expected = rot.T @ (10.0 * out)
            assert readings[-1] == pytest.approx(expected, abs=1.0)
    assert readings[0] == pytest.approx(readings[1], abs=0.5)


# docs/ADD_A_ROBOT.md, "How iiwa.yaml was made": the keys edited after `mpc embodiment init`
IIWA_EDITS = {("summary",), ("task_frame", "base_position"), ("workspace",), ("arm", "tool"),
              ("arm", "home"), ("arm", "max_joint_velocity"), ("hand", "closing_axis"),
              ("hand", "palm_depth"), ("hand", "shapes"), ("hand", "levers"),
              ("hand", "max_force"), ("hand", "max_speed")}


def _leaves(data: object, path: tuple[str, ...] = ()) -> dict[tuple[str, ...], object]:
    if isinstance(data, dict):
        out: dict[tuple[str, ...], object] = {}
        for key, value in data.items():
            out.update(_leaves(value, (*path, key)))
        return out
    return {path: data}


def test_iiwa_yaml_is_init_plus_the_documented_edits(tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    from mpc.lower.embodiment import description
    from mpc.lower.embodiment_init import init_description

    models = data_dir("embodiments") / "models"
    monkeypatch.setenv("MPC_MODEL_PATH", str(models))
    _, made = init_description(models / "iiwa_wsg50.urdf", "iiwa",
                               data_dir("embodiments") / "iiwa.yaml")
    shipped = description("iiwa")

    def edited(path: tuple[str, ...]) -> bool:
        return any(path[:len(e)] == e for e in IIWA_EDITS)

    init, final = _leaves(made), _leaves(shipped)
    assert {p for p in init if not edited(p)} == {p for p in final if not edited(p)}
    differ = [p for p in init if not edited(p) and init[p] != final[p]]
    assert differ == []
    for edit in IIWA_EDITS:  # each is an edit: the shipped value is not init's
        def under(leaves: dict[tuple[str, ...], object], e: tuple[str, ...] = edit) -> dict:  # type: ignore[type-arg]
            return {p: v for p, v in leaves.items() if p[:len(e)] == e}
        assert under(final) and under(init) != under(final), edit


@pytest.mark.slow
def test_a_user_robot_in_the_cross_embodiment_experiment(tmp_path: Path,
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    """`mpc experiment cross-embodiment --embodiments DIR` takes an init-made xArm6: it pushes,
    then picks, carries (the four-bar fingers hold the box sideways) and places."""
    from mpc.experiment.cross import cross_robots, cross_trial

    monkeypatch.setenv("MPC_EMBODIMENTS", str(tmp_path))
    assert _mpc("embodiment", "init", MODELS["myxarm"], "--name", "myxarm",
                "-o", tmp_path / "myxarm.yaml") == 0
    assert "myxarm" in cross_robots()
    result = cross_trial({"object": "myxarm", "condition": "same-world", "seed": 0})
    assert [s["outcome"] for s in result["steps"]] == ["success", "success"], result["steps"]


@pytest.mark.parametrize("name", ["mypanda", "myxarm"])
def test_init_writes_a_parallel_grippers_palm_depth(name: str, tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    """The palm's face behind the tool point (stand-offs keep it off the object): from the
    model, between the tool point and the flange, and deeper than the fingertips' 2 cm margin
    (the tool point lies 2 cm back from their ends, the palm behind it)."""
    from mpc.lower.embodiment_init import init_description

    monkeypatch.setenv("MPC_MODEL_PATH", str(MODELS[name].parent))
    text, made = init_description(MODELS[name], name, tmp_path / f"{name}.yaml")
    depth = made["hand"]["palm_depth"]
    flange = float(np.linalg.norm(made["arm"]["tool"]["xyz"]))
    assert 0.02 < depth < flange, (depth, flange)
    assert f"palm_depth: {depth}" in text
