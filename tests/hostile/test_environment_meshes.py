"""Input surface: an ASM's environment meshes. `mpc validate` refuses a mesh outside
pybullet_data with the resolver `mpc run` uses, not only `mpc run`."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from mpc.cli import main


def _task(path: Path, mesh: str) -> Path:
    data = {"statemachine": {
        "name": "m",
        "environment": {"objects": [{"name": "thing", "shape": "mesh", "mesh": mesh, "size": [0.1],
                                     "mass": 0.1, "position": [0.2, 0.6, 0.0]}]},
        "states": [{"name": "approach", "type": "move", "movement": "free"},
                   {"name": "done", "type": "success"}],
        "transitions": [{"origin": "approach", "destination": "done", "events": ["success"]}]}}
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


@pytest.mark.parametrize("mesh", ["../../etc/passwd", "/etc/passwd", "objects/../../../x.urdf"])
def test_validate_refuses_a_mesh_outside_pybullet_data(mesh: str, tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(_task(tmp_path / "t.yaml", mesh))]) == 1
    out = capsys.readouterr().out
    assert "error[MPC704] object 'thing'" in out and "give a path inside pybullet_data" in out, out


def test_a_link_out_of_pybullet_data_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    from mpc.sim.world import scene

    data = tmp_path / "data"
    data.mkdir()
    (tmp_path / "outside.urdf").write_text("<robot name='x'/>", encoding="utf-8")
    (data / "in.urdf").symlink_to(tmp_path / "outside.urdf")
    monkeypatch.setattr(scene, "_data_path", lambda: data)
    assert main(["validate", str(_task(tmp_path / "t.yaml", "in.urdf"))]) == 1
    assert "error[MPC704]" in capsys.readouterr().out


def test_a_pybullet_data_mesh_validates(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(_task(tmp_path / "t.yaml", "duck"))]) == 0, capsys.readouterr()
