"""Rolling and spinning friction (mpc/sim/world/world.py): a lying cylinder stops on the table,
whose rolling lever the contact combines with the object's friction; a held object's contacts
with the hand's pads get no rolling friction."""

from __future__ import annotations

import numpy as np
import pytest

from mpc.sim.world.world import World


def roll(rolling: float | None, table: float | None = None) -> tuple[float, float]:
    """A lying 2.8 cm cylinder rolled at 0.2 m/s: (distance after 3 s, speed then); `rolling`
    the cylinder's own rolling friction, `table` the table's (None: the world's)."""
    spec = {"name": "can", "shape": "cylinder", "size": [0.028, 0.12], "mass": 0.15,
            "position": [0.3, 0.5, 0.028], "orientation": [90, 0, 0]}
    if rolling is not None:
        spec["rolling_friction"] = rolling
    with World({"surface": {"position": [0.3, 0.5], "size": [3.0, 3.0]}}) as world:
        body = world.add_body(spec)
        if table is not None:
            world.client.changeDynamics(world.table_id, -1, rollingFriction=table)
        for _ in range(60):
            world.step()
        world.client.resetBaseVelocity(body, [0.2, 0, 0], [0, 0.2 / 0.028, 0])
        start = np.array(world.client.getBasePositionAndOrientation(body)[0])
        for _ in range(3 * 240):
            world.step()
        end = np.array(world.client.getBasePositionAndOrientation(body)[0])
        speed = float(np.linalg.norm(world.client.getBaseVelocity(body)[0]))
    return float(np.linalg.norm((end - start)[:2])), speed


def test_a_lying_cylinder_rolls_to_a_stop_by_default() -> None:
    distance, speed = roll(None)
    # 0.8 mm lever / 2.8 cm radius: deceleration (b/r) g / 1.5 = 0.19 m/s^2, so ~0.11 m
    assert 0.05 < distance < 0.25 and speed < 0.01
    frictionless, still_rolling = roll(None, table=0.0)
    assert frictionless > 0.5 and still_rolling > 0.15      # what the table's lever prevents
    assert roll(None) == pytest.approx((distance, speed))   # deterministic
    # the object's own lever adds to the table's: r_obj mu_table + r_table mu_obj
    assert roll(0.002)[0] < 0.6 * distance


def test_the_table_carries_the_rolling_lever_and_objects_none() -> None:
    spec = {"name": "can", "shape": "cylinder", "size": [0.028, 0.12], "position": [0.3, 0.5, 0.1]}
    with World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0]},
                "obstacles": [{"name": "wall", "shape": "box", "size": [0.1, 0.01, 0.1],
                               "position": [0.5, 0.5, 0.05]}]}) as world:
        body = world.add_body(spec)
        rolling = {name: world.client.getDynamicsInfo(b, -1)[6] for name, b in
                   (("table", world.table_id), ("wall", world.obstacles["wall"]),
                    ("can", body))}
    assert rolling == {"table": pytest.approx(0.001), "wall": pytest.approx(0.001), "can": 0.0}


def test_no_rolling_friction_between_the_hand_and_an_object() -> None:
    """Bullet combines r_hand mu_obj + r_obj mu_hand: both 0, so the pads' contacts get no
    rolling rows (the world's comment says why they would not matter)."""
    from mpc.experiment.grasp import robot_description
    from mpc.sim.robot.robot import Robot

    with World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0]}}) as world:
        robot = Robot(world, robot_description(), visuals=False)
        c = world.client
        rolling = {c.getDynamicsInfo(robot.id, link)[6] for link in range(-1, c.getNumJoints(
            robot.id))}
    assert rolling == {0.0}
