"""Input surface: bundles. `mpc run` re-verifies what a re-sealed bundle means, not only its hash."""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from mpc import bundle as bundles
from mpc import bundle_semantics
from mpc.cli import main
from mpc.diagnostics import DiagnosticError

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "bundles" / "grasp_and_lift.xml.melfa.json"

Edit = Callable[[dict[str, Any]], None]


def _golden() -> dict[str, Any]:
    return json.loads(GOLDEN.read_text(encoding="utf-8"))


def _resealed(edit: Edit) -> dict[str, Any]:
    data = copy.deepcopy(_golden())
    edit(data)
    data["integrity"] = bundles.integrity(data)
    return data


def _missing_target(b: dict[str, Any]) -> None:
    b["fsm"]["transitions"][0]["destination"] = "nowhere"


def _terminal_initial(b: dict[str, Any]) -> None:
    b["fsm"]["initial"] = "success_end"


def _no_detectors(b: dict[str, Any]) -> None:
    b["fsm"]["transitions"][1]["events"][0]["detectors"] = []


def _timeout_into_success(b: dict[str, Any]) -> None:
    tr = b["fsm"]["transitions"][0]
    tr["destination"] = "success_end"
    tr["events"] = [{"event": "timeout", "span": tr["span"], "combine": "all", "detectors": [
        {"implementation": "timer", "params": {"duration": -1}, "negate": False}]}]


def _param_out_of_range(b: dict[str, Any]) -> None:
    b["fsm"]["states"][0]["params"]["max_velocity"] = 50.0  # the ASM allows (0, 2] m/s


def _detector_param_out_of_range(b: dict[str, Any]) -> None:
    det = b["fsm"]["transitions"][2]["events"][1]["detectors"][0]
    assert det["implementation"] == "tactile_contact"
    det["params"]["min_pads"] = "two"


def _duplicate_state(b: dict[str, Any]) -> None:
    b["fsm"]["states"].append(copy.deepcopy(b["fsm"]["states"][1]))


def _no_events(b: dict[str, Any]) -> None:
    b["fsm"]["transitions"][0]["events"] = []


CASES = [
    (_missing_target, "MPC622", "fsm/transitions/0/destination"),
    (_terminal_initial, "MPC623", "fsm/initial"),
    (_no_detectors, "MPC625", "fsm/transitions/1/events/0/detectors"),
    (_timeout_into_success, "MPC626", "fsm/transitions/0/events/0/detectors/0/params/duration"),
    (_param_out_of_range, "MPC604", "fsm/states/0/params/max_velocity"),
    (_detector_param_out_of_range, "MPC604", "fsm/transitions/2/events/1/detectors/0/params/min_pads"),
    (_duplicate_state, "MPC621", "fsm/states/6/name"),
    (_no_events, "MPC624", "fsm/transitions/0/events"),
]


@pytest.mark.parametrize(("edit", "code", "where"), CASES, ids=[c[0].__name__ for c in CASES])
def test_a_resealed_bundle_is_refused_by_mpc_run(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                 edit: Edit, code: str, where: str) -> None:
    path = tmp_path / "resealed.json"
    path.write_text(bundles.dumps(_resealed(edit)), encoding="utf-8")
    assert main(["run", str(path), "--max-time", "1"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err
    # at the line:col of the path it names (it was the file as a whole)
    assert re.search(rf"resealed\.json:\d+:\d+: error\[{code}\]", err) and f" at {where}: " in err, err
    assert "recompile" in err


@pytest.mark.parametrize(("edit", "code", "where"), CASES, ids=[c[0].__name__ for c in CASES])
def test_the_library_raises_coded_diagnostics_for_in_memory_bundles(edit: Edit, code: str,
                                                                    where: str) -> None:
    from mpc.sim.execution.runner import run

    with pytest.raises(DiagnosticError) as info:
        run(_resealed(edit), max_time=1.0)
    assert info.value.diagnostics[0].code.code == code
    assert f" at {where}: " in info.value.diagnostics[0].message


def test_every_golden_bundle_passes_the_semantic_check() -> None:
    for path in sorted(GOLDEN.parent.glob("*.json")):
        data = json.loads(path.read_text(encoding="utf-8"))
        assert bundle_semantics.problems(data, path.name) == [], path


def test_all_graph_problems_are_reported_at_once() -> None:
    def both(b: dict[str, Any]) -> None:
        _missing_target(b)
        _duplicate_state(b)

    codes = [d.code.code for d in bundle_semantics.problems(_resealed(both))]
    assert codes == ["MPC621", "MPC622"]


def test_a_tampered_bundle_is_still_an_integrity_error(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    data = _golden()
    _missing_target(data)  # not re-sealed
    path = tmp_path / "tampered.json"
    path.write_text(bundles.dumps(data), encoding="utf-8")
    assert main(["run", str(path)]) == 2
    assert "integrity check failed" in capsys.readouterr().err


@pytest.mark.parametrize("field", ["target", "embodiment.name"])
def test_a_bundle_whose_target_is_not_its_embodiment_is_refused(field: str) -> None:
    """A re-sealed melfa bundle that says `target: uji` ran melfa and its trace said uji."""
    from mpc import bundle as bundles
    from mpc.asm import load
    from mpc.lower import compile_asm

    asm, _ = load(str(Path(__file__).resolve().parents[2] / "tasks" / "grasp_and_lift.xml"))
    data, _ = compile_asm(asm, "melfa")
    data = copy.deepcopy(data)
    if field == "target":
        data["target"] = "uji"
    else:
        data["embodiment"]["name"] = "uji"
    data["integrity"] = bundles.integrity(data)
    with pytest.raises(bundles.BundleError) as info:
        bundles.verify(data)
    assert {d.code.code for d in info.value.diagnostics} == {"MPC627"}


def test_a_resealed_bundles_problem_is_at_the_line_of_the_path_it_names() -> None:
    raw = bundles.dumps(_resealed(_missing_target)).encode("utf-8")
    with pytest.raises(DiagnosticError) as info:
        bundles.parse(raw, "b.json")
    d = info.value.diagnostics[0]
    line = raw.decode("utf-8").splitlines()[d.span.line - 1]
    assert d.code.code == "MPC622" and line.strip().startswith('"destination": "nowhere"'), (d, line)
    with pytest.raises(DiagnosticError) as info:  # a schema problem too
        bundles.parse(bundles.dumps(_resealed(lambda b: b.update(target=[]))).encode(), "b.json")
    assert info.value.diagnostics[0].span.line > 0
