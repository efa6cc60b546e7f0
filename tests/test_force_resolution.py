"""MPC515: a state's own force_threshold outside what the robot's wrist F/T resolves is a
compile warning at the parameter: under its resolution (sensors.wrist_ft.resolution, default
0.1 N) or 3 sigma of its noise (noise_force) the stop fires at once (user10's place at 0.01 N
stopped after 0 mm with the brick still held); over its most (max_force, default 100 N) it
never fires. A robot without a wrist F/T (melfa) is not warned: it feels the pads' load."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from support import compile_data

from mpc.lower.embodiment import list_embodiments, require
from mpc.lower.params import FT_MAX_FORCE, FT_RESOLUTION, ft_limits
from mpc.resources import data_dir


def _task(place: float | None = None, lift: float | None = None) -> dict:
    cube = {"name": "cube", "shape": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1,
            "position": [0.2, 0.6, 0.025], "approach": [0, 0, -1]}
    states = [{"name": "grasp", "type": "grasp", "object": "cube"},
              {"name": "lift", "type": "transport", "movement": "guarded", "object": "cube",
               "path": [{"position": [0.2, 0.6, 0.2]}]},
              {"name": "down", "type": "place", "object": "cube"},
              {"name": "done", "type": "success"}, {"name": "fail", "type": "failure"}]
    if lift is not None:
        states[1]["force_threshold"] = lift
    if place is not None:
        states[2]["force_threshold"] = place
    transitions = [{"origin": a, "destination": b, "events": ["success"]}
                   for a, b in (("grasp", "lift"), ("lift", "down"), ("down", "done"))]
    transitions += [{"origin": a, "destination": "fail", "events": [{"timeout": {"duration": 10}}]}
                    for a in ("grasp", "lift", "down")]
    return {"statemachine": {"name": "t", "environment": {"objects": [cube]},
                             "states": states, "transitions": transitions}}


def _warned(task: dict, target: str) -> list:
    _, diags = compile_data(task, target, "t.yaml")
    return [d for d in diags if d.code.code == "MPC515"]


def _with_wrist_ft() -> list[str]:
    return [name for name in list_embodiments() if ft_limits(require(name)) is not None]


@pytest.mark.parametrize("target", _with_wrist_ft())
def test_a_threshold_under_the_resolution_is_warned_at_its_line(target: str) -> None:
    (found,) = _warned(_task(place=0.01), target)
    assert found.code.severity.value == "warning"
    assert "0.01 N" in found.message and f"{FT_RESOLUTION:g} N" in found.message
    assert found.span.file == "t.yaml" and found.span.line > 1  # at force_threshold, not the state
    assert f"at least {FT_RESOLUTION:g} N" in (found.hint or "")
    assert _warned(_task(place=FT_RESOLUTION), target) == []  # the floor itself is resolved
    assert _warned(_task(), target) == []  # the controller's default is the robot's own


def test_a_threshold_over_the_sensors_most_is_warned() -> None:
    (found,) = _warned(_task(lift=500), "panda")
    assert "never fires" in found.message and f"{FT_MAX_FORCE:g} N" in found.message
    assert _warned(_task(lift=FT_MAX_FORCE), "panda") == []


def test_without_a_wrist_sensor_nothing_is_warned() -> None:
    without = [name for name in list_embodiments() if name not in _with_wrist_ft()]
    assert without  # the Melfa: the place feels the pads' load
    for name in without:
        assert _warned(_task(place=0.01, lift=500), name) == []


def test_the_descriptions_noise_and_resolution_set_the_floor(tmp_path: Path,
                                                            monkeypatch: pytest.MonkeyPatch) -> None:
    shipped = data_dir("embodiments")
    data = yaml.safe_load((shipped / "panda.yaml").read_text(encoding="utf-8"))
    data["name"] = "noisy_panda"
    data["sensors"]["wrist_ft"].update(noise_force=0.5, max_force=50.0)
    monkeypatch.setenv("MPC_MODEL_PATH", str(shipped))  # its models/panda.urdf
    path = tmp_path / "noisy_panda.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    assert ft_limits(require(str(path))) == (1.5, 50.0, "3 sigma of its 0.5 N noise")
    (found,) = _warned(_task(place=1.0), str(path))
    assert "1.5 N, 3 sigma of its 0.5 N noise" in found.message
    assert _warned(_task(place=2.0), str(path)) == []
    (over,) = _warned(_task(lift=60), str(path))
    assert "50 N" in over.message
    data["sensors"]["wrist_ft"].update(noise_force=0.0, resolution=0.02)
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    assert ft_limits(require(str(path)))[0] == 0.02
    assert _warned(_task(place=0.05), str(path)) == []
