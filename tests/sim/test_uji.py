"""UJI embodiment: PA10-7C model, three-finger hand, robust grasp, naive grasp and slide."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from mpc.asm.defaults import environment_or_default
from mpc.asm.read import load
from mpc.lower import compile_asm
from mpc.lower.embodiment import controller_params, description
from mpc.lower.params import PREGRASP_MARGIN
from mpc.resources import data_dir
from mpc.sim.execution.controllers.base import Status
from mpc.sim.execution.sequence import idle, run_sequence
from mpc.sim.robot.robot import Robot, quat_to_matrix
from mpc.sim.world.world import World

BOX = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.10], "mass": 0.15,
       "position": [0.2, 0.6, 0.05], "orientation": [0, 0, 0], "approach": [0, 0, -1]}
FLAT = {"name": "box", "shape": "box", "size": [0.08, 0.08, 0.04], "mass": 0.15,
        "position": [0.2, 0.55, 0.02], "orientation": [0, 0, 0]}
TABLE = {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0}
DOWN = [1.0, 0.0, 0.0, 0.0]  # tool z down, tool x along task +x
ABOVE = 0.25                 # tool 15 cm above the box top
Step = tuple[str, dict[str, Any]]


def uji() -> dict[str, Any]:
    return description("uji")


def rig(objects: list[dict[str, Any]]) -> tuple[World, Robot]:
    world = World({"surface": TABLE, "objects": objects}, seed=0)
    return world, Robot(world, uji())


def run(world: World, robot: Robot, steps: list[Any], log: list[str],
        max_time: float = 40.0) -> list[Status]:
    """Run (controller, overrides) steps: uji's catalogue parameters, overridden."""
    concrete = [(ctl, controller_params("uji", ctl, params)) for ctl, params in steps]
    return run_sequence(world, robot, concrete, log, max_time)


PREGRASP = 0.05 + 2 * PREGRASP_MARGIN   # the box's width plus the factory's margin a side


def estimate() -> dict[str, Any]:
    return {"object": "box", "pregrasp_size": PREGRASP,
            "object_pose_estimate": {"position": BOX["position"], "orientation": [0, 0, 0, 1]}}


def approach(dx: float = 0.0, z: float = ABOVE, shape: str = "open") -> Step:
    x, y, _ = BOX["position"]
    return ("transport", {**estimate(), "mode": "free", "hand_shape": shape, "max_velocity": 0.3,
                          "waypoints": [{"position": [x + dx, y, z], "orientation": DOWN}]})


def lift() -> Step:
    return ("transport", {"mode": "guarded", "hold": True, "max_velocity": 0.15,
                          "waypoints": [{"position": [0.2, 0.6, 0.25], "orientation": None}]})


def robust(**params: Any) -> Step:
    return ("robust_grasp", {**estimate(), "hand_shape": "cylindrical", **params})


# -- model -------------------------------------------------------------------------------------
def test_model_dimensions_limits_and_frames() -> None:
    world, robot = rig([])
    c = world.client
    robot.reset(np.zeros(7))
    z = {n: robot.link_pose(robot.link_index(n))[0][2] for n in ("link2", "link4", "link6",
                                                                "flange", "hand_base", "tool")}
    assert z["link2"] == pytest.approx(0.315)            # base to shoulder
    assert z["link4"] - z["link2"] == pytest.approx(0.450)
    assert z["link6"] - z["link4"] == pytest.approx(0.500)
    assert z["flange"] - z["link6"] == pytest.approx(0.080)
    ft = c.getJointInfo(robot.id, robot.joint_index("ft_sensor_joint"))
    assert ft[2] == c.JOINT_FIXED and ft[12].decode() == "hand_base"
    assert c.getJointInfo(robot.id, ft[16])[12].decode() == "flange"
    limits = {n: c.getJointInfo(robot.id, robot.joint_index(n))[8:10] for n in robot.hand.names}
    assert limits["finger_spread_joint"] == pytest.approx((0, np.pi), abs=1e-3)
    assert limits["finger1_proximal_joint"] == pytest.approx((0, np.radians(140)), abs=1e-3)
    assert limits["finger3_distal_joint"] == pytest.approx((0, np.radians(48)), abs=1e-3)
    world.close()


