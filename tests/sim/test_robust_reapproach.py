"""RobustApproach's re-approach speed (`_approach_speed`) reads the encoders' fingertip heights
against the object's top a fingertip met earlier (`free_z`): a fake hand, no simulation."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from mpc.sim.execution.controllers.robust_approach import SUPPORT_CLEARANCE
from mpc.sim.execution.controllers.robust_grasp import RobustGrasp

VZ, ACCEL = 0.06, 1.0


def speed(free_z: float | None, lowest: float, cleared: bool = True) -> float:
    grasp = RobustGrasp({"vz": VZ, "accel": ACCEL})
    grasp.free_z, grasp.cleared = free_z, cleared
    tips = [np.array([0.0, 0.025, lowest + 0.01]), np.array([0.0, -0.025, lowest]),
            np.array([0.0, 0.0, lowest + 0.02])]
    hand = SimpleNamespace(fingertips=lambda: tips)
    return grasp._approach_speed(SimpleNamespace(robot=SimpleNamespace(hand=hand)))


def test_the_first_approach_runs_at_the_guarded_speed():
    assert speed(None, 0.30) == VZ


def test_a_corrections_re_approach_is_guarded_throughout():
    assert speed(0.10, 0.25, cleared=False) == VZ


@pytest.mark.parametrize("above", [0.0, 0.5 * SUPPORT_CLEARANCE, SUPPORT_CLEARANCE])
def test_within_the_clearance_of_the_top_met_it_is_guarded(above):
    assert speed(0.10, 0.10 + above) == VZ


def test_above_the_top_met_it_runs_at_the_ramps_stopping_speed():
    d = 0.09   # the lowest fingertip 10 cm above the top a fingertip met, 9 cm above the clearance
    assert speed(0.10, 0.10 + SUPPORT_CLEARANCE + d) == pytest.approx(np.sqrt(ACCEL * d))


def test_a_contact_off_the_axis_raises_the_known_top_but_never_lowers_it():
    grasp = RobustGrasp({})
    grasp.free_z = None
    tips = [np.array([0.03, 0.0, 0.12]), np.array([-0.03, 0.0, 0.05])]
    robot = SimpleNamespace(hand=SimpleNamespace(fingertips=lambda: tips),
                            tool_pose=lambda: (np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0])))
    ctx = SimpleNamespace(robot=robot)
    grasp._felt_top(ctx, np.array([0.03, 0.0]))
    assert grasp.free_z == pytest.approx(0.12)
    grasp._felt_top(ctx, np.array([-0.03, 0.0]))   # a lower contact: the top stays known
    assert grasp.free_z == pytest.approx(0.12)
