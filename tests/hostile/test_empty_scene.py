"""An empty scene file (0 bytes, or only whitespace and comments) is bad input, never "no
scene": `mpc run B --scene empty.yaml` ran the default scene silently, as if --scene had not
been given. It is MPC701 at 1:1 with a hint, and `mpc run` exits as for its other bad scenes;
an empty `--objects` file of the grasp campaign is refused the same way."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from support import compiled

from mpc.cli import main


@pytest.fixture(scope="module")
def bundle(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("empty_scene") / "b.json"
    path.write_text(json.dumps(compiled("grasp_and_lift.xml", "panda")))
    return path


def _run(capsys: pytest.CaptureFixture[str], *args: object) -> tuple[int, list[dict[str, object]]]:
    capsys.readouterr()
    status = main([str(a) for a in args] + ["--format", "json"])
    out = capsys.readouterr().out
    data = json.loads(out) if out.strip() else {}
    return status, data.get("diagnostics", []) if isinstance(data, dict) else data


@pytest.mark.parametrize("text", ["", "\n\n", "# a scene, one day\n", "---\n# nothing\n"])
def test_run_refuses_an_empty_scene_file(text: str, bundle: Path, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    scene = tmp_path / "empty.yaml"
    scene.write_text(text)
    status, diags = _run(capsys, "run", bundle, "--scene", scene, "--max-time", "0.1")
    (d,) = diags
    assert (d["code"], d["file"], d["line"], d["column"]) == ("MPC701", str(scene), 1, 1)
    assert "empty" in str(d["message"]) and "docs/SCENES.md" in str(d["hint"])
    broken = tmp_path / "broken.yaml"  # another bad scene: the same exit
    broken.write_text("objects: [{name: box\n")
    assert status == _run(capsys, "run", bundle, "--scene", broken, "--max-time", "0.1")[0] != 0


def test_a_scene_that_holds_something_still_runs(bundle: Path, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    scene = tmp_path / "s.yaml"
    scene.write_text("# the surface only: the task's objects come from its bundle\n"
                     "surface: {height: 0.0}\n")
    capsys.readouterr()
    main(["run", str(bundle), "--scene", str(scene), "--max-time", "0.1", "--format", "json"])
    trace = json.loads(capsys.readouterr().out)
    assert (trace["scene"], trace["reason"]) == ("s.yaml", "max time (0.1 s) reached in state "
                                                 "'approach'")


def test_the_campaign_refuses_an_empty_object_set(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    from click.testing import CliRunner

    from mpc.cli import cli

    monkeypatch.setattr("mpc.experiment.grasp.run_campaign",
                        lambda *a, **k: pytest.fail("a trial was started"))
    objects = tmp_path / "objects.yaml"
    objects.write_text("# to do\n")
    result = CliRunner().invoke(cli, ["experiment", "grasp", "--objects", str(objects),
                                      "--out", str(tmp_path / "out")])
    assert result.exit_code == 1, result.output
    assert f"{objects}:1:1: error[MPC701]" in result.output and "empty" in result.output
    assert not (tmp_path / "out" / "results.jsonl").exists()


@pytest.mark.parametrize("text", ["# to do\n", "statemachine: {states: []}\n"])
def test_an_object_set_refusal_hints_at_object_sets_not_scenes(tmp_path: Path, text: str,
                                                               monkeypatch: pytest.MonkeyPatch
                                                               ) -> None:
    """An empty --objects file (MPC701) or a task given as one (MPC702): the help spoke of
    --scene only ("without --scene a run uses the task's own environment"), which a campaign
    does not take; it now says what leaving --objects out does."""
    from click.testing import CliRunner

    from mpc.cli import cli

    monkeypatch.setattr("mpc.experiment.grasp.run_campaign",
                        lambda *a, **k: pytest.fail("a trial was started"))
    objects = tmp_path / "objects.yaml"
    objects.write_text(text)
    result = CliRunner().invoke(cli, ["experiment", "grasp", "--objects", str(objects),
                                      "--out", str(tmp_path / "out")])
    assert result.exit_code == 1, result.output
    assert "--objects" in result.output and "shipped objects" in result.output, result.output
