"""Simulation core: World, Robot, kinematics, sensors and hands (headless, seeded, fast)."""

from __future__ import annotations

import subprocess
import sys
from typing import Any

import numpy as np
import pytest
from support import Pusher

from mpc.lower import list_embodiments
from mpc.lower.embodiment import controller_params, description
from mpc.sim.execution.controllers.base import CONTROLLERS, Context, Status, make_controller
from mpc.sim.robot.hands import ParallelHand, make_hand
from mpc.sim.robot.robot import Robot, quat_to_matrix
from mpc.sim.world.world import World, pb

BOX = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.10], "mass": 0.15,
       "position": [0.2, 0.6, 0.05]}
SCENE = {"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0},
         "objects": [BOX],
         "obstacles": [{"name": "wall", "shape": "box", "size": [0.02, 0.3, 0.1],
                        "position": [0.6, 0.6, 0.05]}]}
ARMS = [n for n in list_embodiments() if description(n)["hand"]["kind"] == "parallel"]


@pytest.fixture(params=ARMS)
def rig(request: pytest.FixtureRequest) -> Any:
    world = World(SCENE, seed=3)
    robot = Robot(world, description(request.param))
    yield world, robot
    world.close()


def test_import_prints_nothing_on_stdout() -> None:
    code = "import mpc.sim.world.world, mpc.sim.robot.robot; w = mpc.sim.world.world.World(); w.close()"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout == ""


def test_world_builds_scene_and_settles() -> None:
    with World(SCENE, seed=0) as world:
        assert set(world.objects) == {"box"} and set(world.obstacles) == {"wall"}
        for _ in range(240):
            world.step()
        pos, _ = world.object_pose("box")
        assert world.time == pytest.approx(1.0)
        assert np.allclose(pos, [0.2, 0.6, 0.05], atol=2e-3)
        assert np.allclose(world.object_pose("wall")[0], [0.6, 0.6, 0.05])
        with pytest.raises(KeyError):
            world.object_pose("nothing")


def test_world_accepts_asm_data_and_other_shapes() -> None:
    env = {"objects": [
        {"name": "can", "shape": "cylinder", "size": [0.03, 0.1], "mass": 0.2,
         "position": [0.1, 0.5, 0.05]},
        {"name": "ball", "shape": "sphere", "size": [0.03], "mass": 0.1,
         "position": [0.3, 0.5, 0.03]},
        {"name": "duck", "shape": "mesh", "mesh": "duck_vhacd.urdf", "mass": 0.1,
         "position": [0.0, 0.7, 0.05]}]}
    with World({"statemachine": {"environment": env}}, seed=0) as world:
        assert set(world.objects) == {"can", "ball", "duck"}
        assert world.table_id is not None


def _trajectory(seed: int) -> np.ndarray:
    world = World(SCENE, seed=seed)
    robot = Robot(world, description("panda"))
    out = []
    for k in range(120):
        robot.set_tool_velocity([0.0, 0.05, -0.05], [0.0, 0.0, 0.0])
        world.step()
        if k % 30 == 0:
            out.append(np.concatenate([robot.joint_positions(), robot.wrist_wrench()]))
    world.close()
    return np.array(out)


def test_simulation_is_deterministic() -> None:
    assert np.array_equal(_trajectory(1), _trajectory(1))


def test_robot_resolves_names_and_starts_at_home(rig: Any) -> None:
    world, robot = rig
    assert len(robot.arm) == len(robot.description["arm"]["joints"])
    assert np.allclose(robot.joint_positions(), robot.home, atol=1e-6)
    pos, orn = robot.tool_pose()
    assert np.allclose(pos, [0.2, 0.45, 0.35], atol=2e-3)
    assert quat_to_matrix(orn)[:, 2] == pytest.approx([0, 0, -1], abs=1e-3)
    for _ in range(240):
        world.step()
    assert np.allclose(robot.tool_pose()[0], pos, atol=2e-3)  # holds against gravity
    with pytest.raises(KeyError):
        robot.joint_index("no_such_joint")


