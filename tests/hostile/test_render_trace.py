"""Input surface: `mpc render --trace`. A trace is drawn only over the bundle (or ASM) it ran."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mpc.cli import main

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "bundles"
MELFA = str(GOLDEN / "grasp_and_lift.xml.melfa.json")
PANDA = str(GOLDEN / "grasp_and_lift.xml.panda.json")
FIG2 = str(ROOT / "tasks" / "grasp_and_lift.xml")


@pytest.fixture(scope="module")
def melfa_trace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("trace") / "run.json"
    assert main(["run", MELFA, "--max-time", "1", "--trace", str(path)]) == 1  # max time
    return path


def _render(data: str, trace: Path, out: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(["render", data, "--trace", str(trace), "-o", str(out)])
    captured = capsys.readouterr()
    return code, captured.out + captured.err


def test_the_trace_draws_over_its_own_bundle_and_task(melfa_trace: Path, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    assert _render(MELFA, melfa_trace, tmp_path / "a.dot", capsys)[0] == 0
    assert _render(FIG2, melfa_trace, tmp_path / "b.dot", capsys)[0] == 0


def test_a_trace_of_another_bundle_is_refused(melfa_trace: Path, tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    code, text = _render(PANDA, melfa_trace, tmp_path / "c.dot", capsys)
    assert code == 1 and "[MPC903]" in text and "the trace is of the bundle" in text, text
    assert not (tmp_path / "c.dot").exists()


def test_a_trace_naming_states_the_bundle_lacks_is_refused(melfa_trace: Path, tmp_path: Path,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    trace = json.loads(melfa_trace.read_text(encoding="utf-8"))
    trace["visited"].append("teleport")
    forged = tmp_path / "forged.json"
    forged.write_text(json.dumps(trace), encoding="utf-8")
    code, text = _render(MELFA, forged, tmp_path / "d.dot", capsys)
    assert code == 1 and "[MPC904]" in text and "'teleport'" in text, text


def test_over_an_asm_only_state_names_are_checked(melfa_trace: Path, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    trace = json.loads(melfa_trace.read_text(encoding="utf-8"))
    trace["bundle_sha256"] = "0" * 64  # an ASM has no hash to compare: not a reason to refuse
    other = tmp_path / "other.json"
    other.write_text(json.dumps(trace), encoding="utf-8")
    assert _render(FIG2, other, tmp_path / "e.dot", capsys)[0] == 0
    trace["transitions"].append({"origin": "approach", "destination": "teleport",
                                 "events": ["success"], "time": 0.5})
    other.write_text(json.dumps(trace), encoding="utf-8")
    code, text = _render(FIG2, other, tmp_path / "f.dot", capsys)
    assert code == 1 and "[MPC904]" in text and "'teleport', which the ASM lacks" in text, text
    assert "Traceback" not in text and "internal error" not in text
