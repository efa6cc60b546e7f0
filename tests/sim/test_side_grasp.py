"""Side approaches: the hand's declared closing axis, and a bottle grasped from the side and lifted.

The roll about the approach axis (mpc.lower.geometry.grasp_orientations) puts the hand's
`closing_axis` across the object; this file checks the declared axis against where each hand's
pads really are, and runs side grasps (seeded, headless) where the arm reaches the pose.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from support import compile_data, grasp_and_carry, tilt_deg

from mpc.lower import list_embodiments
from mpc.lower.embodiment import description
from mpc.sim.execution.runner import run
from mpc.sim.robot.robot import Robot, quat_to_matrix
from mpc.sim.world.world import World


@pytest.mark.parametrize("target", list_embodiments())
def test_the_closing_axis_joins_opposite_pads(target: str) -> None:
    desc = description(target)
    axis = np.asarray(desc["hand"].get("closing_axis", [0, 1, 0]), float)
    with World({}, seed=0) as world:
        robot = Robot(world, desc)
        pos, quat = robot.tool_pose()
        rot = quat_to_matrix(quat)
        pads = [np.asarray(robot.client.getLinkState(robot.id, robot.link_index(p))[0]) - pos
                for p in desc["sensors"]["tactile"]["pads"]]
    across = [rot.T @ (a - b) for a in pads for b in pads]
    widest = max(across, key=lambda v: float(np.linalg.norm(v[:2])))
    assert abs(float(widest[:2] @ axis[:2])) / float(np.linalg.norm(widest[:2])) > 0.95, widest


def side_task(position: list[float], lift: float) -> dict[str, Any]:
    """A 3 cm radius, 15 cm bottle approached along +y (away from the robots' bases), lifted."""
    return grasp_and_carry(
        "side_bottle", {"name": "bottle", "shape": "cylinder", "size": [0.03, 0.15],
                        "mass": 0.15, "position": position, "approach": [0, 1, 0]},
        [[position[0], position[1], position[2] + lift]], carry="lift_object", carry_timeout=15)


def compiled(target: str, position: list[float]) -> tuple[dict[str, Any], list[str]]:
    bundle, diags = compile_data(side_task(position, 0.175), target, "side.yaml")
    return bundle, [d.code.code for d in diags]


def test_the_side_grasp_closes_horizontally_across_the_approach() -> None:
    for target in list_embodiments():
        bundle, _ = compiled(target, [0.0, 0.6, 0.075])
        axis = np.asarray(bundle["embodiment"]["description"]["hand"].get("closing_axis", [0, 1, 0]))
        rot = quat_to_matrix(bundle["fsm"]["states"][0]["params"]["waypoints"][0]["orientation"])
        assert np.allclose(rot[:, 2], [0, 1, 0], atol=1e-6)  # the tool z along the approach
        closing = rot @ axis
        assert abs(closing[2]) < 1e-6 and abs(closing[1]) < 1e-6, (target, closing)  # along x


def assert_lifted_upright(bundle: dict[str, Any], codes: list[str], target: str, name: str,
                          rise: float, **run_kw: Any) -> None:
    """Skip where the compiler says the arm cannot reach the pose (MPC503); else run (seed 0)
    and check `name` rose at least `rise` m and ends tilted under 15 degrees."""
    if "MPC503" in codes:
        pytest.skip(f"{target}'s arm cannot reach the approach pose (MPC503)")
    trace = run(bundle, seed=0, **run_kw)
    assert trace["outcome"] == "success", trace["reason"]
    body = trace["objects"][name]
    p0, p1 = (np.array(body[k]["position"]) for k in ("initial", "final"))
    assert p1[2] - p0[2] >= rise, (p0, p1)
    assert tilt_deg(body["final"]["orientation"]) < 15


def side_cases() -> list[Any]:
    return [pytest.param(t, marks=[pytest.mark.slow], id=t) for t in list_embodiments()]


@pytest.mark.parametrize("target", side_cases())
def test_a_bottle_is_grasped_from_the_side_and_lifted_upright(target: str) -> None:
    bundle, codes = compiled(target, [0.0, 0.6, 0.075])
    assert_lifted_upright(bundle, codes, target, "bottle", 0.15)


@pytest.mark.parametrize("target", list_embodiments())
def test_the_palm_depth_is_where_the_model_has_its_palm(target: str) -> None:
    """`hand.palm_depth`: the nearest collision box behind the tool point on the tool axis."""
    desc = description(target)
    with World({}, seed=0) as world:
        robot = Robot(world, desc)
        pos, quat = robot.tool_pose()
        rot = quat_to_matrix(quat)
        faces = []
        for link in range(robot.client.getNumJoints(robot.id)):
            if not robot.client.getCollisionShapeData(robot.id, link):
                continue
            lo, hi = robot.client.getAABB(robot.id, link)
            corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                                for z in (lo[2], hi[2])])
            local = (corners - pos) @ rot
            low, high = local.min(0), local.max(0)
            if np.all(low[:2] < 0.005) and np.all(high[:2] > -0.005) and high[2] < 0:
                faces.append(-float(high[2]))
    assert abs(min(faces) - float(desc["hand"]["palm_depth"])) < 0.005, min(faces)


