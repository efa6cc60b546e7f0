"""The runner's semantics: failure paths, injected faults, determinism, limits, scenes, traces,
detectors, and the RunError messages users see. Headless, seeded."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from support import compiled

from mpc import bundle as bundle_io
from mpc.diagnostics import DiagnosticError
from mpc.lower import list_embodiments
from mpc.lower.embodiment import description
from mpc.resources import data_dir
from mpc.sim.execution.controllers.base import Status
from mpc.sim.execution.detectors import Condition, Probe, make_detector
from mpc.sim.execution.runner import RunError, parse_injection, run, trace_text
from mpc.sim.execution.trace import without_wall_time
from mpc.sim.world import scene as scenes

TABLE = {"surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0}}




def empty_scene(tmp_path: Path) -> Path:
    path = tmp_path / "empty.yaml"
    path.write_text(yaml.safe_dump({"format": "mpc-scene", "name": "only the table", **TABLE}))
    return path


def resealed(bundle: dict[str, Any]) -> dict[str, Any]:
    bundle["integrity"] = bundle_io.integrity(bundle)
    return bundle


# --- failure paths ----------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("target", list_embodiments())
def test_without_an_object_the_grasp_fails_into_the_failure_state(tmp_path: Path,
                                                                   target: str) -> None:
    trace = run(compiled("pick_and_place.xml", target), scene=empty_scene(tmp_path))
    assert trace["outcome"] == "failure"
    assert trace["final_state"] == "fail_end"
    assert trace["visited"][-2:] == ["grasp_object", "fail_end"]
    assert trace["transitions"][-1]["events"] == ["grasp_lost"]
    assert trace["objects"] == {}
    assert trace["scene"] == "empty.yaml"


def test_a_failed_state_with_only_success_transitions_ends_at_once(tmp_path: Path) -> None:
    trace = run(compiled("grasp_and_lift.xml", "melfa"), scene=empty_scene(tmp_path))
    assert trace["outcome"] == "failure"
    assert trace["final_state"] == "grasp_object"  # grasp_and_lift has no failure edge there
    assert trace["reason"] == (
        "controller 'grasp' failed in state 'grasp_object' (jaws closed fully: nothing "
        "grasped) and no transition can fire any more: to 'lift_object' on {success, "
        "grasp_stable}: the primitive failed")
    grasp = trace["states"][-1]
    assert grasp["status"] == "failure"
    failed_at = float(grasp["notes"][-1].split()[0])
    assert trace["sim_time_s"] - failed_at <= 2 / 240 + 1e-9  # the next evaluation tick


# --- injected faults ------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("target", [n for n in list_embodiments()
                                    if description(n)["hand"]["kind"] == "parallel"])
def test_grasp_lost_while_carrying_takes_the_recovery_path(target: str) -> None:
    trace = run(compiled("pick_and_place.xml", target), inject=["grasp_lost@carry_object+0.5"])
    visited = trace["visited"]
    k = visited.index("carry_object")
    assert visited[k + 1] == "approach"  # the grasp_lost recovery edge
    recovery = trace["transitions"][k]
    assert (recovery["origin"], recovery["destination"], recovery["events"]) == (
        "carry_object", "approach", ["grasp_lost"])
    [injected] = trace["injected"]
    entered = trace["states"][k]["entered"]
    assert injected["state"] == "carry_object"
    assert injected["time"] == pytest.approx(entered + 0.5, abs=0.05)
    assert trace["final_state"] in ("success_end", "fail_end")  # the retry ends somewhere
    assert visited.count("approach") >= 2  # injected once ([injected] above); a retry may fail again


def test_injected_hardware_failure_takes_the_hardware_failure_edge() -> None:
    trace = run(compiled("push.xml", "panda"), inject=["hardware_failure@push_object+0.25"])
    assert trace["final_state"] == "fail_end"
    assert trace["transitions"][-1]["events"] == ["hardware_failure"]
    assert trace["transitions"][-1]["origin"] == "push_object"


def test_hardware_failure_without_an_edge_ends_the_run() -> None:
    trace = run(compiled("grasp_and_lift.xml", "panda"), inject=["hardware_failure@approach"])
    assert trace["outcome"] == "failure"
    assert trace["final_state"] == "approach"
    assert trace["reason"] == "hardware failure in state 'approach': injected"
    assert trace["sim_time_s"] < 0.2


def test_an_injection_nothing_waits_for_is_noted() -> None:
    trace = run(compiled("grasp_and_lift.xml", "panda"), inject=["grasp_lost@approach"],
                max_time=0.5)
    assert any("no transition of 'approach' waits for" in n for n in trace["states"][0]["notes"])


@pytest.mark.parametrize(("text", "message"), [
    ("grasp_lost", "write FAULT@STATE"),
    ("timeout@approach", "cannot inject 'timeout'"),
    ("grasp_lost@carry", "no state 'carry'"),
    ("grasp_lost@carry_object+x", "not a number"),
    ("grasp_lost@carry_object+-1", "must be >= 0"),
])
def test_bad_injections_are_run_errors(text: str, message: str) -> None:
    states = ["approach", "carry_object"]
    with pytest.raises(RunError, match=message):
        parse_injection(text, states)


def test_injection_parses_state_and_delay() -> None:
    inj = parse_injection("grasp_lost@lift_object+0.5", ["lift_object"])
    assert (inj.fault, inj.state, inj.delay) == ("grasp_lost", "lift_object", 0.5)
    assert str(inj) == "grasp_lost@lift_object+0.5"


def test_unknown_injection_state_suggests_one() -> None:
    with pytest.raises(RunError, match="no state 'lift_objct'") as info:
        run(compiled("grasp_and_lift.xml", "panda"), inject=["grasp_lost@lift_objct"])
    assert info.value.diagnostics[0].hint == "did you mean 'lift_object'?"
    assert info.value.diagnostics[0].code.name == "bad-injection"


# --- determinism and limits -------------------------------------------------------------------


NOISE = {"object_position": 0.01, "object_yaw": 5.0, "force": 0.05, "tactile": 0.05}


@pytest.mark.slow
def test_same_bundle_scene_and_seed_give_the_same_trace() -> None:
    bundle = compiled("grasp_and_lift.xml", "panda")
    a = run(bundle, seed=7, noise=NOISE)
    b = run(bundle, seed=7, noise=NOISE)
    assert without_wall_time(a) == without_wall_time(b)
    assert a["outcome"] == "success"
    c = run(bundle, seed=8, noise=NOISE, max_time=0.1)
    assert c["objects"]["target"]["initial"] != a["objects"]["target"]["initial"]


def test_max_time_ends_the_run() -> None:
    trace = run(compiled("grasp_and_lift.xml", "panda"), max_time=1.0)
    assert trace["outcome"] == "failure"
    assert trace["reason"] == "max time (1 s) reached in state 'approach'"
    assert trace["final_state"] == "approach"
    assert trace["sim_time_s"] == pytest.approx(1.0, abs=1 / 240)
    assert trace["states"][0]["left"] == trace["sim_time_s"]


# --- the trace ------------------------------------------------------------------------------


def test_trace_is_plain_json_and_reads_well() -> None:
    bundle = compiled("grasp_and_lift.xml", "melfa")
    trace = run(bundle, seed=3)
    assert json.loads(json.dumps(trace, allow_nan=False)) == trace
    assert trace["bundle_sha256"] == bundle["integrity"]
    assert (trace["target"], trace["seed"], trace["task"]) == ("melfa", 3, "grasp_and_lift")
    assert trace["scene"] == "default environment"
    assert trace["visited"] == ["approach", "preshape_hand", "grasp_object", "lift_object",
                                "success_end"]
    assert [t["events"] for t in trace["transitions"]][-1] == ["success", "grasp_stable"]
    times = [t["time"] for t in trace["transitions"]]
    assert times == sorted(times) and times[-1] <= trace["sim_time_s"]
    assert any("grip" in note for note in trace["states"][2]["notes"])
    text = trace_text(trace)
    for state in trace["visited"]:
        assert state in text
    assert "(after success + grasp_stable)" in text
    assert "outcome: success: reached the success state 'success_end'" in text
    assert "object target: (0.200, 0.600, 0.050) ->" in text
    assert "grasp:" not in trace_text(trace, notes=False)


# --- bad input --------------------------------------------------------------------------------


def test_a_tampered_bundle_is_a_run_error() -> None:
    bundle = compiled("grasp_and_lift.xml", "panda")
    bundle["fsm"]["initial"] = "lift_object"
    with pytest.raises(RunError, match="integrity check failed"):
        run(bundle)


def test_the_model_hash_is_checked_when_recorded() -> None:
    bundle = compiled("grasp_and_lift.xml", "panda")
    bundle["embodiment"]["description"]["model"]["sha256"] = "0" * 64
    with pytest.raises(RunError, match="differs from the one the bundle was compiled for"):
        run(resealed(bundle))


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"seed": -1}, "seed"), ({"max_time": 0}, "maximum time"),
    ({"noise": {"wind": 1.0}}, "unknown noise 'wind'"),
])
def test_bad_options_are_run_errors(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(RunError, match=message):
        run(compiled("grasp_and_lift.xml", "panda"), **kwargs)


def test_gui_without_a_display_is_a_run_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(RunError, match="needs a display"):
        run(compiled("grasp_and_lift.xml", "panda"), gui=True)


@pytest.mark.parametrize(("data", "message"), [
    ({"objects": [{"name": "b", "shape": "box"}]}, "objects/0: 'size' is a required property"),
    ({"objects": [{"name": "b", "shape": "mesh", "mesh": "nope.urdf"}]}, "no URDF 'nope.urdf'"),
    ({"objects": [{"name": "b", "shape": "mesh", "mesh": "../x.urdf"}]}, "objects/0/mesh"),
    ({"surface": {"size": [1.0]}}, "surface/size"),
    ({"objects": [{"name": "a", "shape": "sphere", "size": [0.02]}],
      "obstacles": [{"name": "a", "shape": "sphere", "size": [0.02]}]}, "used twice"),
    ({"statemachine": {}}, "not a scene"),
    ([1, 2], "a scene is a mapping"),
])
def test_bad_scenes_are_run_errors(tmp_path: Path, data: Any, message: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(RunError, match=message) as info:
        run(compiled("grasp_and_lift.xml", "panda"), scene=path)
    span = info.value.diagnostics[0].span  # the scene file, at the key when there is one
    assert span.file == str(path)
    assert span.has_position


def test_unreadable_scene_file_is_a_coded_diagnostic(tmp_path: Path) -> None:
    with pytest.raises(DiagnosticError, match="cannot read the scene file") as info:
        run(compiled("grasp_and_lift.xml", "panda"), scene=tmp_path / "missing.yaml")
    assert info.value.diagnostics[0].code.code == "MPC007"
    (tmp_path / "bad.yaml").write_text("objects: [unclosed")
    with pytest.raises(DiagnosticError) as info:
        run(compiled("grasp_and_lift.xml", "panda"), scene=tmp_path / "bad.yaml")
    assert info.value.diagnostics[0].code.code == "MPC004"
    assert info.value.diagnostics[0].span.has_position  # the strict loader's, at its mark


# --- scenes and recording ---------------------------------------------------------------------


def test_scene_with_meshes_and_primitives_builds_and_stays_put(tmp_path: Path) -> None:
    data = {**TABLE, "name": "clutter", "objects": [
        {"name": "duck", "shape": "mesh", "mesh": "duck", "mass": 0.1, "position": [0.0, 0.7, 0.03]},
        {"name": "mug", "shape": "mesh", "mesh": "mug", "mass": 0.3, "position": [0.4, 0.7, 0.0]},
        {"name": "blob", "shape": "mesh", "mesh": "random_urdfs/000", "position": [0.4, 0.45, 0.03]},
        {"name": "can", "shape": "cylinder", "size": [0.03, 0.12], "mass": 0.2,
         "position": [0.1, 0.45, 0.06]},
        {"name": "ball", "shape": "sphere", "size": [0.03], "mass": 0.05,
         "position": [-0.1, 0.6, 0.03], "color": [1, 0, 0, 1]}],
        "obstacles": [{"name": "wall", "shape": "box", "size": [0.02, 0.3, 0.1],
                       "position": [0.5, 0.6, 0.05]}]}
    path = tmp_path / "clutter.yaml"
    path.write_text(yaml.safe_dump(data))
    trace = run(compiled("grasp_and_lift.xml", "panda"), scene=path, max_time=0.5)
    assert set(trace["objects"]) == {"duck", "mug", "blob", "can", "ball"}  # static wall: no
    for name, poses in trace["objects"].items():
        p0, p1 = (np.array(poses[k]["position"]) for k in ("initial", "final"))
        assert np.linalg.norm(p1 - p0) < 0.05, name


def test_scene_validation_resolves_mesh_aliases() -> None:
    scene = scenes.validate({"objects": [{"name": "d", "shape": "mesh", "mesh": "duck"}]})
    assert scene["objects"][0]["mesh"].endswith("duck_vhacd.urdf")
    assert Path(scenes.mesh_path("random_urdfs/123")).name == "123.urdf"


def test_object_noise_is_seeded() -> None:
    env = {"objects": [{"name": "b", "position": [0.2, 0.6, 0.05]}]}
    noise = {"object_position": 0.01, "object_yaw": 5.0}
    a, b, c = (scenes.perturb(env, noise, s)["objects"][0] for s in (1, 1, 2))
    assert a == b and a != c and a["position"][2] == 0.05


def test_recording_writes_a_gif(tmp_path: Path) -> None:
    from PIL import Image

    out = tmp_path / "run.gif"
    scene = {**TABLE, "objects": [{"name": "box", "shape": "box", "size": [0.05, 0.05, 0.1],
                                   "mass": 0.15, "position": [0.2, 0.6, 0.05]}],
             "camera": {"width": 64, "height": 48, "fps": 8}}
    trace = run(compiled("grasp_and_lift.xml", "panda"), scene=scene, max_time=0.5, record=out)
    assert trace["reason"].startswith("max time")
    with Image.open(out) as gif:
        assert gif.size == (64, 48)
        assert gif.n_frames == 5  # t = 0, 0.125, 0.25, 0.375, 0.5


# --- detectors --------------------------------------------------------------------------------


class FakeTactile:
    def __init__(self) -> None:
        self.names = ["left", "right"]
        self.forces = np.zeros(2)

    def force_array(self) -> np.ndarray:
        return self.forces

    def force_list(self) -> list[float]:  # TactilePads' plain-float reading, as detectors use it
        return self.forces.tolist()


class FakeHand:
    def __init__(self) -> None:
        self.names = ["j1", "j2"]
        self.closed = False
        self.q = np.array([0.04, 0.04])

    def shape_targets(self, name: str) -> np.ndarray:
        return np.array([0.04, 0.04]) if name == "open" else np.zeros(2)

    def finger_positions(self) -> np.ndarray:
        return self.q


class FakeRobot:
    name = "fake"

    def __init__(self) -> None:
        self.tactile = FakeTactile()
        self.hand = FakeHand()
        self.wrist_ft = None


def test_tactile_contact_debounces() -> None:
    robot = FakeRobot()
    det = make_detector("tactile_contact", {"min_force": 1.0, "min_pads": 2, "debounce": 0.1},
                        robot)  # type: ignore[arg-type]
    probe = Probe(robot)  # type: ignore[arg-type]
    det.start(probe)
    robot.tactile.forces[:] = [2.0, 0.5]
    assert not det.holds(probe)
    robot.tactile.forces[:] = [2.0, 1.5]
    for t, expected in [(0.0, False), (0.05, False), (0.1, True), (0.2, True)]:
        probe.time = t
        assert det.holds(probe) is expected, t
    robot.tactile.forces[:] = [2.0, 0.0]
    probe.time = 0.25
    assert not det.holds(probe)


def test_tactile_release_needs_a_grip_to_lose() -> None:
    robot = FakeRobot()
    det = make_detector("tactile_release", {"max_force": 0.3, "min_pads": 2, "debounce": 0.0},
                        robot)  # type: ignore[arg-type]
    probe = Probe(robot)  # type: ignore[arg-type]
    det.start(probe)
    robot.hand.closed = True
    assert not det.holds(probe)  # still closing, nothing felt yet: nothing lost
    robot.tactile.forces[:] = [3.0, 3.0]
    assert not det.holds(probe)
    robot.tactile.forces[:] = [3.0, 0.1]
    assert det.holds(probe)  # one pad let go
    robot.hand.closed = False
    assert not det.holds(probe)  # the hand opened on purpose


def test_finger_closure_is_a_fraction_from_open_to_closed() -> None:
    robot = FakeRobot()
    det = make_detector("finger_closure", {"closed": 0.95}, robot)  # type: ignore[arg-type]
    probe = Probe(robot)  # type: ignore[arg-type]
    robot.hand.closed = True
    robot.hand.q = np.array([0.025, 0.025])  # stopped on a 5 cm box
    assert not det.holds(probe)
    robot.hand.q = np.array([0.001, 0.001])  # closed on nothing
    assert det.holds(probe)
    robot.hand.closed = False
    assert not det.holds(probe)


def test_condition_combines_with_negate_and_can_be_forced() -> None:
    robot = FakeRobot()
    probe = Probe(robot, status=Status.RUNNING)  # type: ignore[arg-type]
    stable = Condition.from_bundle({"event": "grasp_stable", "combine": "all", "detectors": [
        {"implementation": "tactile_contact", "params": {"min_force": 1.0, "min_pads": 2}},
        {"implementation": "finger_closure", "params": {"closed": 0.95}, "negate": True}]},
        robot)  # type: ignore[arg-type]
    done = Condition.from_bundle({"event": "success", "combine": "any", "detectors": [
        {"implementation": "controller_done", "params": {}},
        {"implementation": "timer", "params": {"duration": 2.0}}]}, robot)  # type: ignore[arg-type]
    for c in (stable, done):
        c.start(probe)
    robot.hand.closed = True
    robot.hand.q = np.array([0.025, 0.025])
    robot.tactile.forces[:] = [2.0, 2.0]
    assert stable.holds(probe)
    robot.hand.q = np.zeros(2)
    assert not stable.holds(probe)  # negated finger_closure now fails
    assert not done.holds(probe)
    probe.time = 2.0
    assert done.holds(probe)  # any: the timer
    probe.time, probe.status = 0.0, Status.SUCCESS
    assert done.holds(probe)
    done.suppressed = True
    assert not done.holds(probe)
    stable.forced = True
    assert stable.holds(probe) and stable.why() == "injected"


def test_unknown_detector_is_named() -> None:
    with pytest.raises(KeyError, match="no detector implementation 'sixth_sense'"):
        make_detector("sixth_sense", {}, FakeRobot())  # type: ignore[arg-type]


# --- the world's public hooks (benches) ---------------------------------------------------------


def test_a_logged_run_replays_to_the_same_physics() -> None:
    from mpc.sim.robot.robot import Robot
    from mpc.sim.world.world import World

    bundle = compiled("grasp_and_lift.xml", "panda")
    logs: list[Any] = []
    ticks: list[int] = []

    def instrument(world: World) -> None:
        assert world.tick == 0
        logs.append(world.log_physics())
        world.add_pre_step(lambda: ticks.append(world.tick))

    trace = run(bundle, on_world=instrument)
    assert trace["outcome"] == "success"
    [log] = logs
    steps = [name for name, _, _ in log if name == "stepSimulation"]
    assert len(steps) == len(ticks) == round(trace["sim_time_s"] * 240)
    assert ticks == list(range(len(ticks)))
    assert any(name == "setJointMotorControlArray" for name, _, _ in log)
    env, _ = scenes.resolve(bundle["asm"], None)
    with World(scenes.environment(env), seed=0) as fresh:
        Robot(fresh, bundle["embodiment"]["description"], base_dir=data_dir("embodiments"))
        for name, args, kwargs in log:
            getattr(fresh.fast, name)(*args, **kwargs)
        [(obj, poses)] = trace["objects"].items()
        replayed = fresh.object_pose(obj)[0]
    assert poses["final"]["position"][2] - poses["initial"]["position"][2] > 0.05  # lifted
    assert np.allclose(replayed, poses["final"]["position"], atol=1e-5)
