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
    assert "package://franka_panda" not in Path(loadable).read_text(encoding="utf-8")


def test_a_cache_that_cannot_be_created_is_a_diagnostic(tmp_path: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    blocker = tmp_path / "blocker"
    blocker.write_text("a file, not a directory", encoding="utf-8")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker / "sub"))
    with pytest.raises(DiagnosticError) as info:
        models.cache_dir()
    assert info.value.diagnostics[0].code.code == "MPC842"
    assert "cannot create the model cache" in info.value.diagnostics[0].message
