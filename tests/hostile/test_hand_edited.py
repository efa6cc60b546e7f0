"""Bundles and traces edited by hand (hostile8's harness, key by key): a value of another type
anywhere is a coded diagnostic at its line, never an internal error."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest

from mpc import bundle as bundles
from mpc.cli import main
from mpc.render.trace_check import shape_problems

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "bundles" / "grasp_and_lift.xml.melfa.json"
TRACE = {"format": "mpc-trace", "visited": ["a", "b"], "final_state": "b", "outcome": "success",
         "transitions": [{"origin": "a", "destination": "b", "events": ["success"], "time": 1.0}]}


@pytest.mark.parametrize(("path", "value"), [(("fsm", "initial"), ["a"]), (("fsm", "initial"), {}),
                                             (("fsm", "states", 0, "name"), ["a"]),
                                             (("fsm", "transitions", 0, "origin"), {"a": 1}),
                                             (("fsm", "transitions", 0, "destination"), [])])
def test_a_resealed_bundle_with_a_list_for_a_name_is_refused_not_a_type_error(
        path: tuple[Any, ...], value: Any, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = copy.deepcopy(json.loads(GOLDEN.read_text(encoding="utf-8")))
    target = data
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    data["integrity"] = bundles.integrity(data)
    file = tmp_path / "b.json"
    file.write_text(bundles.dumps(data), encoding="utf-8")
    assert main(["render", str(file), "-o", str(tmp_path / "x.dot")]) == 1
    err = capsys.readouterr().err
    assert "internal error" not in err and "error[MPC6" in err, err  # was "unhashable type: 'list'"


@pytest.mark.parametrize(("edit", "where"), [
    (lambda t: t["transitions"][0].update(events=-1), ("transitions", 0, "events")),
    (lambda t: t["transitions"][0].update(time="soon"), ("transitions", 0, "time")),
    (lambda t: t["transitions"][0].update(origin=None), ("transitions", 0, "origin")),
    (lambda t: t["transitions"].append(3), ("transitions", 1)),
    (lambda t: t["visited"].append({}), ("visited", 2)),
    (lambda t: t.update(final_state=[1]), ("final_state",)),
])
def test_a_trace_of_the_wrong_shape_is_named_at_its_key(edit: Any, where: tuple[Any, ...]) -> None:
    assert list(shape_problems(TRACE)) == []
    trace = copy.deepcopy(TRACE)
    edit(trace)
    assert [p for p, _ in shape_problems(trace)] == [where]


def test_render_refuses_a_trace_whose_events_are_a_number(tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    trace = copy.deepcopy(TRACE)
    trace["transitions"][0]["events"] = -1
    file = tmp_path / "t.json"
    file.write_text(json.dumps(trace, indent=2), encoding="utf-8")
    task = ROOT / "tasks" / "grasp_and_lift.xml"
    assert main(["render", str(task), "--trace", str(file), "-o", str(tmp_path / "x.dot")]) == 1
    err = capsys.readouterr().err
    assert "t.json:13:7: error[MPC902]" in err and "internal error" not in err, err
