"""Sec. 5 experiments in miniature: one real grasp trial per controller, a tiny campaign."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from mpc.diagnostics import DiagnosticError
from mpc.experiment.campaign import key_of, trial_seed
from mpc.experiment.grasp import (
    CONTROLLERS,
    READINGS,
    STANDOFF,
    error_bounds,
    grasp_trial,
    load_objects,
    perturbation,
    pregrasp,
    run_grasp,
    trials,
)
from mpc.experiment.report import report


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_one_nominal_grasp_trial_lifts_the_box(controller: str) -> None:
    trial = {"experiment": "grasp", "condition": f"{controller}-nominal", "object": "box",
             "index": 0, "controller": controller, "seed": trial_seed(0, "t")}
    result = grasp_trial(trial)
    assert result["success"], result
    assert result["grasp"] == "success" and result["lift"] == "success"
    assert result["dz"] >= 0.05 and result["error_position"] == [0.0, 0.0, 0.0]
    assert grasp_trial(trial) == result                       # seeded: the same trial again


def test_perturbation_is_bounded_and_tilts_the_top_grasp() -> None:
    rng = np.random.default_rng(1)
    for _ in range(50):
        d_pos, d_rpy = perturbation(rng, True)
        assert np.all(np.abs(d_pos) <= 0.05) and np.all(np.abs(d_rpy) <= 15.0)
    pos, quat = pregrasp(np.array([0.2, 0.6, 0.05]), 0.10, np.zeros(3), np.array([0, 0, 0.0]))
    assert pos == pytest.approx([0.2, 0.6, 0.10 + STANDOFF]) and quat == pytest.approx([1, 0, 0, 0])
    assert perturbation(rng, False)[0].tolist() == [0.0, 0.0, 0.0]


def test_a_tiny_grasp_campaign_writes_summary_and_plots(tmp_path: Path) -> None:
    def fake(trial: dict) -> dict:  # the campaign wiring only (inline: no pickling needed)
        return {"success": trial["controller"] == "robust" or trial["index"] == 0}

    summary = run_grasp(tmp_path, trials_per_condition=2, objects=["box", "duck"],
                        backend="inline", trial_fn=fake, sweep_trials=1)
    assert summary["naive"] == {"nominal": 0.5, "perturbed": 0.5, "perturbed_half": 0.5}
    assert summary["robust"] == {"nominal": 1.0, "perturbed": 1.0, "perturbed_half": 1.0}
    assert summary["per_object"]["duck"]["naive"]["nominal"] == {"success": 1, "trials": 2}
    assert summary["paper"]["robust+error"] == 0.59
    sweep = {r["magnitude_cm"]: r for r in summary["sweep"]["naive"]}
    assert sorted(sweep) == [0.0, 1.0, 2.0, 2.5, 3.0, 4.0, 5.0]   # the readings are its points
    assert sweep[2.5]["trials"] == 4 and sweep[3.0] == {
        "magnitude_cm": 3.0, "angle_deg": 9.0, "success": 2, "trials": 2, "rate": 1.0}
    assert summary["trials"] == 2 * 2 * 3 * 2 + 2 * 2 * 4 * 1
    assert json.loads((tmp_path / "summary.json").read_text()) == summary
    for name in ("nominal", "perturbed", "perturbed_half", "sweep"):
        assert (tmp_path / f"grasp_{name}.png").read_bytes()[:4] == b"\x89PNG"
    text = report("grasp", summary)
    assert "| naive + error (±2.5 cm, ±7.5°) | 2 | 2 | 50% | - |" in text
    assert "| naive | 2/4 | 2/2 | 2/2 | 2/4 | 2/2 | 2/2 | 2/4 |" in text


def test_grasp_keys_name_every_condition_dimension(tmp_path: Path) -> None:
    bbox = trials(1, ["box"], sweep_trials=1)
    camera = trials(1, ["box"], sweep_trials=1, estimate="camera")
    keys = {key_of(t) for t in bbox} | {key_of(t) for t in camera}
    assert len(keys) == len(bbox) + len(camera)
    assert "grasp/robust-perturbed/box/0" in keys                  # as before: same seeds
    assert {"grasp/naive-perturbed_half-camera/box/0", "grasp/robust-sweep3cm/box/0"} <= keys
    calls: list[str] = []

    def fake(trial: dict) -> dict:
        calls.append(trial["estimate"])
        return {"success": trial["estimate"] == "camera"}

    kwargs = {"trials_per_condition": 1, "objects": ["box"], "backend": "inline",
              "trial_fn": fake, "sweep_trials": 0}
    assert run_grasp(tmp_path, **kwargs)["robust"]["nominal"] == 0.0
    camera_summary = run_grasp(tmp_path, estimate="camera", **kwargs)   # the same OUT
    assert camera_summary["robust"]["nominal"] == 1.0 and camera_summary["trials"] == 6
    assert calls == ["bbox"] * 6 + ["camera"] * 6


def test_the_half_reading_and_the_sweep_bound_the_error() -> None:
    rng = np.random.default_rng(2)
    for _ in range(50):
        d_pos, d_rpy = perturbation(rng, READINGS["perturbed_half"])
        assert np.all(np.abs(d_pos) <= 0.025) and np.all(np.abs(d_rpy) <= 7.5)
    sweep = next(t for t in trials(1, ["box"], sweep_trials=1) if t.get("magnitude_cm") == 2.0)
    assert error_bounds(sweep) == (0.02, 6.0)


@pytest.mark.parametrize(("text", "message"), [
    ("objects:\n  - {name: x, shape: pyramid, size: [0.05]}\n", "objects/0/shape"),
    ("surface: {height: 0.0}\n", "holds no objects"),
    ("objects:\n  - {name: m, shape: mesh, mesh: nothing/here.urdf}\n", "MPC704"),
])
def test_a_bad_object_set_is_a_diagnostic_before_any_trial(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, text: str, message: str) -> None:
    from click.testing import CliRunner

    from mpc.cli import cli

    monkeypatch.setattr("mpc.experiment.grasp.run_campaign",
                        lambda *a, **k: pytest.fail("a trial was started"))
    (tmp_path / "objects.yaml").write_text(text)
    result = CliRunner().invoke(cli, ["experiment", "grasp", "--objects",
                                      str(tmp_path / "objects.yaml"), "--out",
                                      str(tmp_path / "out")])
    assert result.exit_code == 1 and message in result.output, result.output
    assert "error[MPC70" in result.output
    assert not (tmp_path / "out" / "results.jsonl").exists()


def test_a_user_object_set_travels_in_the_trials(tmp_path: Path) -> None:
    (tmp_path / "objects.yaml").write_text(
        "objects:\n  - {name: can, shape: cylinder, size: [0.03, 0.1], mass: 0.2,"
        " position: [9, 9, 9]}\n  - {name: ball, shape: sphere, size: [0.03]}\n")
    specs = load_objects(tmp_path / "objects.yaml")
    assert specs == {"can": {"shape": "cylinder", "size": [0.03, 0.1], "mass": 0.2},
                     "ball": {"shape": "sphere", "size": [0.03]}}
    todo = trials(1, specs=specs, sweep_trials=0)
    assert {t["object"] for t in todo} == {"can", "ball"} and todo[0]["spec"] == specs["can"]
    with pytest.raises(ValueError, match="unknown object"):
        trials(1, ["box"], specs=specs)

    def fake(trial: dict) -> dict:
        return {"success": trial["spec"]["shape"] == "sphere"}

    out = tmp_path / "out"
    summary = run_grasp(out, trials_per_condition=1, object_file=tmp_path / "objects.yaml",
                        backend="inline", trial_fn=fake, sweep_trials=0)
    assert summary["robust"]["nominal"] == 0.5 and set(summary["per_object"]) == {"can", "ball"}
    (tmp_path / "objects.yaml").write_text("objects:\n  - {name: can, shape: sphere, size: [0.03]}\n")
    with pytest.raises(DiagnosticError) as excinfo:          # another set, the same OUT
        run_grasp(out, trials_per_condition=1, object_file=tmp_path / "objects.yaml",
                  backend="inline", trial_fn=fake, sweep_trials=0)
    assert excinfo.value.diagnostics[0].code.code == "MPC951"


def test_the_camera_estimate_is_within_a_centimetre_of_the_box() -> None:
    from mpc.experiment.grasp import bbox_estimate, camera_estimate, place_object, settle
    from mpc.sim.world.world import World

    rng = np.random.default_rng(4)
    for name in ("box", "duck"):
        spec = place_object(name, rng)
        with World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0]}}) as world:
            body = world.add_body(spec)
            settle(world, body)
            (centre, top, _), (truth, true_top, _) = (camera_estimate(world, rng),
                                                      bbox_estimate(world, body))
        assert np.linalg.norm(centre[:2] - truth[:2]) < 0.01, name
        assert abs(top - true_top) < 0.01 and abs(centre[2] - truth[2]) < 0.02, name


def test_a_camera_grasp_trial_is_seeded() -> None:
    trial = {"experiment": "grasp", "condition": "robust-nominal-camera", "object": "box",
             "index": 0, "controller": "robust", "reading": "nominal", "estimate": "camera",
             "seed": trial_seed(0, "c")}
    result = grasp_trial(trial)
    assert result["estimate_error"] < 0.01 and result["success"], result
    assert grasp_trial(trial) == result


# -- Sec. 5.2: emptying a box ---------------------------------------------------------------
def test_empty_box_attempts_compile_for_uji_and_vision_sees_every_object() -> None:
    from mpc.experiment import box_rig as br
    from mpc.experiment.box_strategies import Vision

    pick = br.compile_data(br.pick_asm([0.2, 0.5, 0.35], 0.2, 0.6, br.DROP, yaw=30.0))
    assert [s["implementation"] for s in pick["fsm"]["states"]][:7] == [
        "transport", "transport", "robust_grasp", "transport", "transport", "place", "release"]
    touch = br.compile_data(br.touch_asm(0.2, 0.6))
    assert touch["fsm"]["states"][0]["implementation"] == "place"
    slide = br.compile_data(br.slide_asm([0.2, 0.5, 0.35], 0.0, 0.6, 0.03, (0.06, 0.6)))
    assert [s["implementation"] for s in slide["fsm"]["states"]][:3] == [
        "transport", "transport", "slide"]
    rig = br.Rig(np.random.default_rng(1), 1)
    try:
        assert sorted(rig.remaining()) == sorted(br.CONTENTS)
        clusters = Vision(np.random.default_rng(1)).clusters(rig)
        assert 3 <= len(clusters) <= 5             # touching objects may merge into one
        centroids = np.array([c.centroid[:2] for c in clusters])
        truth = np.array([rig.world.object_pose(n)[0][:2] for n in rig.world.objects])
        nearest = np.linalg.norm(centroids[:, None] - truth[None], axis=-1).min(axis=1)
        assert nearest.max() < 0.04                  # no cluster from the walls
        # the probe's fist: its lowest part, the curled fingers' backs, 3.7 cm behind the tool
        # point (uji's work point for the closed hand, measured in tests/sim/test_bhand.py)
        assert rig.tip_below_tool == pytest.approx(-0.037, abs=0.004)
    finally:
        rig.world.close()


def _hand_extent(rig: Any, q: np.ndarray) -> np.ndarray:
    """The hand's half extent (m) in tool x, y with the fingers set to `q` (the model's links)."""
    c, robot = rig.world.client, rig.robot
    for j, x in zip(robot.hand.joints, q, strict=True):
        c.resetJointState(robot.id, int(j), float(x))
    robot.invalidate()
    tool = robot.tool_pose()[0]
    half = np.zeros(2)
    for k in rig.hand_links:
        lo, hi = c.getAABB(robot.id, k)
        half = np.maximum(half, np.abs([lo[0] - tool[0], lo[1] - tool[1]]))
        half = np.maximum(half, np.abs([hi[0] - tool[0], hi[1] - tool[1]]))
    return half


def test_the_box_rig_is_sized_from_the_bh8_282_model() -> None:
    """The rig's reach (where a top grasp clears the walls) is the hand's measured half extent
    plus the margin at every opening it uses, not more than a centimetre beyond; the probe's
    fist clears them from PROBE_REACH; the probe grid tiles the box with fist footprints."""
    from mpc.experiment import box_rig as br
    from mpc.experiment.box_strategies import serpentine

    rig = br.Rig(np.random.default_rng(0), 0, contents=[])
    try:
        hand = rig.robot.hand
        for size in (br.PREGRASP_MIN, 0.12, br.PREGRASP_MAX):
            half = _hand_extent(rig, hand.preshape_targets("cylindrical_preshape", size))
            need = half + br.MARGIN
            assert np.all(need <= np.array(br.hand_reach(size)) + 1e-3), (size, need)
            assert np.all(np.array(br.hand_reach(size)) - need < 0.01), (size, need)
        fist = _hand_extent(rig, hand.shape_targets(br.PROBE_SHAPE)) + br.MARGIN
        assert np.all(fist <= np.array(br.PROBE_REACH) + 1e-3)
        # the feel thresholds come from the embodiment and the model: half the robust grasp's
        # contact_force; the pinch grasp's closed pads (9-10 mm off the axis) + the transport's
        # 5 mm tolerance, short of a pad on the smallest object (FELT_HALF off the axis)
        ctl = rig.desc["controllers"]
        assert rig.feel_force == 0.5 * ctl["robust_grasp"]["defaults"]["contact_force"]
        tolerance = ctl["transport"]["defaults"]["position_tolerance"]
        assert 0.008 < rig.pad_at_axis - tolerance < 0.011 and rig.pad_at_axis < br.FELT_HALF
    finally:
        rig.world.close()
    (x0, y0), (x1, y1) = br.INNER
    pts = np.array(serpentine())
    assert pts[:, 0].min() >= x0 + br.PROBE_REACH[0] - 1e-9
    assert pts[:, 0].max() <= x1 - br.PROBE_REACH[0] + 1e-9
    assert pts[:, 1].min() >= y0 + br.PROBE_REACH[1] - 1e-9
    assert pts[:, 1].max() <= y1 - br.PROBE_REACH[1] + 1e-9
    step = 2 * (np.array(br.PROBE_REACH) - br.MARGIN)
    for axis in (0, 1):
        gaps = np.diff(np.unique(pts[:, axis].round(6)))
        assert gaps.max() <= step[axis] + 1e-9
    assert br.DROP[0] - 0.06 > x1 + br.WALL       # a dropped object lands clear of the wall


def test_the_contents_start_where_the_hand_can_grasp_them() -> None:
    from mpc.experiment import box_rig as br

    (x0, y0), (x1, y1) = br.INNER
    for seed in range(20):
        xy = np.array([o["position"][:2] for o in br.random_contents(np.random.default_rng(seed))])
        assert np.all(xy >= [x0 + br.REACH[0], y0 + br.REACH[1]])
        assert np.all(xy <= [x1 - br.REACH[0], y1 - br.REACH[1]])
        d = np.linalg.norm(xy[:, None] - xy[None], axis=-1) + np.eye(len(xy))
        assert d.min() >= br.SPACING


def test_a_failed_pick_lets_go_before_it_ends() -> None:
    """Whatever a failed grasp, lift or transport still holds is released first (it used to
    ride into the next attempt), and the grasp keeps its own retry: no grasp_lost exit."""
    from mpc.experiment import box_rig as br

    data = br.pick_asm([0.2, 0.5, 0.35], 0.15, 0.57, br.DROP)
    exits: dict[str, set[str]] = {}
    for tr in data["transitions"]:
        for e in tr["events"]:
            exits.setdefault(tr["origin"], set()).add(f"{e['type']}->{tr['destination']}")
    for state in ("grasp", "lift", "transport", "place"):
        assert "failure->let_go" in exits[state]
        assert not any(x.endswith("->fail_end") for x in exits[state]), exits[state]
    assert not any(x.startswith("grasp_lost") for x in exits["grasp"])
    assert exits["let_go"] == {"success->fail_end", "timeout->fail_end", "failure->fail_end"}
    states = {s["name"]: s for s in data["states"]}
    assert states["let_go"]["type"] == "release"
    assert states["grasp"]["pregrasp_size"] == br.PREGRASP
    br.compile_data(data)


def test_a_run_does_not_end_while_the_hand_still_holds_something() -> None:
    """The hand's own sensors (pads, encoders) tell it still holds an object: it is carried
    out, placed and released before the strategy's 'found nothing' ends the run."""
    from mpc.experiment import box_rig as br
    from mpc.experiment.empty_box import let_go

    cube = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1,
            "position": [0.14, 0.57, 0.025], "orientation": [0, 0, 0]}
    rig = br.Rig(np.random.default_rng(0), 0, contents=[cube])
    try:
        assert not rig.holding() and let_go(rig, 0) is None
        pick = br.pick_asm(rig.here(), 0.14, 0.57, br.DROP)   # up to the lift only
        keep = {"retract", "approach", "grasp", "lift", "success_end", "fail_end", "let_go"}
        pick["states"] = [s for s in pick["states"] if s["name"] in keep]
        pick["transitions"] = [
            {**t, "destination": "success_end" if t["origin"] == "lift" and
             t["destination"] == "transport" else t["destination"]}
            for t in pick["transitions"] if t["origin"] in keep and t["destination"] in keep
            | {"transport"}]
        assert rig.execute(pick)["outcome"] == "success"
        assert rig.remaining() == ["box"] and rig.holding()
        trace = let_go(rig, 0)
        assert trace is not None and trace["outcome"] == "success", trace
        assert rig.remaining() == [] and not rig.holding()
    finally:
        rig.world.close()


