"""`sensors.tactile.links` (pad -> the links it reads, in place of its rigid group) is checked
like every other key: a pad not in `pads` (MPC309), a link the model lacks (MPC332), a list too
long or of the wrong type (MPC307), each at its file:line:col with a hint."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from mpc.cli import main

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _models(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MPC_MODEL_PATH", str(ROOT / "embodiments" / "models"))


def _check(tmp_path: Path, capsys: pytest.CaptureFixture[str], links: str) -> tuple[int, str]:
    """`mpc embodiment check` of the shipped Panda's description under another name (its model
    found through MPC_MODEL_PATH), with `links` added to its tactile sensor."""
    text = (ROOT / "embodiments" / "panda.yaml").read_text(encoding="utf-8")
    data = yaml.safe_load(text)
    pads = data["sensors"]["tactile"]["pads"]
    old = f"tactile: {{pads: [{', '.join(pads)}]}}"
    assert old in text
    text = text.replace(old, f"tactile: {{pads: [{', '.join(pads)}], links: {links}}}")
    text = text.replace("name: panda\n", "name: mypanda\n").replace(
        "urdf: models/panda.urdf", "urdf: panda.urdf")
    path = tmp_path / "mypanda.yaml"
    path.write_text(text, encoding="utf-8")
    capsys.readouterr()
    rc = main(["embodiment", "check", str(path)])
    return rc, capsys.readouterr().out


def test_links_naming_the_pads_own_link_checks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc, out = _check(tmp_path, capsys, "{panda_leftfinger: [panda_leftfinger]}")
    assert rc == 0, out


def test_a_pad_not_in_pads(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc, out = _check(tmp_path, capsys, "{panda_leftfingr: [panda_leftfinger]}")
    assert rc != 0
    assert "error[MPC309]" in out and "sensors/tactile/links/panda_leftfingr" in out
    assert "did you mean 'panda_leftfinger'?" in out
    assert "mypanda.yaml:" in out  # file:line:col


def test_a_link_the_model_lacks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc, out = _check(tmp_path, capsys, "{panda_leftfinger: [panda_leftfinger, panda_lefthand]}")
    assert rc != 0
    assert "error[MPC332]" in out and "sensors/tactile/links/panda_leftfinger/1" in out
    assert "help:" in out


def test_hostile_links_are_bounded(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    many = ", ".join(f"l{k}" for k in range(65))
    rc, out = _check(tmp_path, capsys, f"{{panda_leftfinger: [{many}]}}")
    assert rc != 0 and "error[MPC307]" in out and "sensors/tactile/links/panda_leftfinger" in out
    rc, out = _check(tmp_path, capsys, "{panda_leftfinger: 7}")
    assert rc != 0 and "error[MPC307]" in out
    rc, out = _check(tmp_path, capsys, "{panda_leftfinger: []}")
    assert rc != 0 and "error[MPC307]" in out
