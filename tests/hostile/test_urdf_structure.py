"""A user's URDF (hostile8's harness): a model pybullet would crash on (a link with two parents
or its own parent: a segmentation fault in `mpc embodiment check`) or load as nonsense (negative
mass, NaN limits) is refused at compile time and before pybullet reads it, at the URDF's line."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from mpc.resources import data_dir
from mpc.sim.robot.urdf import Urdf, UrdfError

ROOT = Path(__file__).resolve().parents[2]
PANDA_URDF = (data_dir("embodiments") / "models" / "panda.urdf").read_text(encoding="utf-8")
EXTRA_JOINT = '<joint name="x" type="fixed"><parent link="{p}"/><child link="{c}"/></joint></robot>'

BROKEN = {
    "own parent": (PANDA_URDF.replace("</robot>", EXTRA_JOINT.format(p="panda_link3", c="panda_link3")),
                   "already has the parent"),
    "two parents": (PANDA_URDF.replace("</robot>", EXTRA_JOINT.format(p="panda_link1", c="panda_link5")),
                    "already has the parent"),
    "missing link": (PANDA_URDF.replace("</robot>", EXTRA_JOINT.format(p="panda_link8", c="ghost")),
                     "'ghost' is not declared"),
    "negative mass": (re.sub(r'<mass value="[^"]*"', '<mass value="-1"', PANDA_URDF, count=1), "mass '-1'"),
    "nan inertia": (re.sub(r'ixx="[^"]*"', 'ixx="nan"', PANDA_URDF, count=1), "inertia ixx='nan'"),
    "word limit": (re.sub(r'upper="[^"]*"', 'upper="abc"', PANDA_URDF, count=1), "upper='abc'"),
    "zero axis": (PANDA_URDF.replace('<child link="panda_link1"/>\n    <axis xyz="0 0 1"/>',
                                     '<child link="panda_link1"/>\n    <axis xyz="0 0 0"/>'), "axis '0 0 0'"),
    "unknown type": (PANDA_URDF.replace('type="revolute"', 'type="warp"', 1), "type 'warp'"),
    "joint twice": (PANDA_URDF.replace("</robot>", '<link name="e"/><joint name="panda_joint1" type="fixed">'
                                       '<parent link="panda_link8"/><child link="e"/></joint></robot>'),
                    "declared twice"),
}


@pytest.mark.parametrize("case", list(BROKEN))
def test_a_broken_urdf_is_named_at_its_line(case: str, tmp_path: Path) -> None:
    text, words = BROKEN[case]
    assert text != PANDA_URDF
    path = tmp_path / "m.urdf"
    path.write_text(text, encoding="utf-8")
    problems = Urdf(path).problems
    assert any(words in p for p in problems), problems
    assert all(re.match(r"m\.urdf(:\d+)?: ", p) for p in problems), problems


def test_the_shipped_and_pybullet_data_models_have_no_problems() -> None:
    from mpc.sim.world.world import pybullet_data

    models = [*data_dir("embodiments").glob("models/*.urdf"),
              *Path(pybullet_data.getDataPath()).glob("franka_panda/*.urdf"),
              *Path(pybullet_data.getDataPath()).glob("kuka_iiwa/*.urdf"),
              Path(pybullet_data.getDataPath()) / "cube_no_rotation.urdf"]  # lower > upper: no limit
    for path in models:
        assert Urdf(path).problems == [], path


def test_too_many_links_and_unbounded_files_are_refused(tmp_path: Path) -> None:
    big = tmp_path / "big.urdf"
    big.write_text('<robot name="b">' + "".join(f'<link name="l{i}"/>' for i in range(1001)) + "</robot>")
    assert "over the limit of 1,000" in Urdf(big).problems[0]
    os.symlink("/dev/zero", tmp_path / "zero.urdf")
    for path in (tmp_path / "zero.urdf", tmp_path):
        with pytest.raises(UrdfError):
            Urdf(path)
    doctype = tmp_path / "d.urdf"
    doctype.write_text('<!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]><robot name="&x;"/>')
    with pytest.raises(UrdfError, match="DOCTYPE"):
        Urdf(doctype)


def _robot(tmp: Path, urdf: str) -> Path:
    (tmp / "models").mkdir()
    (tmp / "models" / "panda.urdf").write_text(urdf, encoding="utf-8")
    text = (data_dir("embodiments") / "panda.yaml").read_text(encoding="utf-8")
    (tmp / "r.yaml").write_text(text.replace("name: panda", "name: myrobot", 1), encoding="utf-8")
    return tmp / "r.yaml"


def _mpc(*args: str) -> tuple[int, str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-m", "mpc", *args], capture_output=True, text=True,
                          env=env, timeout=120, check=False)
    return done.returncode, done.stdout + done.stderr


@pytest.mark.parametrize("command", ["compile", "check"])
def test_compile_and_check_refuse_a_link_with_two_parents(command: str, tmp_path: Path) -> None:
    desc = _robot(tmp_path, BROKEN["two parents"][0])
    args = ["compile", str(data_dir("tasks") / "grasp_and_lift.xml"), "-t", str(desc), "-o",
            str(tmp_path / "o.json")] if command == "compile" else ["embodiment", "check", str(desc)]
    status, output = _mpc(*args)
    assert status == 1, output  # was 0 for compile, a segmentation fault (139) for check
    assert "[MPC330]" in output and "panda.urdf:" in output and "help:" in output, output
    assert "Traceback" not in output and not (tmp_path / "o.json").exists()


def test_init_names_the_users_file_not_its_cached_copy(tmp_path: Path) -> None:
    urdf = tmp_path / "p.urdf"  # package:// meshes: init loads a content-named copy (p-SHA256.urdf)
    urdf.write_text(BROKEN["two parents"][0], encoding="utf-8")
    status, output = _mpc("embodiment", "init", str(urdf), "--name", "r", "-o", str(tmp_path / "r.yaml"))
    assert status == 1 and "[MPC330]" in output and "p.urdf:" in output, output
    assert not re.search(r"[0-9a-f]{64}", output), output


def test_init_of_binary_bytes_says_they_are_not_utf8(tmp_path: Path) -> None:
    urdf = tmp_path / "b.urdf"
    urdf.write_bytes(bytes(range(256)) * 8)
    status, output = _mpc("embodiment", "init", str(urdf), "--name", "r", "-o", str(tmp_path / "r.yaml"))
    assert status == 1 and "[MPC002]" in output and "not UTF-8" in output, output  # was "MPC339 utf-8"


def test_a_missing_mesh_is_found_without_pybullet(tmp_path: Path) -> None:
    from mpc.sim.world.models import pybullet_root

    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "here.stl").write_bytes(b"solid x\nendsolid x\n")
    urdf = tmp_path / "m.urdf"
    urdf.write_text('<robot name="m"><link name="a"><visual><geometry><mesh filename="meshes/here.stl"/>'
                    '</geometry></visual><collision><geometry><mesh filename="package://nowhere/x.stl"/>'
                    '</geometry></collision></link>\n<link name="b"><visual><geometry>'
                    '<mesh filename="package://franka_panda/meshes/collision/link0.obj"/></geometry></visual>'
                    "</link></robot>", encoding="utf-8")
    missing = Urdf(urdf).missing_meshes(pybullet_root())
    assert len(missing) == 1 and "m.urdf:1: the mesh 'package://nowhere/x.stl'" in missing[0], missing
    for path in data_dir("embodiments").glob("models/*.urdf"):
        assert Urdf(path).missing_meshes(pybullet_root()) == [], path


def test_compile_refuses_a_model_whose_mesh_is_missing(tmp_path: Path) -> None:
    broken = re.sub(r'filename="[^"]*"', 'filename="nowhere/missing.stl"', PANDA_URDF, count=1)
    desc = _robot(tmp_path, broken)
    status, output = _mpc("compile", str(data_dir("tasks") / "grasp_and_lift.xml"), "-t", str(desc), "-o",
                          str(tmp_path / "o.json"))
    assert status == 1 and "[MPC330]" in output and "nowhere/missing.stl" in output, output  # was 0