def test_an_object_counts_as_removed_only_while_it_rests_outside_the_box() -> None:
    from mpc.experiment import box_rig as br

    rig = br.Rig(np.random.default_rng(1), 1)
    try:
        c, body = rig.world.client, rig.world.objects["box"]
        inside, orn = c.getBasePositionAndOrientation(body)
        c.resetBasePositionAndOrientation(body, [0.55, 0.3, 0.3], orn)   # outside, falling
        rig.world.step()
        assert "box" in rig.remaining(settle=0.0)                        # not resting yet
        assert "box" not in rig.remaining()                              # landed outside
        c.resetBasePositionAndOrientation(body, [0.2, 1.3, -0.5], orn)   # fell off the table
        assert "box" not in rig.remaining(settle=0.0)                    # (falls for ever)
        c.resetBasePositionAndOrientation(body, inside, orn)             # put back in
        c.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0])
        assert "box" in rig.remaining()
        assert sorted(rig.remaining()) == sorted(br.CONTENTS)
    finally:
        rig.world.close()


def test_the_contact_point_from_a_synthetic_wrench() -> None:
    from mpc.experiment.box_strategies import contact_point

    sensor = np.array([0.0, 0.0, -0.185])                 # F/T origin above the tool (tool z down)
    for point in ([0.04, -0.02, 0.03], [-0.06, 0.01, 0.03]):
        force = np.array([0.3, -0.2, -4.0])               # pushing the fingertip back up
        torque = np.cross(np.array(point) - sensor, force)
        assert contact_point([*force, *torque], sensor, 0.03) == pytest.approx(point, abs=1e-9)
    assert contact_point([0.1, 0, 0.2, 0, 0, 0], sensor, 0.03) is None   # no force to speak of
    sideways = contact_point([3.0, 0, 0, 0, 0.0, 0.3], sensor, 0.03)     # parallel to the plane
    assert sideways == pytest.approx([0.0, -0.1, -0.185])


