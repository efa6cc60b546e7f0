"""Hands as data: closing directions from the shapes, couplings (declared and URDF <mimic>),
linkage loops, the lever force model, an actuated subset, and the tool frame as link + offset."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pybullet_data
import pytest

from mpc.lower.embodiment import description
from mpc.resources import data_dir
from mpc.sim.robot.hands import ParallelHand, make_hand
from mpc.sim.robot.robot import Robot, quat_to_matrix
from mpc.sim.robot.urdf import mimic_joints
from mpc.sim.world.world import World, pb


@pytest.fixture
def iiwa() -> Iterator[Robot]:
    world = World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0},
                   "objects": []}, seed=0)
    yield Robot(world, description("iiwa"))
    world.close()


def steps(robot: Robot, seconds: float) -> None:
    for _ in range(int(seconds / robot.world.dt)):
        robot.world.step()


def test_closing_directions_come_from_the_shapes(iiwa: Robot) -> None:
    hand = iiwa.hand
    assert isinstance(hand, ParallelHand)
    assert [hand.names[k] for k in hand.actuated_cols] == ["base_left_finger_joint",
                                                           "base_right_finger_joint"]
    assert hand.direction.tolist() == [1.0, -1.0]        # open -0.3 -> closed 0, 0.3 -> 0
    assert [hand.names[k] for k in hand.held_cols] == ["left_base_tip_joint",
                                                       "right_base_tip_joint"]
    data = description("iiwa")["hand"]
    flipped = {**data, "shapes": {k: [-v for v in q] for k, q in data["shapes"].items()}}
    assert make_hand(iiwa, flipped).direction.tolist() == [-1.0, 1.0]
    same = {**data, "shapes": {**data["shapes"], "closed": data["shapes"]["open"]}}
    with pytest.raises(ValueError, match="no closing direction"):
        make_hand(iiwa, same)


def test_the_declared_coupling_gears_the_fingers(iiwa: Robot) -> None:
    hand = iiwa.hand
    left, right = (iiwa.dof([iiwa.joint_index(n)])[0]
                   for n in ("base_left_finger_joint", "base_right_finger_joint"))
    # drive only the left finger: the gear constraint moves the right one, mirrored
    iiwa.client.setJointMotorControl2(iiwa.id, iiwa.joint_index("base_right_finger_joint"),
                                      pb.VELOCITY_CONTROL, targetVelocity=0, force=0)
    iiwa.client.setJointMotorControl2(iiwa.id, iiwa.joint_index("base_left_finger_joint"),
                                      pb.POSITION_CONTROL, targetPosition=-0.1, force=10)
    steps(iiwa, 1.0)
    q = iiwa.q_all
    assert q[left] == pytest.approx(-0.1, abs=0.01)
    assert q[right] == pytest.approx(-q[left], abs=0.01)
    assert len(hand.couplings) == 1


def test_a_coupling_with_an_offset(iiwa: Robot) -> None:
    """q_joint = ratio * q_follows + offset (a URDF <mimic> may carry an offset): the coupled
    finger stands `offset` farther with it than without (the same sag under gravity in both)."""
    data = description("iiwa")["hand"]
    left, right = (iiwa.joint_index(n) for n in ("base_left_finger_joint",
                                                  "base_right_finger_joint"))
    old = iiwa.hand.couplings
    held = []
    for offset in (0.0, 0.05):
        for cid in old:
            iiwa.client.removeConstraint(cid)
        hand = make_hand(iiwa, {**data, "couplings": [
            {"joint": "base_right_finger_joint", "follows": "base_left_finger_joint",
             "ratio": -2.0, "offset": offset}]})
        old = hand.couplings
        iiwa.client.setJointMotorControl2(iiwa.id, right, pb.VELOCITY_CONTROL, force=0)
        iiwa.client.setJointMotorControl2(iiwa.id, left, pb.POSITION_CONTROL,
                                          targetPosition=-0.05, force=10)
        steps(iiwa, 2.0)
        held.append([iiwa.client.getJointState(iiwa.id, j)[0] for j in (left, right)])
    assert held[0][0] == pytest.approx(-0.05, abs=0.002) == held[1][0]
    assert held[0][1] == pytest.approx(0.1, abs=0.015)   # -2 x -0.05
    assert held[1][1] - held[0][1] == pytest.approx(0.05, abs=0.003)


def test_closing_meets_in_the_middle_and_reports_fully_closed(iiwa: Robot) -> None:
    hand = iiwa.hand
    hand.close(0.05, 5.0)
    assert not hand.is_fully_closed()
    steps(iiwa, 2.0)
    assert hand.is_fully_closed()
    q = hand.finger_positions()
    assert q[0] == pytest.approx(0.0, abs=0.01) and q[2] == pytest.approx(0.0, abs=0.01)


def test_the_force_model_goes_through_the_levers(iiwa: Robot) -> None:
    hand = iiwa.hand
    assert hand.levers.tolist() == [0.2, 0.2]            # declared (m)
    data = description("iiwa")["hand"]
    measured = make_hand(iiwa, {k: v for k, v in data.items() if k != "levers"}).levers
    assert np.all((measured > 0.1) & (measured < 0.25))  # axis to the fingertip's centre of mass
    hand.close(0.05, 10.0)
    steps(iiwa, 2.0)  # closed on nothing: both motors push at their limit, 10 N x 0.2 m
    left, right = (iiwa.client.getJointState(iiwa.id, int(hand.joints[k]))[3]
                   for k in hand.actuated_cols)
    assert abs(left) == pytest.approx(2.0, abs=0.05) and abs(right) == pytest.approx(2.0, abs=0.05)


def test_urdf_mimic_joints_become_couplings() -> None:
    panda = data_dir("embodiments") / "models" / "panda.urdf"
    assert mimic_joints(panda) == [{"joint": "panda_finger_joint2", "follows": "panda_finger_joint1",
                                    "ratio": 1.0, "offset": 0.0}]
    with World(seed=0) as world:
        robot = Robot(world, description("panda"))
        data = description("panda")["hand"]
        assert len(robot.hand.couplings) == 1
        assert len(make_hand(robot, {**data, "follow_mimic": False, "couplings": []}).couplings) == 0


def test_a_loop_is_a_point_constraint(iiwa: Robot) -> None:
    data: dict[str, Any] = description("iiwa")["hand"]
    loop = {"parent": "left_finger_tip", "child": "right_finger_tip",
            "parent_xyz": [0, 0, 0.03], "child_xyz": [0, 0, 0.03]}
    hand = make_hand(iiwa, {**data, "loops": [loop]})
    [cid] = hand.loops
    info = iiwa.client.getConstraintInfo(cid)
    assert info[4] == pb.JOINT_POINT2POINT
    assert (info[1], info[3]) == (iiwa.link_index("left_finger_tip"),
                                  iiwa.link_index("right_finger_tip"))


def test_the_tool_frame_is_a_link_plus_an_offset(iiwa: Robot) -> None:
    link = iiwa.link_pose(iiwa.link_index("wsg50_base_link"))
    pos, orn = iiwa.tool_pose()
    offset = description("iiwa")["arm"]["tool"]["xyz"]
    assert pos == pytest.approx(link[0] + quat_to_matrix(link[1]) @ offset, abs=1e-6)
    assert orn == pytest.approx(link[1], abs=1e-6)
    fk, jac = iiwa.chain.jacobian(iiwa.joint_positions())
    assert fk[:3, 3] == pytest.approx(pos, abs=1e-5)      # the IK chain ends at the tool point
    assert iiwa.jacobian() == pytest.approx(jac, abs=1e-4)  # and so does pybullet's Jacobian


def test_a_linkage_reaches_the_grip_force(tmp_path: Path) -> None:
    """The xArm6's gripper (one drive, five <mimic> joints) as `mpc embodiment init` writes
    it: each side's first joint drives with the lever through the linkage, the other joints
    are passive, each side's four-bar loop is closed by a point constraint, and the pads
    squeeze a fixed box with the commanded force (within 10 %)."""
    from mpc.lower.embodiment_init import init_description

    urdf = Path(pybullet_data.getDataPath()) / "xarm" / "xarm6_with_gripper.urdf"
    text, data = init_description(urdf, "myxarm", tmp_path / "myxarm.yaml")
    assert data["hand"]["actuated"] == ["drive_joint", "right_outer_knuckle_joint"]
    assert [(loop["parent"], loop["child"]) for loop in data["hand"]["loops"]] == [
        ("left_inner_knuckle", "left_finger"), ("right_inner_knuckle", "right_finger")]
    (tmp_path / "myxarm.yaml").write_text(text, encoding="utf-8")
    world = World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0},
                   "objects": []}, seed=0)
    try:
        robot = Robot(world, description(str(tmp_path / "myxarm.yaml")))
        robot.reset(robot.ik([0.2, 0.575, 0.3], [1.0, 0.0, 0.0, 0.0]))
        robot.hold_position()
        world.add_body({"shape": "box", "size": [0.025, 0.02, 0.03],
                        "position": [0.2, 0.575, 0.3]}, static=True)
        hand = robot.hand
        assert isinstance(hand, ParallelHand) and len(hand.passive_cols) == 4
        hand.close(0.05, 20.0)
        steps(robot, 1.5)
        forces = hand.pad_forces()
        assert np.all(forces > 5.0)                         # both pads touch
        assert float(np.sum(forces)) == pytest.approx(40.0, rel=0.10)
        q = hand.finger_positions()  # the four-bars keep every joint at the drive's angle
        assert np.ptp(q) < 0.01, q
    finally:
        world.close()