def test_panda_loads_its_meshes() -> None:
    with World(seed=0) as world:
        robot = Robot(world, description("panda"))
        shapes = world.client.getCollisionShapeData(robot.id, robot.link_index("panda_link4"))
        assert shapes and shapes[0][2] == pb.GEOM_MESH
        visuals = world.client.getVisualShapeData(robot.id)
        assert any(b"franka_panda/meshes" in v[4] for v in visuals)


def test_kinematic_model_matches_pybullet_and_ik_round_trips(rig: Any) -> None:
    _, robot = rig
    target = np.array([0.25, 0.62, 0.12])
    orn = np.array(pb.getQuaternionFromEuler([np.pi, 0.0, np.pi / 2]))
    q = robot.ik(target, orn)
    assert q is not None
    robot.reset(q)
    pos, got = robot.tool_pose()
    assert np.allclose(pos, target, atol=1e-4)
    assert abs(float(orn @ got)) == pytest.approx(1.0, abs=1e-6)
    fk, _ = robot.chain.forward(q)
    assert np.allclose(fk[:3, 3], pos, atol=1e-6)
    assert robot.ik([3.0, 3.0, 3.0], orn) is None  # out of reach


def test_tool_velocity_moves_along_the_commanded_line(rig: Any) -> None:
    world, robot = rig
    p0, _ = robot.tool_pose()
    for _ in range(120):
        robot.set_tool_velocity([0.05, 0.0, 0.0], [0.0, 0.0, 0.0])
        world.step()
    d = robot.tool_pose()[0] - p0
    assert d[0] == pytest.approx(0.025, abs=3e-3)
    assert abs(d[1]) < 2e-3 and abs(d[2]) < 2e-3


def test_wrist_ft_reads_an_external_force_in_tool_axes() -> None:
    with World(seed=0) as world:
        robot = Robot(world, description("panda"))
        for _ in range(60):
            world.step()
        robot.hold_position()
        robot.tare()
        hand = robot.joint_index("panda_ft_joint")
        Pusher(world, robot.id, hand, world.client.getLinkState(robot.id, hand)[0], [0, 5.0, 0])
        for _ in range(120):
            world.step()
        wrench = robot.wrist_wrench()
        rot = quat_to_matrix(robot.tool_pose()[1])
        assert wrench[:3] == pytest.approx(rot.T @ [0, 5.0, 0], abs=0.3)


def test_hand_shapes_and_pads(rig: Any) -> None:
    world, robot = rig
    hand = robot.hand
    assert isinstance(hand, ParallelHand) and not hand.closed
    assert np.allclose(hand.finger_positions(), hand.shape_targets("open"), atol=1e-3)
    assert hand.resolve_shape("pinch_grasp") == "parallel"
    hand.close(0.05, 5.0)
    for _ in range(480):  # 2 s at 0.05 m/s: the longest stroke (the WSG-50's 6 cm per finger)
        world.step()
    assert hand.closed and hand.is_fully_closed()
    assert all(f == 0.0 for f in robot.pad_forces().values())
    with pytest.raises(KeyError):
        hand.command_shape("no_such_shape")
    with pytest.raises(ValueError):
        make_hand(robot, {"kind": "tentacle"})


def test_controller_registry() -> None:
    ctl = make_controller("transport", controller_params("melfa", "transport", {"waypoints": []}))
    assert "transport" in CONTROLLERS and ctl.name == "transport"
    with pytest.raises(KeyError):
        make_controller("no_such_controller", {})
    with World(seed=0) as world:
        robot = Robot(world, description("melfa"))
        ctx = Context(robot=robot, time=world.time, dt=world.dt)
        assert ctl.tick(ctx) is Status.SUCCESS  # nothing to do
        assert ctl.ended and ctl.tick(ctx) is Status.SUCCESS  # the final status


def test_wrist_ft_compensates_the_hand_weight_as_it_turns() -> None:
    with World(seed=0) as world:
        robot = Robot(world, description("panda"))
        for k in range(300):
            if k < 200:
                robot.set_tool_velocity([0.0, 0.0, 0.0], [0.6 * min(1.0, k / 40), 0.0, 0.0])
            else:
                robot.hold_position()
            world.step()
        tilt = quat_to_matrix(robot.tool_pose()[1])[:, 2]
        assert tilt[2] > -0.93  # the hand turned by more than 20 degrees
        assert np.linalg.norm(robot.wrist_wrench()[:3]) < 0.5  # untared, still near zero