def tilted_can(lift: float) -> dict[str, Any]:
    """The 3 cm radius, 12 cm can at (0.2, 0.55), approached 45 degrees down along +y."""
    position = [0.2, 0.55, 0.06]
    return grasp_and_carry(
        "tilted_can", {"name": "can", "shape": "cylinder", "size": [0.03, 0.12], "mass": 0.15,
                       "position": position, "approach": [0, 0.7071, -0.7071]},
        [[position[0], position[1], position[2] + lift]], carry="lift_object", carry_timeout=15)


def two_finger_cases() -> list[Any]:
    return [pytest.param(t, marks=[pytest.mark.slow], id=t) for t in list_embodiments()
            if description(t)["hand"]["kind"] == "parallel"]


@pytest.mark.parametrize("target", two_finger_cases())
def test_a_can_approached_at_45_degrees_is_grasped_level_and_lifted_upright(target: str) -> None:
    """The roll of a grasp from above closed the jaws along the slope: the can was 127 mm
    across the Panda's and the Melfa's (MPC350). Closing horizontally, they lift it upright
    (the iiwa's arm does not reach the pose: MPC503, skipped)."""
    bundle, diags = compile_data(tilted_can(0.15), target, "tilted.yaml")
    assert not [d for d in diags if d.code.code == "MPC350"]
    assert_lifted_upright(bundle, [d.code.code for d in diags], target, "can", 0.10)


def side_can(lift: float) -> dict[str, Any]:
    """The 3 cm radius, 12 cm can at (0.2, 0.55), approached along +y (bench/side_grid.py)."""
    position = [0.2, 0.55, 0.06]
    return grasp_and_carry(
        "side_can", {"name": "can", "shape": "cylinder", "size": [0.03, 0.12], "mass": 0.15,
                     "position": position, "approach": [0, 1, 0]},
        [[position[0], position[1], position[2] + lift]], carry="lift_object", carry_timeout=15)


@pytest.mark.parametrize("target", side_cases())
def test_a_can_grasped_along_plus_y_is_lifted_upright(target: str) -> None:
    """Every IK solution of the Panda's low tool along +y has joint 5 within 15 degrees of its
    limit; velocity commands that drove it into the limit lost its share of the twist and the
    lift stopped 95 mm off its line with the can dragged 10 cm along x."""
    bundle, diags = compile_data(side_can(0.15), target, "side_can.yaml")
    assert_lifted_upright(bundle, [d.code.code for d in diags], target, "can", 0.10, max_time=30)


@pytest.mark.parametrize("target", list_embodiments())
def test_a_tool_velocity_never_drives_a_joint_past_its_limit(target: str) -> None:
    """With a joint at its limit, a twist that would need it to go further is re-solved over
    the other joints: the limited joint stays put and the rest still give the twist (as far as
    the remaining joints span it)."""
    with World({}, seed=0) as world:
        robot = Robot(world, description(target))
        lo, hi = robot.lower[robot._arm_dof], robot.upper[robot._arm_dof]
        k = int(np.argmax(np.where(lo < hi, np.minimum(hi - lo, 2 * np.pi), 0)))
        q = robot.home.copy()
        q[k] = hi[k]
        robot.reset(q)
        jac = robot.jacobian()
        twist = jac[:, k] * 0.05  # joint k turning on at 0.05 rad/s (no speed limit binds)
        qd = robot.set_tool_velocity(twist[:3], twist[3:], nullspace_gain=0.0)
        assert qd[k] <= 1e-9, qd
        free = np.arange(len(q)) != k
        best = np.linalg.lstsq(jac[:, free], twist, rcond=None)[0]
        assert np.max(np.abs(qd)) < 0.99 * float(np.min(robot.max_joint_velocity))  # unscaled
        residual = np.linalg.norm(jac[:, free] @ best - twist)  # the other joints' best
        assert np.linalg.norm(jac @ qd - twist) <= residual + 0.1 * np.linalg.norm(twist)


@pytest.mark.slow
def test_the_iiwa_lifts_a_16_cm_box_from_above() -> None:
    """The WSG-50's finger bases come in between its tips 2.9 cm behind the tool point; the
    grasp closed 6 cm below the box's top, the finger bases met its top edges and the tips
    (the pads) read nothing: 'no stable grasp'. The grasp point now keeps the top below
    the finger bases (approach.finger_depth), and the box is lifted."""
    position = [0.2, 0.55, 0.08]
    box = {"name": "box", "shape": "box", "size": [0.05, 0.05, 0.16], "mass": 0.15,
           "position": position, "approach": [0, 0, -1]}
    bundle, diags = compile_data(grasp_and_carry("tall_box", box, [[0.2, 0.55, 0.3]],
                                                 carry="lift_object", carry_timeout=15),
                                 "iiwa", "tall_box.yaml")
    assert_lifted_upright(bundle, [d.code.code for d in diags], "iiwa", "box", 0.10)
