"""Input surface: model paths in descriptions and bundles, and the rewritten-URDF cache."""

from __future__ import annotations

import copy
import hashlib
import json
import os
from pathlib import Path
from typing import Any

import pytest
import yaml

from mpc import bundle as bundles
from mpc.cli import main
from mpc.diagnostics import DiagnosticError
from mpc.lower.embodiment import description
from mpc.sim.world import models

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "bundles" / "grasp_and_lift.xml.panda.json"
FIG2 = str(ROOT / "tasks" / "grasp_and_lift.xml")
HOSTILE_MODELS = ["/etc/passwd", "../../x.urdf", "../models/../../../etc/hostname"]


@pytest.fixture(autouse=True)
def _private_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv(models.ENV, raising=False)


def _resealed_with_model(urdf: str) -> dict[str, Any]:
    data = copy.deepcopy(json.loads(GOLDEN.read_text(encoding="utf-8")))
    data["embodiment"]["description"]["model"]["urdf"] = urdf
    data["integrity"] = bundles.integrity(data)
    return data


@pytest.mark.parametrize("urdf", HOSTILE_MODELS)
def test_a_bundle_naming_a_model_outside_the_roots_is_refused(urdf: str, tmp_path: Path,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "b.json"
    path.write_text(bundles.dumps(_resealed_with_model(urdf)), encoding="utf-8")
    assert main(["run", str(path), "--max-time", "0.5"]) == 2
    err = capsys.readouterr().err
    assert "error[MPC840]" in err and "outside the embodiment's folder" in err, err
    assert "Traceback" not in err and "internal error" not in err


@pytest.mark.parametrize("urdf", HOSTILE_MODELS)
def test_a_description_naming_a_model_outside_the_roots_does_not_compile(
        urdf: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = description("panda")
    data["name"] = "my_panda"
    data["model"]["urdf"] = urdf
    target = tmp_path / "my_panda.yaml"
    target.write_text(yaml.safe_dump(data), encoding="utf-8")
    assert main(["compile", FIG2, "--target", str(target), "-o", str(tmp_path / "b.json")]) == 1
    out = capsys.readouterr()
    assert "error[MPC314]" in out.out + out.err, out
    assert not (tmp_path / "b.json").exists()


def test_mpc_model_path_allows_a_directory_the_user_names(tmp_path: Path,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    extra = tmp_path / "extra"
    extra.mkdir()
    (extra / "arm.urdf").write_text("<robot name='x'/>", encoding="utf-8")
    with pytest.raises(DiagnosticError) as info:
        models.resolve(str(extra / "arm.urdf"), ROOT / "embodiments")
    assert info.value.diagnostics[0].code.code == "MPC840"
    monkeypatch.setenv(models.ENV, os.pathsep.join(["", str(extra)]))
    assert models.resolve(str(extra / "arm.urdf"), ROOT / "embodiments") == extra / "arm.urdf"
    assert models.resolve("arm.urdf", ROOT / "embodiments") == extra / "arm.urdf"


def test_a_symlink_out_of_the_roots_is_refused(tmp_path: Path) -> None:
    base = tmp_path / "desc"
    base.mkdir()
    (base / "arm.urdf").symlink_to("/etc/passwd")
    with pytest.raises(DiagnosticError) as info:
        models.resolve("arm.urdf", base)
    assert info.value.diagnostics[0].code.code == "MPC840"


_MESH_LINK = ('<robot name="m">\n<link name="a"><visual><geometry>\n'
              '  <mesh filename="{}"/></geometry></visual></link>\n</robot>\n')


@pytest.mark.parametrize("mesh", ["../../outside.stl", "{tmp}/outside.stl", "link.stl"])
def test_a_mesh_outside_the_roots_is_refused_at_its_urdf_line(mesh: str, tmp_path: Path) -> None:
    """A URDF's mesh is a file pybullet opens: the same roots as the model (a symlink beside
    the URDF to a file elsewhere included), MPC840 at the mesh's line and column."""
    base = tmp_path / "a" / "desc"
    base.mkdir(parents=True)
    (tmp_path / "outside.stl").write_text("solid x\nendsolid x\n", encoding="utf-8")
    (base / "link.stl").symlink_to(tmp_path / "outside.stl")
    (base / "m.urdf").write_text(_MESH_LINK.format(mesh.format(tmp=tmp_path)), encoding="utf-8")
    with pytest.raises(DiagnosticError) as info:
        models.loadable("m.urdf", base)
    (diag,) = info.value.diagnostics
    assert diag.code.code == "MPC840" and "mesh" in diag.message and "outside.stl" in diag.message
    assert (Path(diag.span.file).name, diag.span.line, diag.span.col) == ("m.urdf", 3, 19)  # the value
    assert "MPC_MODEL_PATH" in diag.hint


def test_every_mesh_of_a_rewritten_urdf_is_absolute(tmp_path: Path) -> None:
    """A URDF naming one mesh package:// is rewritten into the cache: its relative meshes and
    package:// folders beside it are made absolute there (they pointed into the cache)."""
    base = tmp_path / "desc"
    (base / "pkg" / "meshes").mkdir(parents=True)
    for name in ("rel.stl", "pkg/meshes/own.stl"):
        (base / name).write_text("solid x\nendsolid x\n", encoding="utf-8")
    meshes = ["package://kuka_iiwa/meshes/link_0.stl", "rel.stl", "package://pkg/meshes/own.stl",
              "missing.stl"]
    (base / "m.urdf").write_text('<robot name="m">' + "".join(
        f'<link name="l{i}"><visual><geometry><mesh filename=\'{m}\'/></geometry></visual></link>'
        for i, m in enumerate(meshes)) + "</robot>", encoding="utf-8")
    text = Path(models.loadable("m.urdf", base)).read_text(encoding="utf-8")
    data = models.pybullet_root()
    for expected in (data / "kuka_iiwa/meshes/link_0.stl", base.resolve() / "rel.stl",
                     base.resolve() / "pkg/meshes/own.stl"):
        assert f"filename='{expected.as_posix()}'" in text
    assert "filename='missing.stl'" in text  # left as written: pybullet's message names it


def test_the_cache_is_private_and_named_by_content(tmp_path: Path) -> None:
    path = models.cached("<robot/>", "panda")
    directory = tmp_path / "cache" / "mpc"
    assert path.parent == directory
    assert directory.stat().st_mode & 0o777 == 0o700
    assert path.name == f"panda-{hashlib.sha256(b'<robot/>').hexdigest()}.urdf"


def test_a_planted_cache_file_with_the_wrong_content_is_not_used(tmp_path: Path) -> None:
    text = "<robot name='real'/>"
    expected = models.cached(text, "panda")
    expected.write_text("<robot name='planted'/>", encoding="utf-8")  # same name, other content
    again = models.cached(text, "panda")
    assert again == expected and again.read_text(encoding="utf-8") == text


def test_a_planted_symlink_in_the_cache_is_replaced(tmp_path: Path) -> None:
    text = "<robot name='real'/>"
    out = models.cached(text, "panda")
    out.unlink()
    (tmp_path / "evil.urdf").write_text(text, encoding="utf-8")  # even with the right content
    out.symlink_to(tmp_path / "evil.urdf")
    assert not models.cached(text, "panda").is_symlink()


def test_a_cache_directory_others_can_write_is_refused(tmp_path: Path) -> None:
    directory = tmp_path / "cache" / "mpc"
    directory.mkdir(parents=True)
    directory.chmod(0o777)
    with pytest.raises(DiagnosticError) as info:
        models.cached("<robot/>", "panda")
    assert info.value.diagnostics[0].code.code == "MPC842"
    assert "can be written by others" in info.value.diagnostics[0].message


def test_the_shipped_panda_loads_through_the_private_cache(tmp_path: Path) -> None:
    loadable = models.loadable("models/panda.urdf", ROOT / "embodiments")
    assert Path(loadable).parent == tmp_path / "cache" / "mpc"
    # every mesh absolute (the URDF's comment still says package://franka_panda)
    assert 'filename="package://' not in Path(loadable).read_text(encoding="utf-8")


def test_a_cache_that_cannot_be_created_is_a_diagnostic(tmp_path: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    blocker = tmp_path / "blocker"
    blocker.write_text("a file, not a directory", encoding="utf-8")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker / "sub"))
    with pytest.raises(DiagnosticError) as info:
        models.cache_dir()
    assert info.value.diagnostics[0].code.code == "MPC842"
    assert "cannot create the model cache" in info.value.diagnostics[0].message


def _user_robot(folder: Path) -> Path:
    """panda's description and model copied into a user's folder, renamed."""
    folder.mkdir()
    text = (ROOT / "embodiments" / "panda.yaml").read_text(encoding="utf-8")
    text = text.replace("name: panda", "name: mybot", 1)
    text = text.replace("urdf: models/panda.urdf", "urdf: panda.urdf")
    (folder / "mybot.yaml").write_text(text, encoding="utf-8")
    (folder / "panda.urdf").write_bytes((ROOT / "embodiments" / "models" / "panda.urdf").read_bytes())
    return folder / "mybot.yaml"


def test_a_user_robots_bundle_runs_from_anywhere_while_its_description_is_unchanged(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    desc = _user_robot(tmp_path / "robots")
    out = tmp_path / "b.json"
    assert main(["compile", FIG2, "-t", str(desc), "-o", str(out)]) == 0
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert main(["run", str(out), "--max-time", "0.5"]) == 1  # loads and runs (max time: a failed run)
    desc.write_text(desc.read_text(encoding="utf-8") + "# edited\n", encoding="utf-8")
    assert main(["run", str(out), "--max-time", "0.5"]) == 2  # the folder no longer holds it


def test_a_resealed_model_root_without_the_description_is_refused(tmp_path: Path) -> None:
    desc = _user_robot(tmp_path / "robots")
    out = tmp_path / "b.json"
    assert main(["compile", FIG2, "-t", str(desc), "-o", str(out)]) == 0
    data = json.loads(out.read_text(encoding="utf-8"))
    planted = tmp_path / "planted"
    planted.mkdir()
    (planted / "panda.urdf").write_bytes((tmp_path / "robots" / "panda.urdf").read_bytes())
    model = data["embodiment"]["description"]["model"]
    model["urdf"], model["root"] = str(planted / "panda.urdf"), str(planted)
    data["integrity"] = bundles.integrity(data)
    out.write_text(json.dumps(data), encoding="utf-8")
    assert main(["run", str(out), "--max-time", "0.5"]) == 2