def test_the_grasp_roll_closes_across_the_short_side_of_a_cluster() -> None:
    from mpc.experiment.box_strategies import closing_yaw, wall_gap

    rng = np.random.default_rng(0)
    for angle in (0.0, 30.0, -60.0, 90.0):
        a = np.radians(angle)
        local = rng.uniform([-0.06, -0.015], [0.06, 0.015], (400, 2))   # 12 x 3 cm, lying
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        pts = np.c_[local @ rot.T + [0.2, 0.55], np.full(400, 0.03)]
        yaw = closing_yaw(pts)
        closing = np.array([np.cos(np.radians(yaw)), np.sin(np.radians(yaw))])
        assert abs(closing @ rot[:, 0]) < 0.1, (angle, yaw)             # across the length
        assert -90.0 < yaw <= 90.0
    round_ = np.c_[rng.uniform(0.17, 0.23, (400, 2)), np.full(400, 0.03)]
    assert closing_yaw(round_) == 0.0                                   # round: fixed roll
    assert wall_gap([0.15, 0.57]) == (0.0, 0.0)
    dx, dy = wall_gap([-0.08, 0.71])                  # against the -x and +y walls
    assert dx > 0.02 and dy < -0.01
    # opened wider, or turned, the hand needs more room along its closing axis
    assert wall_gap([-0.02, 0.57], 0.14)[0] > wall_gap([-0.02, 0.57], 0.09)[0] > 0.0
    assert wall_gap([0.15, 0.48], 0.09, 90.0)[1] > 0.0 == wall_gap([0.15, 0.48])[1]


