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


BOX_LINK = ('<link name="{name}"><inertial><mass value="{mass}"/><inertia ixx="1e-4" ixy="0" '
            'ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial><collision><geometry>{geometry}'
            '</geometry></collision></link>')


def _mesh_urdf(folder: Path, name: str, *, mass: str = "0.1", geometry: str = '<box size="0.05 '
               '0.05 0.05"/>', extra: str = "") -> None:
    (folder / name).write_text(f'<?xml version="1.0"?>\n<robot name="r">\n'
                               f'{BOX_LINK.format(name="base", mass=mass, geometry=geometry)}\n'
                               f'{extra}</robot>\n')


def test_a_scene_mesh_goes_through_the_robot_urdf_check(tmp_path: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    """A mesh object's URDF gets the structure check robot URDFs get before pybullet loads them
    (and compile's missing-mesh check): MPC704 at the object's `mesh` key, saying why."""
    from mpc.sim.world import scene

    _mesh_urdf(tmp_path, "good.urdf")
    _mesh_urdf(tmp_path, "heavy_negative.urdf", mass="-1")
    _mesh_urdf(tmp_path, "no_mesh.urdf", geometry='<mesh filename="gone/part.obj"/>')
    link = BOX_LINK.format(name="b", mass="0.1", geometry='<sphere radius="0.01"/>')
    two_parents = (f'{link}<joint name="j1" type="fixed"><parent link="base"/><child link="b"/>'
                   '</joint><joint name="j2" type="fixed"><parent link="base"/><child link="b"/>'
                   '</joint>\n')
    _mesh_urdf(tmp_path, "two_parents.urdf", extra=two_parents)
    monkeypatch.setattr(scene, "_data_path", lambda: tmp_path)
    scene._urdf_problems.cache_clear()
    file = tmp_path / "s.yaml"
    try:
        for name, why in [("heavy_negative.urdf", "mass"), ("no_mesh.urdf", "gone/part.obj"),
                          ("two_parents.urdf", "parent")]:
            file.write_text(f"objects:\n  - {{name: m, shape: mesh, mesh: {name}, mass: 0.1}}\n")
            with pytest.raises(scene.SceneError) as info:
                scene.load(file)
            (d,) = info.value.diagnostics
            assert (d.code.code, d.span.line, d.span.col) == ("MPC704", 2, 28), d  # at `mesh:`
            assert f"{name} is not a usable URDF" in d.message and why in d.message, d.message
            assert d.hint
        file.write_text("objects:\n  - {name: m, shape: mesh, mesh: good.urdf, mass: 0.1}\n")
        assert scene.load(file)["objects"][0]["mesh"] == str(tmp_path / "good.urdf")
    finally:
        scene._urdf_problems.cache_clear()


def test_the_check_refuses_no_pybullet_data_urdf_but_the_broken_one() -> None:
    """Of pybullet_data's URDFs (1,095) the check refuses only kuka_iiwa/model_for_sdf.urdf,
    whose meshes are missing (pybullet cannot load it either); the 29 with version="0.0",
    which lxml refuses and pybullet reads, are left to pybullet as load_model leaves them."""
    from mpc.sim.world.scene import SceneError, _data_path, mesh_path

    root = _data_path()
    refused = []
    urdfs = sorted(root.rglob("*.urdf"))
    for path in urdfs:
        try:
            mesh_path(str(path.relative_to(root)))
        except SceneError:
            refused.append(str(path.relative_to(root)))
    assert len(urdfs) > 1000
    assert refused == ["kuka_iiwa/model_for_sdf.urdf"]
