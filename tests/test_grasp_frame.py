"""The hand's roll about the approach axis (mpc.lower.geometry.grasp_orientations)."""

from __future__ import annotations

import numpy as np
import pytest

from mpc.lower import geometry
from mpc.sim.robot.kinematics import quat_to_matrix

AXES = {"jaws along tool y": (0.0, 1.0, 0.0), "thumb along tool x": (1.0, 0.0, 0.0)}


def closing(quat: list[float], axis: tuple[float, float, float]) -> np.ndarray:
    return quat_to_matrix(quat) @ np.asarray(axis)


@pytest.mark.parametrize("axis", list(AXES.values()), ids=list(AXES))
def test_square_and_round_objects_from_above_keep_todays_roll(axis: tuple[float, float, float]) -> None:
    for extents in ((0.05, 0.05), None):
        assert geometry.grasp_orientations((0, 0, -1), 30.0, extents, axis) == [
            geometry.approach_quat((0, 0, -1), 30.0)]


@pytest.mark.parametrize("axis", list(AXES.values()), ids=list(AXES))
@pytest.mark.parametrize("extents", [(0.03, 0.12), (0.12, 0.03)])
def test_from_above_the_hand_closes_across_the_narrower_extent(
        axis: tuple[float, float, float], extents: tuple[float, float]) -> None:
    yaw = 20.0
    along = np.array([np.cos(np.radians(yaw)), np.sin(np.radians(yaw)), 0.0])
    narrow = along if extents[0] < extents[1] else np.cross([0, 0, 1], along)
    for quat in geometry.grasp_orientations((0, 0, -1), yaw, extents, axis):
        assert abs(float(closing(quat, axis) @ narrow)) > 0.999
        assert np.allclose(quat_to_matrix(quat)[:, 2], [0, 0, -1], atol=1e-6)


@pytest.mark.parametrize("axis", list(AXES.values()), ids=list(AXES))
@pytest.mark.parametrize("approach", [(0, 1, 0), (1, 0, 0), (0.8, 0.0, -0.6), (-0.3, 0.9, 0.1)])
def test_side_and_tilted_approaches_close_horizontally(axis: tuple[float, float, float],
                                                        approach: tuple[float, ...]) -> None:
    a = np.asarray(approach) / np.linalg.norm(approach)
    first, second = geometry.grasp_orientations(approach, 0.0, (0.06, 0.06), axis)
    for quat in (first, second):
        rot = quat_to_matrix(quat)
        assert np.allclose(rot[:, 2], a, atol=1e-6)  # the tool z along the approach
        c = closing(quat, axis)
        assert abs(c[2]) < 1e-6 and abs(float(c @ a)) < 1e-6  # horizontal, across the approach
        assert np.isclose(np.linalg.det(rot), 1.0)
    assert np.allclose(closing(first, axis), -closing(second, axis))  # the wrist's half turn
