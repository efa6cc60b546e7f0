"""The URDF reader's cache (mpc.sim.robot.urdf._READ: a campaign reads the same robot every
trial): keyed by the file's name and content, so an edited file is read again and no caller's
change to what it got reaches the next reader."""

from __future__ import annotations

import re
from pathlib import Path

from mpc.resources import data_dir
from mpc.sim.robot.urdf import Urdf, mimic_joints

PANDA = data_dir("embodiments") / "models" / "panda.urdf"
UJI = data_dir("embodiments") / "models" / "uji.urdf"


def test_an_edited_urdf_is_read_again(tmp_path: Path) -> None:
    path = tmp_path / "m.urdf"
    text = PANDA.read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    assert Urdf(path).problems == []
    path.write_text(re.sub(r'<mass value="[^"]*"', '<mass value="-1"', text, count=1),
                    encoding="utf-8")
    assert any("mass '-1'" in p for p in Urdf(path).problems)
    path.write_text(text, encoding="utf-8")
    assert Urdf(path).problems == []


def test_the_same_bytes_under_another_name_say_that_name(tmp_path: Path) -> None:
    text = re.sub(r'<mass value="[^"]*"', '<mass value="-1"', PANDA.read_text(encoding="utf-8"),
                  count=1)
    for name in ("a.urdf", "b.urdf"):
        (tmp_path / name).write_text(text, encoding="utf-8")
        problems = Urdf(tmp_path / name).problems
        assert problems and all(p.startswith(f"{name}:") for p in problems), problems


def test_what_a_reader_gets_is_its_own() -> None:
    first = Urdf(UJI)
    assert first.mimics and first.joints and first.links
    first.problems.append("x")
    first.links.clear()
    first.joints.clear()
    mimics = mimic_joints(UJI)
    mimics[0]["ratio"] = 99.0
    again = Urdf(UJI)
    assert again.problems == [] and again.links and again.joints
    assert mimic_joints(UJI)[0]["ratio"] != 99.0
