"""Input surface: `mpc experiment` options, refused before any trial runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from mpc.cli import main


def test_a_huge_trial_count_is_a_usage_error_not_a_memory_error(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["experiment", "grasp", "--trials", "99999999999999999999", "--out", str(tmp_path)])
    assert code == 2
    assert "1<=x<=1000" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_an_address_without_the_ray_backend_is_refused(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["experiment", "grasp", "--address", "x", "--out", str(tmp_path)]) == 2
    assert "--address needs --backend ray" in capsys.readouterr().err


def test_an_empty_out_is_refused_not_replaced_by_the_default(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["experiment", "grasp", "--out", "", "--trials", "1", "--backend", "inline"]) == 2
    assert "error[MPC401] the output directory path is empty" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("seed", ["-3", "\u0661\u0662", "18446744073709551616", "1e3", ""])
def test_a_seed_that_is_no_ascii_whole_number_in_range_is_a_usage_error(
        seed: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["experiment", "grasp", "--seed", seed, "--out", str(tmp_path)]) == 2
    assert "is not a seed" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("seed", ["\u0661\u0662", "18446744073709551616"])
def test_run_refuses_other_scripts_digits_and_oversized_seeds(
        seed: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "tasks/grasp_and_lift.xml", "--target", "panda", "--seed", seed]) == 2
    assert "is not a seed" in capsys.readouterr().err