# objects against the walls: a 5 cm object's centre 3 cm from the wall (its half width + 5 mm)
_AGAINST = {"-x": (-0.07, 0.57), "+x": (0.35, 0.57), "-y": (0.14, 0.45), "+y": (0.14, 0.69)}


def test_an_object_against_a_wall_gets_the_roll_closing_along_the_wall() -> None:
    """Against an x wall the closing axis turns along y (90), against a y wall it stays along x
    (0), and the clamp for that roll lets the tool over the object (within its 2.5 cm half
    width); at the other roll the clamp keeps the tool off it. In the open: the fixed roll."""
    from mpc.experiment.box_strategies import fitting_yaw, reachable

    for wall, point in _AGAINST.items():
        yaw = fitting_yaw(point)
        assert yaw == (90.0 if "x" in wall else 0.0), wall
        assert np.hypot(*np.subtract(reachable(point, yaw=yaw), point)) <= 0.025, wall
        other = 90.0 - yaw
        assert np.hypot(*np.subtract(reachable(point, yaw=other), point)) > 0.05, wall
    assert fitting_yaw((0.14, 0.57)) == 0.0
    # sized per roll: opened narrow along y, the y wall's object is reached turned too
    assert fitting_yaw((0.14, 0.47), (0.14, 0.09)) == 0.0


def test_random_picks_draw_both_rolls_and_reach_the_walls() -> None:
    from mpc.experiment import box_rig as br
    from mpc.experiment.box_strategies import ROLLS, random_points, reachable

    pick = random_points(np.random.default_rng(0))
    actions = [pick(None) for _ in range(400)]   # type: ignore[arg-type]
    assert {a.yaw for a in actions} == set(ROLLS)
    for a in actions:                             # every point clears the walls at its roll
        assert reachable(a.point, a.size, a.yaw) == pytest.approx(a.point)
    (x0, _), _ = br.INNER
    # some picks are turned and as close to the -x wall as the hand at 90 degrees gets
    turned = [a.point[0] for a in actions if a.yaw == 90.0]
    assert min(turned) == pytest.approx(x0 + br.hand_reach(br.PREGRASP, 90.0)[0])
    assert min(a.point[0] for a in actions if a.yaw == 0.0) > min(turned) + 0.05


def test_exploration_sweeps_the_grid_then_its_midpoints_then_both_turned() -> None:
    from mpc.experiment import box_rig as br
    from mpc.experiment.box_strategies import SWEEPS, Explorer, serpentine, sweeps

    assert Explorer().points == sweeps() == [
        (x, y, yaw) for offset, yaw in SWEEPS for x, y in serpentine(offset, yaw)]
    assert {yaw for _, yaw in SWEEPS} == {0.0, 90.0}
    (x0, y0), (x1, y1) = br.INNER
    for yaw in (0.0, 90.0):
        reach = np.array(br.PROBE_REACH[::-1] if yaw else br.PROBE_REACH)
        sense = np.array(br.probe_sense()[::-1] if yaw else br.probe_sense())
        grid, mid = np.array(serpentine(yaw=yaw)), np.array(serpentine(True, yaw))
        for axis in (0, 1):
            g, m = np.unique(grid[:, axis].round(6)), np.unique(mid[:, axis].round(6))
            assert m == pytest.approx((g[1:] + g[:-1]) / 2, abs=1e-6)    # half a step off
            # the sensing parts of neighbouring fists leave no gap between them
            assert np.diff(g).max() <= 2 * sense[axis] + 1e-9
        # the first sweep's corner probes put the fist's footprint to MARGIN from both walls
        corner = grid[np.argmin(grid.sum(axis=1))]
        assert corner - (reach - br.MARGIN) == pytest.approx([x0 + br.MARGIN, y0 + br.MARGIN])
        assert np.all(mid >= np.add([x0, y0], reach) - 1e-9)
        assert np.all(mid <= np.subtract([x1, y1], reach) + 1e-9)
    # turned, the fist's sensing part comes closer to the x walls
    assert min(serpentine(yaw=90.0))[0] - br.probe_sense()[1] < \
        min(serpentine())[0] - br.probe_sense()[0] - 0.005


