"""Objects' rolling and spinning friction (mpc/sim/world/world.py): a lying cylinder stops."""

from __future__ import annotations

import numpy as np
import pytest

from mpc.sim.world.world import World


def roll(rolling: float | None) -> tuple[float, float]:
    """A lying 2.8 cm cylinder rolled at 0.2 m/s: (distance after 3 s, speed then)."""
    spec = {"name": "can", "shape": "cylinder", "size": [0.028, 0.12], "mass": 0.15,
            "position": [0.3, 0.5, 0.028], "orientation": [90, 0, 0]}
    if rolling is not None:
        spec["rolling_friction"] = rolling
    with World({"surface": {"position": [0.3, 0.5], "size": [3.0, 3.0]}}) as world:
        body = world.add_body(spec)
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
    frictionless, still_rolling = roll(0.0)
    assert frictionless > 0.5 and still_rolling > 0.15      # what the default prevents
    assert roll(None) == pytest.approx((distance, speed))   # deterministic