def _noisy_pads(seed: int) -> list[float]:
    desc = description("melfa")
    desc["sensors"]["tactile"] = {**desc["sensors"]["tactile"], "noise": 0.2, "threshold": 0.0}
    with World(seed=seed) as world:
        robot = Robot(world, desc)
        out = []
        for _ in range(5):
            world.step()
            out.extend(robot.pad_forces().values())
        return out


def test_sensor_noise_is_seeded() -> None:
    assert _noisy_pads(4) == _noisy_pads(4)
    assert _noisy_pads(4) != _noisy_pads(5)
    assert any(f != 0.0 for f in _noisy_pads(4))


def test_a_second_robot_reuses_the_pregrasp_table_the_first_computed() -> None:
    """The table is the hand's forward kinematics: the cached one equals a fresh tabulation, and
    building the second robot leaves its fingers where a fresh model has them."""
    desc = description("uji")
    tables = []
    for _ in range(2):
        with World(SCENE, seed=3) as world:
            robot = Robot(world, desc)
            fingers = robot.hand.finger_positions().copy()
            fresh = robot.hand._tabulate_openings(24)
            assert np.array_equal(robot.hand.finger_positions(), fingers)
            tables.append(robot.hand._openings)
            for name, (s, widths) in fresh.items():
                assert np.array_equal(robot.hand._openings[name][0], s)
                assert np.array_equal(robot.hand._openings[name][1], widths)
    assert tables[0] is tables[1] and tables[0]
    assert not next(iter(tables[0].values()))[1].flags.writeable



def test_contacts_are_read_once_a_step_and_a_new_contact_is_seen_after_the_step() -> None:
    """Robot.contacts caches the step's contact points (shared by the pads and the wrist
    sensor): an object put on a pad is not felt until the physics steps, then it is, and the
    points by link are what pybullet's per-link query answers, in its order."""
    with World(SCENE, seed=0) as world:
        robot = Robot(world, description("panda"))
        for _ in range(10):
            world.step()
        pad = robot.tactile.links[0]
        before = robot.contacts()
        assert robot.contacts() is before and pad not in robot.contacts_by_link()
        centre = robot.link_pose(pad)[0]
        world.add_body({"name": "pebble", "shape": "box", "size": [0.01, 0.01, 0.01],
                        "mass": 0.02, "position": centre.tolist()})
        assert robot.contacts() is before  # no step yet: pybullet has not looked either
        world.step()
        on_pad = robot.contacts_by_link().get(pad, [])
        assert on_pad and on_pad == list(world.client.getContactPoints(robot.id, -1, pad))
        world.step()  # a new point carries its first impulse from the next step's solver
        assert robot.tactile.forces()[robot.tactile.names[0]] > 0.0
        for link, points in robot.contacts_by_link().items():
            assert points == list(world.client.getContactPoints(bodyA=robot.id, linkIndexA=link))


def test_link_states_are_read_once_a_tick_in_one_pass() -> None:
    """Robot.link_state(s) keep this tick's forward kinematics: the numbers of pybullet's own
    per-link query, bit for bit; a step or `invalidate` (after a reset) reads them anew."""
    with World(SCENE, seed=0) as world:
        robot = Robot(world, description("uji"))
        robot.hand.command_shape("closed")
        for _ in range(30):
            world.step()
        links = list(range(world.client.getNumJoints(robot.id)))
        read = robot.link_states(links)
        assert [robot.link_state(k) for k in links] == read
        for k in links:
            assert read[k] == world.client.getLinkState(robot.id, k, computeForwardKinematics=1)
        world.step()
        moved = robot.link_state(robot.tool_link)
        assert moved == world.client.getLinkState(robot.id, robot.tool_link,
                                                  computeForwardKinematics=1)
        finger = robot.hand.fingers[0].proximal
        before = robot.link_state(finger + 1)
        world.client.resetJointState(robot.id, finger, 0.5)
        assert robot.link_state(finger + 1) == before  # cached until told
        robot.invalidate()
        assert robot.link_state(finger + 1) != before
        assert robot.tool_rotation() == pytest.approx(quat_to_matrix(robot.tool_pose()[1]))
