"""Every bundled task on every embodiment it compiles for, run by the runner (headless, seeded).

Each case checks the outcome the FSM reports AND what happened to the objects (ground truth).
Cases that do not work yet are strict xfails with the reason, so fixing one shows up.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from mpc.asm import load
from mpc.lower import compile_asm, list_embodiments
from mpc.resources import data_dir
from mpc.sim.execution.runner import run

TASKS = sorted(p.name for p in data_dir("tasks").glob("*") if p.suffix in (".xml", ".yaml"))
KNOWN: dict[tuple[str, str], str] = {}  # (task, robot) cases that do not work yet: strict xfails


@cache
def bundle_for(task: str, target: str) -> dict[str, Any] | None:
    asm, diags = load(data_dir("tasks") / task)
    assert asm is not None, diags
    bundle, _ = compile_asm(asm, target)
    return bundle


CASES = [(t, e) for t in TASKS for e in list_embodiments()]


def params(case: tuple[str, str]) -> Any:
    marks = [pytest.mark.slow]
    if case in KNOWN:
        marks.append(pytest.mark.xfail(reason=KNOWN[case], strict=True))
    return pytest.param(*case, marks=marks, id=f"{case[0]}-{case[1]}")


def moved(trace: dict[str, Any], name: str) -> tuple[np.ndarray, np.ndarray]:
    obj = trace["objects"][name]
    return np.array(obj["initial"]["position"]), np.array(obj["final"]["position"])


def tilt_deg(quat: list[float]) -> float:
    """Angle between the object's z axis and the task frame's z axis."""
    x, y = quat[0], quat[1]
    zz = 1 - 2 * (x * x + y * y)
    return float(np.degrees(np.arccos(np.clip(zz, -1, 1))))


def place_target(bundle: dict[str, Any]) -> np.ndarray:
    """Where the object should end: the last waypoint of the state that leads to the place."""
    fsm = bundle["fsm"]
    place = next(s["name"] for s in fsm["states"] if s["primitive"] == "place")
    before = next(t["origin"] for t in fsm["transitions"] if t["destination"] == place
                  and "success" in [e["event"] for e in t["events"]])
    state = next(s for s in fsm["states"] if s["name"] == before)
    return np.array(state["params"]["waypoints"][-1]["position"][:2])


def held_object(bundle: dict[str, Any]) -> str:
    grasp = next(s for s in bundle["fsm"]["states"] if s["primitive"] == "grasp")
    return str(grasp["params"]["object"])


def check_grasp_and_lift(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
    p0, p1 = moved(trace, held_object(bundle))
    assert p1[2] - p0[2] >= 0.10, (p0, p1)


def check_pick_and_place(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
    name = held_object(bundle)
    p0, p1 = moved(trace, name)
    target = place_target(bundle)
    assert np.linalg.norm(p1[:2] - target) < 0.03, (p1, target)
    assert abs(p1[2] - p0[2]) < 0.01, (p0, p1)  # resting on the table again
    assert tilt_deg(trace["objects"][name]["final"]["orientation"]) < 10
    assert "release_object" in trace["visited"] or "release" in trace["visited"]


def check_push(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
    p0, p1 = moved(trace, "blocker")
    assert np.linalg.norm(p1[:2] - p0[:2]) >= 0.05, (p0, p1)
    push = next(s for s in bundle["asm"]["states"] if s["type"] == "push")
    along = np.array(push["path"][-1]["position"][:2]) - p0[:2]
    assert np.dot(p1[:2] - p0[:2], along) > 0  # pushed along the push path
    q0, q1 = moved(trace, "target")
    assert np.linalg.norm(q1 - q0) < 0.01  # the other object stays put


def check_slide(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
    slide = next(s for s in bundle["fsm"]["states"] if s["implementation"] == "slide")
    target = np.array(slide["params"]["target"][:2])
    p0, p1 = moved(trace, "book")
    towards = (p1[:2] - p0[:2]) @ (target - p0[:2]) / np.linalg.norm(target - p0[:2])
    assert towards >= 0.05, (p0, p1, target)
    assert np.linalg.norm(p1[:2] - target) < 0.03, (p1, target)
    assert abs(p1[2] - p0[2]) < 0.01  # slid, not lifted


CHECKS = {"grasp_and_lift": check_grasp_and_lift, "pick_and_place": check_pick_and_place,
          "pick_and_place_fig18": check_pick_and_place, "push": check_push,
          "slide": check_slide}


@pytest.mark.parametrize(("task", "target"), [params(c) for c in CASES])
def test_task_runs_on_embodiment(task: str, target: str) -> None:
    bundle = bundle_for(task, target)
    if bundle is None:
        pytest.skip(f"{task} does not compile for {target}")
    trace = run(bundle, seed=0, max_time=60.0)
    assert trace["outcome"] == "success", (trace["reason"], trace["visited"])
    assert trace["final_state"] == "success_end"
    assert trace["visited"][0] == bundle["fsm"]["initial"]
    assert len(trace["transitions"]) == len(trace["visited"]) - 1
    CHECKS[Path(task).stem](bundle, trace)


def test_every_task_compiles_somewhere() -> None:
    for task in TASKS:
        assert any(bundle_for(task, e) is not None for e in list_embodiments()), task
    assert bundle_for("slide.yaml", "melfa") is None  # no wrist F/T: slide is not mapped


# --- tasks a newcomer wrote from the README (tests/sim/tasks/), each with the goal they check ---

USER_TASKS = Path(__file__).parent / "tasks"


def lifted(name: str, dz: float = 0.10) -> Any:
    def check(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
        p0, p1 = moved(trace, name)
        assert p1[2] - p0[2] >= dz, (p0, p1)
        assert tilt_deg(trace["objects"][name]["final"]["orientation"]) < 15
    return check


def rotation_deg(q0: list[float], q1: list[float]) -> float:
    """The angle between two orientations (quaternions [x, y, z, w])."""
    dot = abs(float(np.dot(np.asarray(q0), np.asarray(q1))))
    return float(np.degrees(2.0 * np.arccos(np.clip(dot, -1.0, 1.0))))


def lifted_as_it_lay(name: str, dz: float = 0.10, turn: float = 15.0) -> Any:
    """Lifted at least `dz`, turned less than `turn` degrees from how it lay (an object lying
    on its side is tilted 90 degrees from the start)."""
    def check(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
        p0, p1 = moved(trace, name)
        assert p1[2] - p0[2] >= dz, (p0, p1)
        obj = trace["objects"][name]
        assert rotation_deg(obj["initial"]["orientation"], obj["final"]["orientation"]) < turn
    return check


def pushed_then_lifted(name: str, wall: str) -> Any:
    """The object pushed up to `wall`, then lifted 10 cm, the wall not moved."""
    def check(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
        lifted(name)(bundle, trace)
        p0, p1 = moved(trace, name)
        assert p1[0] - p0[0] > 0.1, (p0, p1)
        still(trace, wall)
    return check


def still(trace: dict[str, Any], name: str, tol: float = 0.005) -> None:
    """An obstacle (static or movable) ends where it started."""
    obstacle = trace["obstacles"][name]
    p0, p1 = (np.array(obstacle[k]["position"]) for k in ("initial", "final"))
    assert np.linalg.norm(p1 - p0) <= tol, (name, p0, p1)


def put_at(name: str, xy: tuple[float, float], tol: float, obstacles: tuple[str, ...],
           z: float | None = None) -> Any:
    """`name` put down within `tol` of `xy`, upright, at its start height (or its centre at
    `z`: put down on another support), the obstacles not moved."""
    def check(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
        p0, p1 = moved(trace, name)
        assert np.linalg.norm(p1[:2] - np.array(xy)) < tol, (p1, xy)
        assert abs(p1[2] - (p0[2] if z is None else z)) < 0.01, (p0, p1)  # resting
        assert tilt_deg(trace["objects"][name]["final"]["orientation"]) < 10
        for obstacle in obstacles:
            still(trace, obstacle)
    return check


def raised(name: str, dz: float) -> Any:
    """Lifted at least `dz` (an irregular mesh may hang tilted: no tilt bound)."""
    def check(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
        p0, p1 = moved(trace, name)
        assert p1[2] - p0[2] >= dz, (p0, p1)
    return check


def rested_at(name: str, xy: tuple[float, float], tol: float, z: float) -> Any:
    """`name` put down within `tol` of `xy` with its centre at `z` (a ball may roll: no tilt)."""
    def check(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
        _, p1 = moved(trace, name)
        assert np.linalg.norm(p1[:2] - np.array(xy)) < tol, (p1, xy)
        assert abs(p1[2] - z) < 0.01, p1
    return check


def slid_or_lost(name: str, dx: tuple[float, float], tol: float = 0.02) -> Any:
    """A slide reaches its target with the object, or says it lost it (its failure event):
    never "at target" with the object left behind (the hand's position alone said nothing)."""
    def check(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
        p0, p1 = moved(trace, name)
        target = p0[:2] + np.array(dx)
        if trace["final_state"] == "lost":
            slide = next(s for s in trace["states"] if s["primitive"] == "slide")
            assert slide["status"] == "failure" and "lost the object" in slide["notes"][-1]
            assert np.linalg.norm(p1[:2] - target) > tol, (p1, target)
            return
        assert trace["outcome"] == "success", (trace["reason"], trace["visited"])
        assert np.linalg.norm(p1[:2] - target) < tol, (p1, target)
        assert abs(p1[2] - p0[2]) < 0.01, (p0, p1)
    return check


def slid(name: str, dx: tuple[float, float], tol: float = 0.02) -> Any:
    """A slide that must arrive: the object within `tol` of where it should end, on the table."""
    def check(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
        p0, p1 = moved(trace, name)
        assert trace["outcome"] == "success", (trace["reason"], trace["visited"])
        assert np.linalg.norm(p1[:2] - (p0[:2] + np.array(dx))) < tol, (p0, p1)
        assert abs(p1[2] - p0[2]) < 0.01, (p0, p1)
    return check


def branched_then_lifted(name: str, state: str, to: str) -> Any:
    """`state` (a grasp that closes on nothing) leaves by `failure` to `to`, then `name` is
    lifted: the first strategy's failure leads to the second, not to its grasp_lost exit."""
    def check(bundle: dict[str, Any], trace: dict[str, Any]) -> None:
        [left] = [t for t in trace["transitions"] if t["origin"] == state]
        assert (left["destination"], left["events"]) == (to, ["failure"]), left
        lifted(name)(bundle, trace)
    return check


# task file -> its goal, checked on every robot the task compiles for
USER_CASES: dict[str, Any] = {
    # issue 12: a grasp entered from a stand-off closed on air on every parallel gripper
    "grasp_from_standoff.yaml": lifted("box"),
    # the BH8-282 opened fully to release: its fingers met the bin's walls ("hand did not
    # open"), and swept a fence 14 cm from the box over
    "bin.xml": put_at("box", (0.05, 0.6), 0.08 - 0.025, ("wall_n", "wall_s", "wall_e", "wall_w")),
    "over_obstacle.yaml": put_at("box", (0.04, 0.6), 0.03, ("fence",)),
    # issue 12 (a): a heavier slide slipped and still reported its target reached
    "slide_heavy.yaml": slid_or_lost("slab", (0.15, 0.0)),
    # the fingers chattered on the slab and it crept behind the hand, 2.8-5 cm short
    "slide_heavy_default_friction.yaml": slid("slab", (0.15, 0.0)),
    # the iiwa's wrist link reached into the table at the bottle's centre height: the side
    # grasp is raised until the arm clears the surface
    "side_bottle_from_mx.xml": lifted("bottle"),
    # the box pushed against a wall: the open jaws came down on the wall (a waypoint without an
    # orientation kept the hand's roll); the compiler now turns them clear (MPC506). On iiwa
    # the lift stalled 5 mm short (the jaws' gear kept the wrist motors from converging: the
    # hand releases it while squeezing); on uji F3 closed on the wall's far face and the wall
    # held the box until the lift dragged it out (the roll check follows the closing fingers)
    "push_then_grasp.yaml": pushed_then_lifted("box", "wall"),
    # grasp_lost (the fingers closed on nothing) fired while the blind grasp was still closing
    # and took its grasp_lost exit before the grasp could report `failure`; on uji it also cut
    # the robust grasp's own retries short
    "failure_branch.xml": branched_then_lifted("box", "blind_grasp", "approach"),
    # the place expected the table where the box had started, on the shelf's top: its travel
    # ended 3 cm above the table ("no support within max_distance")
    "shelf_to_table.xml": put_at("box", (0.08, 0.55), 0.03, ("shelf",), z=0.03),
    # at the 2 cm guarded stand-off the cube lay below the Panda's pads: they closed on nothing
    "small_cube.yaml": lifted("dice"),
    # the grasps aimed at the duck's URDF origin, 2.6 cm off its geometry: the parallel
    # grippers closed beside it (a mesh is now planned as its model's bounding box)
    "duck.xml": lifted("duck"),
    # the lowering took a cylinder lying on its side (roll 90) for an upright one: 5 cm high and
    # 5 cm across both ways, so the jaws closed along its 10 cm length (melfa's open jaws landed
    # on it, "waypoint 0 not reached"; the Panda's squeezed its ends, 72-79 N, never settling)
    # and the guarded stand-off was planned from its half length, 2.5 cm too high
    "lying_cylinder.yaml": lifted_as_it_lay("can"),
    # a mesh whose URDF origin was put 1.9 cm too low: planned where it was put, in the table,
    # the guarded descents met it where the physics had pushed it up (melfa 15.0 mm, panda
    # 14.8 mm short); a movable mesh's box is now planned resting on the surface. The blob
    # hangs tilted 25-28 degrees in every hand (as when put resting on the table)
    "random_urdf.yaml": raised("thing", 0.10),
    # the iiwa dropped the mug as the place began and reported success (the jaws meeting the
    # shelf read as the support): the place now fails when every pad goes quiet
    # (test_place.py); the WSG-50 now holds it (its stalled joints press with the set force)
    "shelf_mug.yaml": put_at("mug", (0.0, 0.5), 0.05, ("shelf",), z=0.103),
    # the iiwa's fingertips closed 1.5 cm above the ball's equator and squeezed it out in the
    # lift; met since the close stand-off follows the WSG-50's swinging tips (closing_tip)
    "ball_constrained.yaml": rested_at("ball", (0.05, 0.5), 0.04, 0.03),
}


# (task, robot) cases that do not work yet: strict xfails, so fixing one shows up
USER_KNOWN: dict[tuple[str, str], str] = {
}


def user_bundle(task: str, target: str) -> tuple[dict[str, Any] | None, set[str]]:
    asm, diags = load(USER_TASKS / task)
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, target)
    return bundle, {d.code.code for d in diags}


@pytest.mark.slow
@pytest.mark.parametrize(("task", "target"), [
    pytest.param(t, r, id=f"{Path(t).stem}-{r}", marks=[pytest.mark.xfail(
        reason=USER_KNOWN[(t, r)], strict=True)] if (t, r) in USER_KNOWN else [])
    for t in USER_CASES for r in list_embodiments()])
def test_user_task_meets_its_goal(task: str, target: str) -> None:
    bundle, codes = user_bundle(task, target)
    if bundle is None:
        pytest.skip(f"{task} does not compile for {target}")
    if "MPC503" in codes:
        pytest.skip(f"{target} cannot reach the approach, and the compiler says so (MPC503)")
    trace = run(bundle, seed=0, max_time=60.0)
    if Path(task).stem != "slide_heavy":  # slid_or_lost: a reported loss is a goal too
        assert trace["outcome"] == "success", (trace["reason"], trace["visited"])
    USER_CASES[task](bundle, trace)


def test_lying_cylinder_is_planned_as_it_lies() -> None:
    """A cylinder lying on its side (roll 90: axis along y) is 2 r high and 2 r across x but
    its length along y: the jaws close across x (its 5 cm, not its 10 cm), and the guarded
    stand-off is planned from its radius. Before, it was planned upright (the stand-off from
    half its length, the jaws along its length)."""
    from mpc.lower import geometry

    assert geometry.extent_along("cylinder", (0.025, 0.10), 0.0, (0, 0, 1), (90, 0, 0)) \
        == pytest.approx(0.025)
    assert geometry.horizontal_extents("cylinder", (0.025, 0.10), (90, 0, 0)) \
        == pytest.approx((0.05, 0.10))
    # a box tipped onto its side: its 10 cm height now lies along y
    assert geometry.extent_along("box", (0.02, 0.04, 0.10), 0.0, (0, 1, 0), (90, 0, 0)) \
        == pytest.approx(0.05)
    for target in list_embodiments():
        bundle, _ = user_bundle("lying_cylinder.yaml", target)
        assert bundle is not None
        states = {s["name"]: s for s in bundle["fsm"]["states"]}
        [wp] = states["preshape"]["params"]["waypoints"]
        hand = bundle["embodiment"]["description"]["hand"]
        axis = np.asarray(hand.get("closing_axis") or (0.0, 1.0, 0.0), float)
        x, y, z, w = wp["orientation"]
        rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        closing = rot @ axis
        assert abs(closing[0]) > 0.99, (target, closing)  # across the can, not along it
        # the tool stands below the can's top plus the hand's reach (not half its length up)
        assert wp["position"][2] < 0.025 + 0.05, (target, wp["position"])


def test_a_mesh_put_into_the_table_is_planned_resting_on_it() -> None:
    """random_urdfs/012's geometry reaches 4.9 cm below its URDF origin: put at z 0.03 it starts
    1.9 cm into the table and the physics pushes it up to rest there. The plan is the one for
    the blob put resting on the table (its origin at z 0.0492): before, the preshape aimed
    1.9 cm lower and the guarded descents met the blob 15 mm above their waypoint."""
    from mpc.lower import reach

    centre, size = reach.mesh_box("random_urdfs/012/012.urdf", 1.0, (0.2, 0.6, 0.03), (0, 0, 0))
    resting = 0.03 - (centre[2] - size[2] / 2)  # the origin height at which its bottom is z 0
    from mpc.asm import read_bytes

    # the task file stands the blob resting (the run refuses it 17 mm deep: MPC705)
    text = (USER_TASKS / "random_urdf.yaml").read_text()
    given = re.search(r"position: \[0\.2, 0\.6, ([0-9.]+)\]", text)
    assert given and float(given.group(1)) == pytest.approx(resting, abs=2e-4), (given, resting)
    sunk = text.replace(given.group(0), "position: [0.2, 0.6, 0.03]")
    asm, _ = read_bytes(sunk.encode(), "random_urdf.yaml")
    raised_asm, _ = read_bytes(text.encode(), "random_urdf.yaml")
    assert asm is not None and raised_asm is not None
    compiled = 0
    for target in list_embodiments():
        low, _ = compile_asm(asm, target)
        up, _ = compile_asm(raised_asm, target)
        if low is None or up is None:  # too wide for the Melfa's and the Panda's jaws (MPC350)
            assert low is None and up is None, target
            continue
        compiled += 1
        wp = {s["name"]: (s["params"] or {}).get("waypoints") for s in low["fsm"]["states"]}
        wq = {s["name"]: (s["params"] or {}).get("waypoints") for s in up["fsm"]["states"]}
        assert wp["preshape"][0]["position"] == pytest.approx(wq["preshape"][0]["position"],
                                                              abs=2e-4)
    assert compiled >= 2