def test_the_fist_underside_is_the_hand_models() -> None:
    """PROBE_UNDERSIDE and PROBE_FLAT_Y are the BH8-282 fist's underside (rays cast up at it in
    the probe's pose, within 3 mm), and a touch on its rim reads as high as the contact."""
    from mpc.experiment import box_rig as br

    rig = br.Rig(np.random.default_rng(0), 0, contents=[])
    try:
        rig.execute(br.approach_asm(rig.here(), 0.14, 0.57))
        assert rig.shape_hand(br.PROBE_SHAPE)
        tool, low = rig.here(), rig.here()[2] - rig.tip_below_tool
        offsets = np.arange(0.0, 0.0551, 0.005)
        across = np.arange(-0.03, 0.0301, 0.0025)
        rays = [([tool[0] + x, tool[1] + y, 0.01], [tool[0] + x, tool[1] + y, low + 0.08])
                for x in offsets for y in across]
        hits = rig.world.client.rayTestBatch(*map(list, zip(*rays, strict=True)))
        for i, x in enumerate(offsets):
            row = hits[i * len(across):(i + 1) * len(across)]
            rise = min(h[3][2] - low for h in row if h[0] == rig.robot.id)
            assert rise == pytest.approx(br.probe_rise((x, 0.0)), abs=0.003), x
        for y, most in ((-br.PROBE_FLAT_Y, 0.003), (br.PROBE_FLAT_Y, 0.003), (0.0395, 1.0)):
            line = [([tool[0] + x, tool[1] + y, 0.01], [tool[0] + x, tool[1] + y, low + 0.08])
                    for x in np.arange(-0.01, 0.0101, 0.0025)]
            hits = rig.world.client.rayTestBatch(*map(list, zip(*line, strict=True)))
            rise = min(h[3][2] - low for h in hits if h[0] == rig.robot.id)
            assert rise < most and (most < 1.0 or rise > 0.05), y   # flat, then the palm
    finally:
        rig.world.close()
    assert br.probe_rise((br.probe_sense()[0], 0.0)) == pytest.approx(
        br.LOWEST_TOP - br.OBJECT_ABOVE)


def test_exploration_finds_a_teddy_leaning_on_a_wall() -> None:
    """The last object of three explore runs (seed 0, 10 runs): the teddy lying tilted against
    the +x wall, its low side towards the box. The nearest probe meets it with its fist's rim
    while the fist's lowest point reaches the bottom beside it: the contact the wrist locates
    is off the fist's flat, so it is the teddy, and the approach goes over it."""
    from mpc.experiment import box_rig as br
    from mpc.experiment.box_strategies import Explorer
    from mpc.sim.execution.sequence import idle

    rig = br.Rig(np.random.default_rng(0), 0, contents=[])
    try:
        spec = {"name": "teddy", **br.OBJECTS["teddy"], "position": [0.335, 0.657, 0.025],
                "orientation": [162.3, -41.9, 3.1]}
        rig.world.objects["teddy"] = rig.world.add_body(spec)
        idle(rig.world, 1.0)
        lo, hi = rig.world.client.getAABB(rig.world.objects["teddy"])
        assert hi[0] > br.INNER[1][0] + 0.01 and lo[0] > 0.31   # leaning over the +x wall
        explorer = Explorer()
        explorer.points = [(0.314, 0.6033, 0.0)]                  # the sweep's nearest probe
        action = explorer(rig)
        assert action is not None and action.kind == "pick"
        assert action.notes["touch_height"] > br.OBJECT_ABOVE
        assert lo[0] <= action.point[0] <= hi[0] and lo[1] <= action.point[1] <= hi[1]
        assert action.yaw == 90.0                     # by the x wall: closing along it
    finally:
        rig.world.close()


def test_a_random_pick_at_the_wall_clamp_removes_a_teddy_leaning_on_the_wall() -> None:
    """The last object of random run 1 (seed 0, 10 runs): the teddy lying tilted against the +y
    wall, its centre 2.2 cm from it. A random point over it, moved to where the hand at the
    fixed roll clears the wall (closing along the wall), removes it: the region along a wall
    is within the blind picks' reach (that run's misses were points elsewhere along it)."""
    from mpc.experiment import box_rig as br
    from mpc.experiment.box_strategies import Action, reachable
    from mpc.experiment.empty_box import attempt
    from mpc.sim.execution.sequence import idle

    rig = br.Rig(np.random.default_rng(0), 0, contents=[])
    try:
        spec = {"name": "teddy", **br.OBJECTS["teddy"], "position": [0.058, 0.735, 0.025],
                "orientation": [162.3, -41.9, -89.7]}
        rig.world.objects["teddy"] = rig.world.add_body(spec)
        idle(rig.world, 1.0)
        x, y, _ = rig.world.object_pose("teddy")[0]
        assert br.INNER[1][1] - y < 0.025                       # against the +y wall
        assert reachable((x, y))[1] < y - 0.02                  # the tool stops short of it
        trace = attempt(rig, Action("pick", (float(x), float(y))), 0)
        assert trace["final_state"] == "success_end", trace
        assert rig.remaining() == []
    finally:
        rig.world.close()


