"""Input surface: embodiment descriptions, checked completely by `mpc compile` (not at run time)."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from mpc.cli import main
from mpc.lower.embodiment import description, load_embodiment
from mpc.lower.factory import Factory
from mpc.resources import data_dir

ROOT = Path(__file__).resolve().parents[2]
FIG2 = str(ROOT / "tasks" / "grasp_and_lift.xml")

Edit = Callable[[dict[str, Any]], None]


def _user_copy(tmp_path: Path, base: str, edit: Edit, name: str | None = None) -> Path:
    data = description(base)
    data["name"] = name or f"my_{base}"
    edit(data)
    shutil.copytree(data_dir("embodiments") / "models", tmp_path / "models", dirs_exist_ok=True)
    path = tmp_path / f"{data['name']}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def _compile(target: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    out = tmp_path / "b.json"
    code = main(["compile", FIG2, "--target", str(target), "-o", str(out)])
    captured = capsys.readouterr()
    assert code != 0 or out.exists()
    return code, captured.out + captured.err


def _set(*path: Any, value: Any) -> Edit:
    def edit(data: dict[str, Any]) -> None:
        node = data
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return edit


def _pop(*path: Any) -> Edit:
    def edit(data: dict[str, Any]) -> None:
        node = data
        for key in path[:-1]:
            node = node[key]
        del node[path[-1]]
    return edit


CASES = [
    ("negative max_force", "uji", _set("hand", "max_force", value=-5.0), "MPC307",
     "hand/max_force"),
    ("home too short", "melfa", _set("arm", "home", value=[0.0, 0.1]), "MPC310", "arm/home"),
    ("velocity limits too long", "panda",
     lambda d: d["arm"]["max_joint_velocity"].append(1.0), "MPC310", "arm/max_joint_velocity"),
    ("hand shape too short", "melfa", _set("hand", "shapes", "open", value=[0.02]), "MPC310",
     "hand/shapes/open"),
    ("missing controller default", "melfa", _pop("controllers", "grasp", "defaults", "settle_time"),
     "MPC307", "controllers/grasp/defaults: 'settle_time' is a required property"),
    ("unknown hook", "melfa", _set("lowering_hook", value="nohook"), "MPC313", "lowering_hook"),
    ("negative detector parameter", "melfa",
     lambda d: d["events"]["grasp_stable"]["detectors"][0]["params"].update(min_force=-1.0),
     "MPC307", "events/grasp_stable/detectors/0/params/min_force"),
    ("negative default force", "uji", _set("controllers", "place", "defaults", "force_threshold",
                                            value=-4.0), "MPC307",
     "controllers/place/defaults/force_threshold"),
]


@pytest.mark.parametrize(("what", "base", "edit", "code", "where"), CASES, ids=[c[0] for c in CASES])
def test_a_bad_description_does_not_compile(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                            what: str, base: str, edit: Edit, code: str,
                                            where: str) -> None:
    target = _user_copy(tmp_path, base, edit)
    status, text = _compile(target, tmp_path, capsys)
    assert status == 1, text
    assert f"error[{code}]" in text and where in text, text
    assert f"{target}:" in text  # the description file, with the key's line
    assert "Traceback" not in text and "internal error" not in text


def test_the_unchanged_copy_compiles(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, text = _compile(_user_copy(tmp_path, "uji", lambda d: None), tmp_path, capsys)
    assert status == 0, text


def test_a_description_named_like_a_shipped_robot_with_other_content_is_refused(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = _user_copy(tmp_path, "melfa", _set("hand", "kind", value="three_finger"), name="uji")
    status, text = _compile(target, tmp_path, capsys)
    assert status == 1 and "error[MPC312]" in text and "embodiments/uji.yaml" in text, text


def test_a_faithful_copy_of_a_shipped_description_keeps_its_name(tmp_path: Path) -> None:
    target = _user_copy(tmp_path, "uji", lambda d: None, name="uji")
    embodiment, diags = load_embodiment(str(target))
    assert embodiment is not None and diags == []


def test_the_hook_is_chosen_by_key_not_by_name(tmp_path: Path) -> None:
    keyed, _ = load_embodiment(str(_user_copy(tmp_path, "uji", lambda d: None)))
    plain, _ = load_embodiment(str(_user_copy(tmp_path, "uji", _pop("lowering_hook"), "plain")))
    assert keyed is not None and plain is not None
    assert Factory(keyed).hook is not None and Factory(keyed).hook.__name__ == "mpc.lower.hooks.uji"
    assert Factory(plain).hook is None


def test_a_json_description_is_read_like_a_yaml_one(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """`x.json` was "no embodiment 'x.json'" although it existed (only .yaml paths were looked
    up): any existing path is a description (JSON is YAML), a missing one says so."""
    import json

    yaml_path = _user_copy(tmp_path, "panda", lambda d: None)
    data = yaml.safe_load(yaml_path.read_text())
    as_json = tmp_path / "my_panda.json"
    as_json.write_text(json.dumps(data, indent=1), encoding="utf-8")
    embodiment, diags = load_embodiment(str(as_json))
    assert diags == [] and embodiment is not None and embodiment.name == "my_panda"

    data["hand"]["max_force"] = -1  # a finding at its line in the JSON file, not MPC306
    as_json.write_text(json.dumps(data, indent=1), encoding="utf-8")
    assert main(["embodiment", "check", str(as_json), "--format", "json"]) == 1
    found = json.loads(capsys.readouterr().out)
    assert [(d["code"], d["file"], d["line"] is not None) for d in found] == \
        [("MPC307", str(as_json), True)]

    missing = tmp_path / "nowhere.json"
    embodiment, diags = load_embodiment(str(missing))
    assert embodiment is None and [d.code.code for d in diags] == ["MPC306"]
    assert "no such file" in diags[0].message and "JSON" in (diags[0].hint or "")


@pytest.mark.parametrize("joints", ["arm", "hand"])
def test_inverted_joint_limits_are_refused_by_check_and_compile(
        joints: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A URDF whose arm or finger limits are swapped (lower > upper, pybullet's "no limit":
    fingers without travel, an arm turning through itself) passed `mpc embodiment check` and
    compiled; it is MPC334 at the description's joint, naming the URDF line, with a hint that
    says to swap them."""
    import re

    path = _user_copy(tmp_path, "panda", lambda data: None)
    urdf = tmp_path / "models" / "panda.urdf"
    text, out, joint = urdf.read_text().splitlines(keepends=True), [], ""
    for line in text:
        named = re.search(r'<joint name="([^"]+)"', line)
        joint = named.group(1) if named else joint
        swap = ("finger" in joint) == (joints == "hand")
        out.append(re.sub(r'lower="([^"]*)" upper="([^"]*)"', r'lower="\2" upper="\1"', line)
                   if swap else line)
    urdf.write_text("".join(out))
    code = main(["embodiment", "check", str(path), "--format", "json"])
    import json

    printed = json.loads(capsys.readouterr().out)
    diags = printed["diagnostics"] if isinstance(printed, dict) else printed
    assert code == 1 and diags and {d["code"] for d in diags} == {"MPC334"}
    first = "panda_joint1" if joints == "arm" else "panda_finger_joint1"
    at = next(k for k, line in enumerate(text, 1) if f'<joint name="{first}"' in line)
    assert f"'{first}' has inverted limits in panda.urdf:{at}:" in diags[0]["message"]
    assert diags[0]["line"] and diags[0]["column"] and "swap them" in diags[0]["hint"]
    code, text_out = _compile(path, tmp_path, capsys)
    assert code == 1 and "MPC334" in text_out and "inverted limits" in text_out
