"""Input surface: task environments a newcomer wrote that `mpc validate` accepted although the run
could not work: an approach from under the table (`approach` is the direction the hand moves, so
0 0 1 brings it up through the table: MPC206) and an object below the surface (MPC205). Errors
where the task describes its surface, warnings where the scene decides (no surface given)."""

from __future__ import annotations

from typing import Any

import pytest
import yaml

from mpc.check import validate_bytes


def _task(objects: list[dict[str, Any]], surface: bool = True) -> bytes:
    env: dict[str, Any] = {"objects": objects}
    if surface:
        env["surface"] = {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0}
    data = {"statemachine": {
        "name": "t", "environment": env,
        "states": [{"name": "a", "type": "move", "movement": "free", "hand_shape": "open"},
                   {"name": "g", "type": "grasp"}, {"name": "ok", "type": "success"},
                   {"name": "ko", "type": "failure"}],
        "transitions": [{"origin": "a", "destination": "g", "events": ["success"]},
                        {"origin": "a", "destination": "ko", "events": [{"timeout": {"duration": 5}}]},
                        {"origin": "g", "destination": "ok", "events": ["success", "grasp_stable"]},
                        {"origin": "g", "destination": "ko", "events": [{"timeout": {"duration": 5}}]}],
    }}
    return yaml.safe_dump(data, sort_keys=False).encode()


def _box(**extra: Any) -> dict[str, Any]:
    return {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.1], "mass": 0.15,
            "position": [0.2, 0.6, 0.05], **extra}


def _codes(raw: bytes) -> list[tuple[str, str, int]]:
    _, diags = validate_bytes(raw, "t.yaml")
    return [(d.code.code, d.level.value, d.span.line) for d in diags if d.code.code in ("MPC205", "MPC206")]


def test_an_approach_from_below_the_table_is_an_error_at_its_approach() -> None:
    (found,) = _codes(_task([_box(approach=[0, 0, 1])]))
    assert found[:2] == ("MPC206", "error") and found[2] > 0
    _, diags = validate_bytes(_task([_box(approach=[0, 0, 1])]), "t.yaml")
    (d,) = [d for d in diags if d.code.code == "MPC206"]
    assert "0 0 -1" in (d.hint or "") and "direction the hand moves" in (d.hint or "")


@pytest.mark.parametrize("approach", [[0, 0, -1], [0, 1, 0], [1, 0, 0.5], [0, -1, -1]])
def test_approaches_from_above_and_the_side_pass(approach: list[float]) -> None:
    assert _codes(_task([_box(approach=approach)])) == []


def test_an_object_below_the_surface_is_an_error_with_the_z_that_stands_it_on_it() -> None:
    raw = _task([_box(position=[0.2, 0.6, -0.5])])
    _, diags = validate_bytes(raw, "t.yaml")
    (d,) = [d for d in diags if d.code.code == "MPC205"]
    assert d.level.value == "error" and "550 mm below" in d.message and "z = 0.05" in (d.hint or "")


def test_within_the_runs_sink_tolerance_passes() -> None:
    assert _codes(_task([_box(position=[0.2, 0.6, 0.045])])) == []  # 5 mm in: the run accepts it
    lying = {"name": "c", "shape": "cylinder", "size": [0.03, 0.2], "mass": 0.1,
             "position": [0.2, 0.6, 0.03], "orientation": [90, 0, 0]}
    assert _codes(_task([lying])) == []  # a lying cylinder: its radius down, not half its height


def test_without_a_surface_in_the_task_they_are_warnings() -> None:
    raw = _task([_box(approach=[0, 0, 1]), {**_box(position=[0.3, 0.6, -0.5]), "name": "b"}],
                surface=False)
    assert sorted(c[:2] for c in _codes(raw)) == [("MPC205", "warning"), ("MPC206", "warning")]


def test_an_object_above_the_surface_approached_from_below_is_a_warning() -> None:
    """Not on the surface: what it stands on (an obstacle, another object) is the scene's."""
    assert [c[:2] for c in _codes(_task([_box(position=[0.2, 0.6, 0.4], approach=[0, 0, 1])]))] \
        == [("MPC206", "warning")]


def _mesh(z: float) -> dict[str, Any]:
    return {"name": "blob", "shape": "mesh", "mesh": "random_urdfs/003", "mass": 0.08,
            "position": [0.2, 0.6, z], "approach": [0, 0, -1]}


def test_a_mesh_sunk_in_the_table_is_an_error_at_its_position_with_the_z_that_rests_it() -> None:
    """random_urdfs/003 at z = 0.03 starts 17 mm inside the table: `mpc validate` used to accept
    it (a mesh's size is not in the task) and `mpc run` refused it (MPC705) with no position in
    the file. The check measures it as the run does, and its z is one the run accepts."""
    from mpc.check.environment import SINK_TOLERANCE, mesh_depth

    _, diags = validate_bytes(_task([_mesh(0.03)]), "t.yaml")
    (d,) = [d for d in diags if d.code.code == "MPC205"]
    assert d.level.value == "error" and "17 mm inside" in d.message and d.span.line > 0
    z = float((d.hint or "").split("z = ")[1].split()[0])
    assert abs(z - 0.0471) < 0.001
    assert _codes(_task([_mesh(z)])) == []
    surface = (0.2, 0.55, 1.0, 0.8, 0.0)
    depth = mesh_depth("random_urdfs/003", 1.0, (0.2, 0.6, z), (0.0, 0.0, 0.0), surface)
    assert depth is not None and depth <= SINK_TOLERANCE


def test_a_sunk_mesh_without_a_surface_in_the_task_is_a_warning() -> None:
    assert [c[:2] for c in _codes(_task([_mesh(0.03)], surface=False))] == [("MPC205", "warning")]