def _felt_after_a_pick(pad: tuple[float, float, float], away: tuple[float, float]) -> Any:
    """A Feeler whose last pick removed nothing and whose pads felt an object at `pad`, the
    force on the pad pointing `away`; and a stand-in rig that reports that touch."""
    from mpc.experiment.box_strategies import Action, Feeler

    feeler = Feeler(lambda rig: Action("pick", (0.14, 0.57), notes={"blind": True}))
    feeler.last = Action("pick", (0.14, 0.60), yaw=90.0, feel=True)
    feeler.missed(feeler.last)
    rig = SimpleNamespace(felt=(np.array(pad), np.array(away)),
                          world=SimpleNamespace(objects=range(5)))
    return feeler, rig


def test_random_plus_follows_what_a_missed_pick_felt() -> None:
    """Beyond the paper (random_plus): the next action after a missed pick goes for the object
    its pads felt, FELT_HALF beyond the pad against the pad's force: a pick over it in the
    open, a slide towards the centre by a wall (then a pick where it went), and nothing but
    the blind picks for a pad pushed off a wall's face."""
    from mpc.experiment.box_rig import FELT_HALF, INNER
    from mpc.experiment.box_strategies import fitting_yaw, reachable, wall_gap

    feeler, rig = _felt_after_a_pick((0.14, 0.53, 0.03), (0.0, 1.0))   # in the open
    action = feeler(rig)
    assert action.kind == "pick" and action.feel and "felt" in action.notes
    assert action.point == pytest.approx((0.14, 0.53 - FELT_HALF))
    feeler, rig = _felt_after_a_pick((0.14, 0.70, 0.03), (0.0, -1.0))  # the +y wall's face
    assert feeler(rig).notes == {"blind": True}                        # beyond the wall's face
    feeler, rig = _felt_after_a_pick((0.30, 0.71, 0.05), (0.0, 1.0))   # by the +y wall, +x corner
    slide = feeler(rig)
    c = (0.30, 0.71 - FELT_HALF)
    assert slide.kind == "slide" and slide.point == pytest.approx(c) and feeler.slides == 1
    assert slide.target is not None and INNER[0][1] < slide.target[1] < c[1]
    assert slide.target[0] < c[0]                                       # off the +x wall too
    yaw = fitting_yaw(c)
    assert wall_gap(slide.target, 0.14, yaw) == (0.0, 0.0)              # graspable there
    feeler.missed(slide)
    pick = feeler(rig)
    assert pick.kind == "pick" and pick.point == slide.target and pick.notes == {"after": "slide"}
    assert reachable(pick.point, pick.size, pick.yaw) == pytest.approx(pick.point)
    feeler.missed(pick)
    rig.felt = None                                  # felt nothing: once more there, then blind
    again = feeler(rig)
    assert again.kind == "pick" and again.point == pick.point and again.notes == {"again": True}
    feeler.missed(again)
    assert feeler(rig).notes == {"blind": True}      # FOLLOW (3) in a row


@pytest.mark.xfail(strict=True, reason=(
    "random_plus slides a lying cylinder across its axis, which no press on its top can do (the "
    "hand's friction on its top and the table's on its bottom turn it the same way: it rolls): "
    "the felt touch is towards its +x end (x 0.343, the centre 0.3195), the roll that fits there "
    "is 90 and the slide goes 8 cm off the +y wall, across the axis. Since slide11 the slide says "
    "so (lost the object: the hand slides over it, 6.3 N at its own friction 6.3 N, dragging it "
    "takes 4.8 N) 0.2 s into the drag, the cylinder unmoved; before, the hand slid 4 cm over it "
    "and sank off it (moved 7.3 mm), and pressed at x 0.29 the slide reported 'at target' with "
    "it rolled 3.5 cm of 8.9 (now FAILURE there too). Along the axis it is dragged (4.8 cm for "
    "5 cm): the strategy's choice of direction (box_strategies), not the controller's; strict, "
    "so a fix (or a pick here) shows"))
def test_random_plus_slides_a_cylinder_it_felt_against_a_wall_off_it() -> None:
    """The last object of random run 9 (seed 0, 10 runs): a cylinder lying against the +y wall.
    A random pick there (closing along the wall) touches it with F3 only and removes nothing;
    random_plus goes for the object where its pads felt it (never the referee's pose): a pick
    where the hand reaches within FELT_HALF of it, else a slide off the wall, to where the
    hand can centre on it (which of the two depends on where the grasp's retries left the
    touch: on 11fe073's grasp a slide, on 3de2f86's a pick, on 8faf95c's (robust10) a slide
    across the cylinder's axis, which rolls it (the xfail); the slide branch runs for certain in
    test_random_plus_slides_a_box_it_felt_in_a_corner_out_of_it)."""
    from mpc.experiment import box_rig as br
    from mpc.experiment.box_strategies import Action, Feeler, random_points, wall_gap
    from mpc.experiment.empty_box import attempt
    from mpc.sim.execution.sequence import idle

    rig = br.Rig(np.random.default_rng(0), 0, contents=[])
    try:
        spec = {"name": "cylinder", **br.OBJECTS["cylinder"], "position": [0.3195, 0.6826, 0.03],
                "orientation": [-90.0, -31.7, 89.0]}
        rig.world.objects["cylinder"] = rig.world.add_body(spec)
        idle(rig.world, 1.0)
        before = rig.world.object_pose("cylinder")[0]
        assert wall_gap(before, 0.14, 0.0)[1] < -0.01    # out of the hand's reach by the wall
        feeler = Feeler(random_points(np.random.default_rng(0)))
        feeler.last = pick = Action("pick", (0.2015, 0.67), feel=True)
        trace = attempt(rig, pick, 0)
        assert trace["final_state"] == "fail_end" and rig.remaining() == ["cylinder"]
        assert rig.felt is not None and br.inside(rig.felt[0])   # the pads felt it, in the box
        feeler.missed(pick)
        follow = feeler(rig)
        assert follow is not None and "felt" in follow.notes
        lo, hi = rig.world.client.getAABB(rig.world.objects["cylinder"])
        assert all(lo[k] - 0.01 <= follow.point[k] <= hi[k] + 0.01 for k in (0, 1))  # over it
        start = rig.world.object_pose("cylinder")[0]   # where the pick left it (evaluation)
        attempt(rig, follow, 0)
        if follow.kind == "pick":       # the felt centre within the hand's reach at that roll
            assert np.hypot(*wall_gap(follow.point, 0.14, follow.yaw)) <= br.FELT_HALF
            return
        assert follow.target is not None
        after = rig.world.object_pose("cylinder")[0]
        assert after[1] < start[1] - 0.01                               # off the wall
        assert np.hypot(*np.subtract(after[:2], follow.target)) < \
            0.5 * np.hypot(*np.subtract(start[:2], follow.target))      # most of the way there
    finally:
        rig.world.close()


