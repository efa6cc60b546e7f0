"""Input surface: a user's object set (`mpc experiment grasp --objects FILE.yaml`). A file the
campaign cannot use is a diagnostic at its file:line:col with a code and a hint saying how to
fix it, before any trial starts, and an earlier campaign's outputs are left as they were."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest

from mpc.cli import main
from mpc.diagnostics import DiagnosticError
from mpc.experiment.grasp import OBJECTS, load_objects
from mpc.sim.world.scene import SceneError

BOX = "{name: box, shape: box, size: [0.05, 0.05, 0.1], mass: 0.15"
GENERIC = "see schemas/scene.schema.json"

# (file text, code, line, words the message or hint must hold)
BAD = {
    "millimetres": ("objects:\n  - {name: box, shape: box, size: [50, 50, 100], mass: 0.15}\n",
                    "MPC701", 2, "metres"),
    "centimetres": ("objects:\n  - {name: box, shape: box, size: [4, 4, 4], mass: 0.15}\n",
                    "MPC706", 2, "too wide"),
    "negative": ("objects:\n  - {name: box, shape: box, size: [0.05, -0.05, 0.1], mass: 0.1}\n",
                 "MPC701", 2, "metres"),
    "exponent_as_text": ("objects:\n  - {name: b, shape: sphere, size: [0.03], mass: 1e300}\n",
                         "MPC701", 2, "as text"),
    "inf_string": ("objects:\n  - {name: b, shape: sphere, size: [0.03], mass: \"inf\"}\n",
                   "MPC701", 2, "finite"),
    "nan": ("objects:\n  - {name: box, shape: box, size: [0.05, .nan, 0.1]}\n", "MPC012", 2,
            "finite"),
    "unknown_key": (f"objects:\n  - {BOX}, frction: 0.5}}\n", "MPC701", 2, "did you mean 'friction'"),
    "duplicate": (f"objects:\n  - {BOX}}}\n  - {BOX}}}\n", "MPC703", 3, "distinct names"),
    "missing_mesh": ("objects:\n  - {name: m, shape: mesh, mesh: objects/none.urdf}\n", "MPC704", 2,
                     "aliases"),
    "escaping_mesh": ("objects:\n  - {name: m, shape: mesh, mesh: ../../etc/passwd}\n", "MPC704", 2,
                      "inside pybullet_data"),
    "absolute_mesh": ("objects:\n  - {name: m, shape: mesh, mesh: /etc/passwd}\n", "MPC704", 2,
                      "inside pybullet_data"),
    "empty_set": ("# nothing to grasp\nobjects: []\n", "MPC701", 2, "objects:"),
    "yaml_bomb": ("a: &a [1, 2]\nb: [*a, *a]\nobjects: []\n", "MPC005", 2, "anchors"),
    "wide": ("objects:\n  - {name: crate, shape: box, size: [0.5, 0.5, 0.3], mass: 2}\n", "MPC706", 2,
             "too wide"),
    "heavy": ("objects:\n  - {name: lead, shape: box, size: [0.05, 0.05, 0.1], mass: 8}\n", "MPC706", 2,
              "hold by friction"),
    "tall": ("objects:\n  - {name: pole, shape: cylinder, size: [0.02, 0.9], mass: 0.2}\n", "MPC706",
             2, "cannot reach"),
    "shape_typo": ("objects:\n  - {name: b, shape: cylindre, size: [0.03, 0.1]}\n", "MPC701", 2,
                   "did you mean"),
    "cylinder_form": ("objects:\n  - {name: c, shape: cylinder, size: [0.03, 0.1, 0.2]}\n", "MPC701", 2,
                      "[radius, height]"),
    "a_list": (f"- {BOX}}}\n", "MPC701", 1, "objects:"),
    # user10's: cartpole.urdf's slider and pole move (prismatic, revolute): no rigid object
    # user10's 1 cm cube (and a 1.5 cm one): the pads come within 1 cm of each other 22 mm
    # above where they start on the table, over its top (every trial: "closed on nothing")
    "tiny": ("objects:\n  - {name: cube1cm, shape: box, size: [0.01, 0.01, 0.01], mass: 0.005}\n",
             "MPC706", 2, "closes on nothing"),
    "small": ("objects:\n  - {name: dice, shape: box, size: [0.015, 0.015, 0.015], mass: 0.005}\n",
              "MPC706", 2, "taller than 2.0 cm"),
    "articulated": ("objects:\n  - {name: box, shape: box, size: [0.05, 0.05, 0.1], mass: 0.15}\n"
                    "  - {name: cartpole, shape: mesh, mesh: cartpole.urdf}\n", "MPC706", 3,
                    "slider_to_cart (prismatic)"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_bad_object_set_is_a_diagnostic_with_a_position_and_a_hint(tmp_path: Path, case: str) -> None:
    text, code, line, says = BAD[case]
    path = tmp_path / "set.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DiagnosticError) as info:
        load_objects(path)
    first = info.value.diagnostics[0]
    assert first.code.code == code, info.value.diagnostics
    assert (first.span.file, first.span.line) == (str(path), line) and first.span.col > 0
    assert first.hint and GENERIC not in first.hint, first
    assert says in f"{first.message} {first.hint}", first


def test_the_shipped_objects_and_a_heavy_a_tiny_and_a_mesh_object_are_accepted(tmp_path: Path) -> None:
    lines = [f"  - {{name: {n}, " + ", ".join(f"{k}: {v}" for k, v in spec.items()) + "}"
             for n, spec in OBJECTS.items()]
    lines += ["  - {name: brick, shape: box, size: [0.06, 0.06, 0.10], mass: 1.5}",
              "  - {name: dice, shape: box, size: [0.02, 0.02, 0.02], mass: 0.005}",
              "  - {name: blob12, shape: mesh, mesh: random_urdfs/012, mass: 0.1}"]
    path = tmp_path / "set.yaml"
    path.write_text("objects:\n" + "\n".join(lines) + "\n", encoding="utf-8")
    assert set(load_objects(path)) == {*OBJECTS, "brick", "dice", "blob12"}


def test_the_weight_bound_is_the_hands_friction_limit(tmp_path: Path) -> None:
    # uji: 3 fingers x 20 N x pad friction 1.2 x friction 0.8 = 57.6 N, 5.87 kg
    for mass, refused in ((5.8, False), (5.9, True)):
        path = tmp_path / "set.yaml"
        path.write_text(f"objects:\n  - {{name: b, shape: box, size: [0.05, 0.05, 0.1], mass: {mass}}}\n",
                        encoding="utf-8")
        if refused:
            with pytest.raises(SceneError, match=r"57\.6 N"):
                load_objects(path)
        else:
            load_objects(path)


@pytest.mark.parametrize("case", ["centimetres", "unknown_key", "yaml_bomb", "escaping_mesh"])
def test_the_campaign_refuses_it_before_any_trial_and_keeps_the_old_outputs(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, case: str) -> None:
    monkeypatch.chdir(tmp_path)
    Path("set.yaml").write_text(BAD[case][0], encoding="utf-8")
    Path("camp").mkdir()
    Path("camp/summary.json").write_text('{"old": 1}\n', encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["experiment", "grasp", "--objects", "set.yaml", "--trials", "1",
                     "--sweep-trials", "0", "--backend", "inline", "--out", "camp"])
    assert code == 1, err.getvalue()
    assert f"set.yaml:{BAD[case][2]}:" in err.getvalue() and f"error[{BAD[case][1]}]" in err.getvalue()
    assert "Traceback" not in err.getvalue() + out.getvalue()
    assert sorted(p.name for p in Path("camp").iterdir()) == ["summary.json"]
    assert Path("camp/summary.json").read_text(encoding="utf-8") == '{"old": 1}\n'


def test_a_refused_set_creates_no_output_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("set.yaml").write_text(BAD["wide"][0], encoding="utf-8")
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        code = main(["experiment", "grasp", "--objects", "set.yaml", "--out", "new/camp"])
    assert code == 1 and not Path("new").exists()


def test_the_library_checks_the_set_as_the_cli_does(tmp_path: Path) -> None:
    """`run_grasp(object_file=...)` (the Python API) ran a set the CLI refuses (an object too
    wide for the hand, MPC706) trial after trial; the check now lives in the one loader both
    use (`grasp.load_objects`) and raises before OUT is touched or a trial starts."""
    from mpc.experiment.grasp import run_grasp

    path = tmp_path / "wide.yaml"
    path.write_text(BAD["centimetres"][0])
    for call in (lambda: load_objects(path),
                 lambda: run_grasp(tmp_path / "out", object_file=path, backend="inline",
                                   trial_fn=lambda t: pytest.fail("a trial was started"))):
        with pytest.raises(SceneError) as info:
            call()
        found = info.value.diagnostics
        assert {d.code.code for d in found} == {"MPC706"} and "too wide" in found[0].message
        assert {(d.span.file, d.span.line) for d in found} == {(str(path), 2)}
    assert not (tmp_path / "out").exists()


def test_a_mesh_too_wide_or_tall_is_told_to_take_a_smaller_scale(tmp_path: Path) -> None:
    """A mesh has no `size`: the hint for pybullet_data's duck at scale 3 (25.6 cm across) and
    the soccer ball at scale 1 (1 m) said "sizes are in metres (a 5 cm box is size 0.05)"; it
    names the scale now."""
    from mpc.experiment.grasp import load_objects
    from mpc.sim.world.scene import SceneError

    f = tmp_path / "o.yaml"
    f.write_text("objects:\n  - {name: big_duck, shape: mesh, mesh: duck, scale: 3}\n"
                 "  - {name: ball, shape: mesh, mesh: soccerball}\n")
    with pytest.raises(SceneError) as err:
        load_objects(str(f))
    found = [(d.span.line, d.message, d.hint) for d in err.value.diagnostics]
    assert [line for line, _, _ in found] == [2, 3, 3]
    assert all("a mesh is sized by its scale" in str(hint) and "size 0.05" not in str(hint)
               for _, _, hint in found)
    assert "(now 3)" in str(found[0][2]) and "at most 22.8 cm" in str(found[0][2])
    assert "too wide" in found[1][1] and "shorter" in str(found[2][2])