def set_fingers(robot: Robot, proximal: float, distal: float) -> None:
    for k in (1, 2, 3):
        robot.client.resetJointState(robot.id, robot.joint_index(f"finger{k}_proximal_joint"),
                                     proximal)
        robot.client.resetJointState(robot.id, robot.joint_index(f"finger{k}_distal_joint"), distal)
    robot.invalidate()


def finger_points(robot: Robot) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Per finger: the pad face centre (2 mm inside the 4 mm pad along its +x) and the fingertip
    (the distal link's far end, 50 mm along its z), from the loaded model's link poses."""
    faces, tips = [], []
    for k in (1, 2, 3):
        pos, quat = robot.link_pose(robot.link_index(f"finger{k}_tip"))
        faces.append(pos + quat_to_matrix(quat)[:, 0] * 0.002)
        pos, quat = robot.link_pose(robot.link_index(f"finger{k}_distal"))
        tips.append(pos + quat_to_matrix(quat)[:, 2] * 0.050)
    return faces, tips


def test_hand_is_a_barrett_bh8_282() -> None:
    """The BH8-282's geometry (hardware.md): proximal zero in the palm plane, fully open about
    30 cm tip to tip, with the pads vertical about 19 cm between opposing pads."""
    world, robot = rig([])
    robot.reset(robot.home)
    z_tool = quat_to_matrix(robot.tool_pose()[1])[:, 2]
    palm = robot.link_pose(robot.link_index("hand_base"))[0]
    set_fingers(robot, 0.0, 0.0)
    faces, tips = finger_points(robot)
    f12 = (tips[0] + tips[1]) / 2
    assert np.linalg.norm(tips[2] - f12) == pytest.approx(0.30, abs=0.015)     # tip to tip
    for k, tip in enumerate(tips, 1):   # proximal links in the palm plane, 10 mm above its face
        knuckle = robot.link_pose(robot.link_index(f"finger{k}_distal"))[0]
        assert z_tool @ (knuckle - palm) == pytest.approx(0.095, abs=1e-4)
        assert z_tool @ (tip - knuckle) == pytest.approx(0.05 * np.sin(np.radians(42)), abs=1e-4)
    vertical = np.radians(90 - 42) / (1 + 48 / 140)   # proximal + coupled distal + 42 deg bend
    set_fingers(robot, vertical, vertical * 48 / 140)
    faces, tips = finger_points(robot)
    assert np.linalg.norm(faces[2] - (faces[0] + faces[1]) / 2) == pytest.approx(0.19, abs=0.01)
    for k in (1, 2, 3):
        normal = quat_to_matrix(robot.link_pose(robot.link_index(f"finger{k}_tip"))[1])[:, 0]
        assert abs(normal @ z_tool) < 1e-3                                   # pads vertical
    assert all(z_tool @ (tip - palm) > 0.15 for tip in tips)   # tool z points out of the palm
    hand = [robot.link_index(n) for n in ("hand_base", "finger1_knuckle", "finger2_knuckle")]
    hand += [robot.link_index(f"finger{k}_{part}") for k in (1, 2, 3)
             for part in ("proximal", "distal", "tip")]
    mass = sum(world.client.getDynamicsInfo(robot.id, link)[0] for link in hand)
    palm_mass = world.client.getDynamicsInfo(robot.id, hand[0])[0]
    assert palm_mass == pytest.approx(0.59) and 0.9 < mass < 1.3   # BH8-282: about 1.2 kg
    world.close()


def test_home_and_workspace_are_reachable_pointing_down() -> None:
    world, robot = rig([])
    pos, quat = robot.tool_pose()
    assert pos == pytest.approx([0.2, 0.5, 0.35], abs=0.005)
    assert quat_to_matrix(quat)[:, 2] == pytest.approx([0, 0, -1], abs=5e-3)
    ws = uji()["workspace"]
    for corner in np.array(np.meshgrid(*zip(ws["min"], ws["max"], strict=True))).T.reshape(-1, 3):
        assert robot.ik(corner, DOWN) is not None, corner
    world.close()


def test_hand_forms_every_shape_and_stops_fingers_at_contact() -> None:
    world, robot = rig([])
    hand = robot.hand
    for name in ("spherical_preshape", "hook", "pinch_grasp_preshape", "open"):
        hand.command_shape(name)
        idle(world, 2.5)
        assert hand.finger_positions() == pytest.approx(hand.shapes[name], abs=0.03), name
        assert not hand.closed
    hand.command_shape("cylindrical")            # a grasp shape closes; nothing to stop it
    idle(world, 4.0)
    assert hand.closed and hand.is_fully_closed() and hand.finger_modes() == ["stopped"] * 3
    assert hand.finger_contacts() == [False, False, False]
    world.close()


# -- robust grasp (Fig. 4) ------------------------------------------------------------------------
def lift_and_hold(world: World, robot: Robot, dx: float, log: list[str]) -> None:
    statuses = run(world, robot, [approach(dx), robust(), lift()], log)
    assert statuses == [Status.SUCCESS] * 3, log
    z_lifted = world.object_pose("box")[0][2]
    assert z_lifted >= 0.05 + 0.10
    idle(world, 1.0)
    assert world.object_pose("box")[0][2] == pytest.approx(z_lifted, abs=0.005)
    assert sum(f > 2.0 for f in robot.pad_forces().values()) >= 2   # held by the fingertips
    assert world.client.getNumConstraints() == 0                     # friction only


def test_robust_grasp_lifts_the_box_and_holds_it_by_friction() -> None:
    world, robot = rig([BOX])
    log: list[str] = []
    lift_and_hold(world, robot, 0.0, log)
    assert any("contact centred" in line for line in log)
    assert any("grasp stable" in line for line in log)
    world.close()


@pytest.mark.parametrize("dx", [0.03, -0.03])
def test_robust_grasp_aligns_an_offset_approach(dx: float) -> None:
    world, robot = rig([BOX])
    log: list[str] = []
    lift_and_hold(world, robot, dx, log)
    corrections = [line for line in log if "off-centre" in line]
    assert corrections, log
    assert all(("moving -x" if dx > 0 else "moving +x") in line for line in corrections)
    world.close()


def test_robust_grasp_without_object_fails() -> None:
    world, robot = rig([])
    log: list[str] = []
    statuses = run(world, robot, [approach(), robust()], log)
    assert statuses == [Status.SUCCESS, Status.FAILURE], log
    assert "closed on nothing" in log[-1]
    # every finger stopped without a pad contact: F3 at its closed limit, F1 and F2 (whose bent
    # distal links reach the table while Eq. 2 keeps the light contact) a little short of it
    hand = robot.hand
    assert hand.closed and hand.settled() and hand.finger_contacts() == [False] * 3
    assert min(hand.finger_positions()[[1, 3, 5]]) > np.radians(120)
    world.close()


def test_robust_grasp_is_deterministic() -> None:
    poses = []
    for _ in range(2):
        world, robot = rig([BOX])
        log: list[str] = []
        assert run(world, robot, [approach(0.03), robust()], log)[-1] is Status.SUCCESS
        poses.append((np.concatenate(world.object_pose("box")), robot.joint_positions(), log))
        world.close()
    assert np.array_equal(poses[0][0], poses[1][0])
    assert np.array_equal(poses[0][1], poses[1][1])
    assert poses[0][2] == poses[1][2]


# -- naive grasp (Sec. 5.1) --------------------------------------------------------------------
@pytest.mark.parametrize(("dx", "expected"), [(0.0, Status.SUCCESS), (0.03, Status.FAILURE)])
def test_naive_grasp_needs_a_good_approach(dx: float, expected: Status) -> None:
    world, robot = rig([BOX])
    log: list[str] = []
    steps = [approach(dx, z=0.14), ("naive_grasp", {**estimate(), "hand_shape": "cylindrical",
                                                     "approach_to": None})]
    assert run(world, robot, steps, log) == [Status.SUCCESS, expected], log
    world.close()


# -- slide (Eq. 6) -------------------------------------------------------------------------------
def test_slide_presses_and_drags_the_box_to_the_target() -> None:
    world, robot = rig([FLAT])
    log: list[str] = []
    x, y, z = FLAT["position"]
    target = [x, y + 0.10, z]
    # the hook's pressing faces (the bent distal links' backs) are at the tool point: start
    # 1 cm above the box's top
    top = z + FLAT["size"][2] / 2
    steps = [("transport", {"mode": "free", "hand_shape": "hook", "max_velocity": 0.3,
                            "waypoints": [{"position": [x, y, top + 0.01], "orientation": DOWN}]}),
             ("slide", {"object": "box", "target": target, "force_min": 6.0, "force_max": 12.0,
                        "object_pose_estimate": {"position": FLAT["position"],
                                                 "orientation": [0, 0, 0, 1]},
                        # the factory's estimate of the drag (mpc.lower.params._drag_estimate)
                        "object_weight": FLAT["mass"] * 9.81, "drag_friction": 0.8 * 0.8,
                        "grip_friction": 1.2 * 0.8,  # uji's pad_friction x the box's
                        "drop_limit": FLAT["size"][2] / 2})]
    assert run(world, robot, steps, log) == [Status.SUCCESS] * 2, log
    assert any("pressing with" in line for line in log)
    pos, orn = world.object_pose("box")
    assert np.linalg.norm(pos[:2] - np.asarray(target[:2])) < 0.03
    assert pos[1] - y > 0.07 and abs(orn[3]) == pytest.approx(1.0, abs=1e-3)  # slid, not tipped
    world.close()


# -- compiled tasks ------------------------------------------------------------------------------
def follow_success(world: World, robot: Robot, fsm: dict[str, Any], log: list[str]) -> str:
    """Run the FSM's states, taking the transition that includes `success` (no detectors)."""
    states = {s["name"]: s for s in fsm["states"]}
    name = fsm["initial"]
    while states[name]["terminal"] is None:
        s = states[name]
        if run(world, robot, [(s["implementation"], s["params"])], log) != [Status.SUCCESS]:
            return name
        name = next(t["destination"] for t in fsm["transitions"] if t["origin"] == name
                    and "success" in [e["event"] for e in t["events"]])
    return name


@pytest.mark.parametrize("task", ["grasp_and_lift.yaml", "slide.yaml"])
def test_compiled_task_runs_on_uji(task: str) -> None:
    asm, diags = load(data_dir("tasks") / task)
    assert asm is not None, diags
    bundle, diags = compile_asm(asm, "uji")
    assert bundle is not None, diags
    env = environment_or_default(bundle["asm"])
    world = World(env, seed=0)
    robot = Robot(world, uji())
    log: list[str] = []
    assert follow_success(world, robot, bundle["fsm"], log) == "success_end", log
    obj = env["objects"][0]
    pos = world.object_pose(obj["name"])[0]
    if task == "slide.yaml":
        goal = next(s for s in bundle["fsm"]["states"] if s["implementation"] == "slide")
        assert np.linalg.norm(pos[:2] - np.asarray(goal["params"]["target"][:2])) < 0.03
    else:
        assert pos[2] > obj["position"][2] + 0.10          # lifted and still held
    world.close()