def test_random_plus_slides_a_box_it_felt_in_a_corner_out_of_it() -> None:
    """The slide branch, end to end in the simulator: a 5 x 5 x 10 cm box lying in the +x/+y
    corner, lower than the walls, where no top grasp reaches within FELT_HALF of it. A blind
    pick over it at the fixed roll removes nothing but its pads feel it; random_plus's next
    action is a slide (never a pick there) towards the box centre, which takes it off both
    walls to where the hand at the roll that fits clears them, and the pick after goes there."""
    from mpc.experiment import box_rig as br
    from mpc.experiment.box_strategies import Action, Feeler, fitting_yaw, random_points, wall_gap
    from mpc.experiment.empty_box import attempt
    from mpc.sim.execution.sequence import idle

    (_, _), (x1, y1) = br.INNER
    rig = br.Rig(np.random.default_rng(0), 0, contents=[])
    try:
        spec = {"name": "box", **br.OBJECTS["box"], "position": [x1 - 0.06, y1 - 0.03, 0.03],
                "orientation": [90.0, 0.0, 90.0]}
        rig.world.objects["box"] = rig.world.add_body(spec)
        idle(rig.world, 1.0)
        x, y, z = rig.world.object_pose("box")[0]
        assert z < br.WALL_HEIGHT and x1 - x < 0.07 and y1 - y < 0.04   # low, in the corner
        feeler = Feeler(random_points(np.random.default_rng(0)))
        feeler.last = pick = Action("pick", (float(x), float(y)), feel=True)
        trace = attempt(rig, pick, 0)
        assert trace["final_state"] == "fail_end" and rig.remaining() == ["box"]
        assert rig.felt is not None and br.inside(rig.felt[0])          # felt, in the box
        feeler.missed(pick)
        slide = feeler(rig)
        assert slide is not None and slide.kind == "slide" and "felt" in slide.notes
        assert np.hypot(*wall_gap(slide.point, br.PREGRASP, fitting_yaw(slide.point))) > \
            br.FELT_HALF                                                 # out of a pick's reach
        assert slide.target is not None and feeler.slides == 1
        start = rig.world.object_pose("box")[0]
        trace = attempt(rig, slide, 0)
        assert trace["final_state"] == "success_end", trace
        after = rig.world.object_pose("box")[0]                         # the referee's pose
        assert after[0] < start[0] - 0.03 and after[1] < start[1] - 0.01   # off both walls
        assert np.hypot(*np.subtract(after[:2], slide.target)) < br.FELT_HALF
        assert wall_gap(after[:2], br.PREGRASP, fitting_yaw(after[:2])) == (0.0, 0.0)
        feeler.missed(slide)
        follow = feeler(rig)
        assert follow is not None and follow.kind == "pick" and follow.point == slide.target
        assert follow.notes == {"after": "slide"} and follow.feel
    finally:
        rig.world.close()


def test_vision_turns_the_hand_along_a_wall_a_cluster_lies_against() -> None:
    from mpc.experiment.box_strategies import Vision, VisionPlus, opening, reachable, wall_gap
    from mpc.experiment.vision import Cluster

    rng = np.random.default_rng(0)
    for wall, (cx, cy) in _AGAINST.items():
        pts = np.c_[rng.uniform([cx - 0.025, cy - 0.025], [cx + 0.025, cy + 0.025], (300, 2)),
                    rng.uniform(0.0, 0.05, 300)]                      # a round 5 cm object
        seer = Vision(np.random.default_rng(0))
        seer.look = lambda rig, pts=pts: [Cluster(pts)]               # type: ignore[method-assign]
        action = seer(None)                                           # type: ignore[arg-type]
        assert action is not None and action.kind == "pick", wall
        assert action.yaw == (90.0 if "x" in wall else 0.0), wall
        assert np.hypot(*np.subtract(reachable(action.point, action.size, action.yaw),
                                     (cx, cy))) <= 0.025, wall        # the tool over it
        # vision_plus slides it off the wall only as far as the hand needs at that roll
        plus = VisionPlus(np.random.default_rng(0))
        plus.look = seer.look                                         # type: ignore[method-assign]
        slide = plus(SimpleNamespace(world=SimpleNamespace(objects=range(5))))  # type: ignore
        assert slide is not None and slide.kind == "slide" and slide.target is not None
        step = np.subtract(slide.target, pts[:, :2].mean(axis=0))
        gap = np.abs(wall_gap(pts.mean(axis=0), slide_size := opening(pts, action.yaw),
                              action.yaw))
        assert np.abs(step) == pytest.approx(gap + (gap > 0) * plus.SLIDE_MARGIN), (wall, step)
        assert max(gap) < 0.025 and slide_size == pytest.approx(action.size)


def test_one_vision_attempt_runs_the_compiled_fsm_in_the_box() -> None:
    from mpc.experiment.empty_box import empty_box_trial

    result = empty_box_trial({"condition": "vision", "seed": 1, "attempt_cap": 1})
    assert result["total_attempts"] == 1 and result["attempts"]["5"] == 1
    (attempt,) = result["log"]
    # a terminal state, or the state whose controller failed (the runner ends a run whose failed
    # controller fires no transition; the BH8-282's grasp in the box can fail)
    assert attempt["final_state"] in ("success_end", "fail_end") or \
        attempt["reason"].startswith(f"controller 'robust_grasp' failed in state "
                                     f"'{attempt['final_state']}'"), attempt
    assert result["ended"] == "attempt cap" and result["left"] == 5 - len(attempt["removed"])


def test_the_attempt_cap_comes_from_the_papers_random_spread() -> None:
    """The default cap is where a blind random run like the paper's (a geometric catch per
    object, its std with one object left the paper's 39.32) has emptied the box 99.5% of the
    time, by simulation here instead of box_rig's exact convolution; the old 50 stops most of
    them; the CLI's help states the same cap."""
    from click.testing import CliRunner

    from mpc.cli_experiment import experiment
    from mpc.experiment import box_rig as br

    lo, hi = 1e-4, 0.5                      # p with std sqrt(1 - p) / p = 39.32, by bisection
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if np.sqrt(1 - mid) / mid > br.PAPER_RANDOM_STD_1_LEFT else (lo, mid)
    rng = np.random.default_rng(0)
    last = rng.geometric(lo, 200_000)
    assert np.std(last) == pytest.approx(39.32, rel=0.01)
    runs = sum(rng.geometric(1 - (1 - lo) ** k, 200_000) for k in range(1, br.N_OBJECTS + 1))
    assert np.mean(runs <= br.ATTEMPT_CAP) == pytest.approx(br.CAP_QUANTILE, abs=0.001)
    assert np.mean(runs <= br.ATTEMPT_CAP - 10) < br.CAP_QUANTILE
    assert np.mean(runs > 50) > 0.8          # the old cap cut most runs the paper counts
    assert br.ATTEMPT_CAP == 274
    text = CliRunner().invoke(experiment, ["--help"], terminal_width=200).output
    assert f"(default: {br.ATTEMPT_CAP}," in " ".join(text.split())


def test_empty_box_summary_means_and_stds_per_objects_left() -> None:
    from mpc.experiment.empty_box import summarize

    def rec(attempts: list[int], left: int) -> dict:
        return {"trial": {"condition": "random"}, "result": {
            "attempts": {str(k): a for k, a in zip(range(5, 0, -1), attempts, strict=True)},
            "left": left, "emptied": left == 0, "total_attempts": sum(attempts),
            "ended": "empty" if left == 0 else "attempt cap"}}

    s = summarize([rec([1, 2, 3, 4, 5], 0), rec([3, 2, 1, 6, 0], 2)])["random"]
    per = s["attempts_per_objects_left"]
    assert per["5"] == {"mean": 2.0, "std": 1.0, "runs": 2}
    assert per["1"] == {"mean": 5.0, "std": 0.0, "runs": 1}   # the second run never got there
    assert s["emptied"] == 1 and s["ended"] == {"attempt cap": 1, "empty": 1}
    assert summarize([rec([1, 2, 3, 4, 0], 1)])["random"]["attempts_per_objects_left"]["1"] == {
        "mean": None, "std": None, "runs": 0}          # no attempt made with one left


# -- Sec. 5.3: cross-embodiment ---------------------------------------------------------------
def test_push_then_pick_and_place_continue_one_world_on_panda() -> None:
    from mpc.experiment.cross import cross_trial, markdown, summarize

    result = cross_trial({"object": "panda", "condition": "same-world", "seed": 0})
    push, pnp = result["steps"]
    assert push["outcome"] == "success" and push["blocker_moved"] > 0.1
    assert pnp["outcome"] == "success" and pnp["target_moved"] > 0.15
    first, second = result["traces"]
    assert second["scene"] == "continued from the previous step"
    assert second["objects"]["blocker"]["initial"] == first["objects"]["blocker"]["final"]
    assert first["format"] == "mpc-trace" and second["visited"][-1] == "success_end"
    table = markdown(summarize([{"trial": {"object": "panda", "condition": "same-world"},
                                 "result": result}]))
    assert "| panda | 1/1 success (success_end), blocker moved 0.1" in table
    assert "| 1/1 success (success_end), target moved 0.2" in table


def test_robust_grasp_stops_aligning_on_the_support() -> None:
    """A tilted approach whose fingertips land on the table reads an off-centre torque that flips
    side as soon as a correction starts; the alignment gives up after max_reversals and closes
    instead of sliding to and fro until the time cap (trial seed from a campaign run that used
    to time out)."""
    from mpc.experiment.grasp import grasp_trial

    trial = {"condition": "robust-perturbed", "controller": "robust", "experiment": "grasp",
             "index": 0, "key": "grasp/robust-perturbed/box/0", "object": "box", "seed": 972158484}
    result = grasp_trial(trial)
    assert result["grasp"] != "timeout", result
    assert "the support, not the object" in result["note"] or result["grasp"] == "success", result


def test_the_grasp_options_apply_to_grasp_only(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from mpc.cli import cli

    result = CliRunner().invoke(cli, ["experiment", "empty-box", "--estimate", "camera",
                                      "--out", str(tmp_path / "out")])
    assert result.exit_code == 2 and "apply to grasp only" in result.output, result.output
    assert not (tmp_path / "out" / "results.jsonl").exists()


def test_the_box_report_labels_the_strategy_beyond_the_paper() -> None:
    from mpc.experiment.empty_box import summarize

    res = {"attempts": {"5": 1, "4": 0, "3": 0, "2": 0, "1": 0}, "left": 4, "emptied": False,
           "total_attempts": 1, "ended": "attempt cap"}
    text = report("empty-box", summarize([{"trial": {"condition": "vision_plus"},
                                           "result": res}]))
    assert "| vision_plus (beyond the paper) | 0/1 | 1 | 1.0 ± 0.0 | - | - | - | - |" in text
    assert "a run it stops is not emptied" in text
    from mpc.experiment import box_rig
    from mpc.experiment import report as rep
    assert rep.STRATEGY_ORDER == box_rig.STRATEGIES and rep.BEYOND_PAPER == box_rig.BEYOND_PAPER


def test_a_worker_checks_the_robot_once_and_hands_out_fresh_copies() -> None:
    from mpc.experiment.grasp import robot_description, trial_params
    from mpc.lower.embodiment import controller_params, description

    first = robot_description()
    first["arm"]["home"][0] = 99.0
    assert robot_description() == description("uji")
    overrides = {"object": "box", "pregrasp_size": 0.09}
    params = trial_params("robust_grasp", overrides)
    assert params == controller_params("uji", "robust_grasp", overrides)
    params["max_retries"] = 7
    assert trial_params("robust_grasp", {}) == controller_params("uji", "robust_grasp")
