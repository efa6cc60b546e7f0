"""RobustGrasp's touch rules read the sensors only: a pad the support presses, a stale firmware
stop, and the object located from a pad while closing (a fake hand: no simulation)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from mpc.sim.execution.controllers.robust_approach import SUPPORT_CLEARANCE
from mpc.sim.execution.controllers.robust_grasp import RobustGrasp

SUPPORT_Z = 0.004


class FakeHand:
    """Three fingers; per finger a pad force vector (tool frame), a fingertip (task frame)
    and the firmware's squeeze flag."""

    def __init__(self, vectors, tips, gripping=(False, False, False)):
        self.finger_names = ["F1", "F2", "F3"]
        self.pad_links = [None, None, None]
        self.vectors = [np.asarray(v, float) for v in vectors]
        self.tips = [np.asarray(t, float) for t in tips]
        self._gripping = list(gripping)

    def pad_vectors(self):
        return self.vectors

    def pad_forces(self):
        return np.array([float(np.linalg.norm(v)) for v in self.vectors])

    def finger_contacts(self, level):
        return [bool(f >= level) for f in self.pad_forces()]

    def gripping(self):
        return list(self._gripping)

    def fingertips(self):
        return self.tips


def touching(hand: FakeHand, support_z: float | None = SUPPORT_Z) -> list[bool]:
    grasp = RobustGrasp({"contact_force": 1.0})
    grasp.support_z = support_z
    return grasp._touching(SimpleNamespace(robot=SimpleNamespace(hand=hand)))


TIPS = [[0.0, 0.025, 0.03], [0.0, -0.025, 0.03], [0.0, 0.0, 0.03]]


def at(z: float) -> list[list[float]]:
    return [[0.0, 0.025, 0.03], [0.0, -0.025, z], [0.0, 0.0, 0.03]]


def test_a_pad_pressed_along_the_approach_at_the_support_height_is_the_support():
    # F2's fingertip end on the table: 1.6 N along the approach (campaign seed 0, +-5 cm)
    hand = FakeHand([[0, 0, 0], [0.34, 0.09, -1.56], [0, 0, 0]], at(SUPPORT_Z - 0.009))
    assert touching(hand) == [False, False, False]


def test_the_same_press_above_the_support_is_the_object_top():
    # a plate's top, 1.3 cm above the support: over SUPPORT_CLEARANCE, the object
    z = SUPPORT_Z + SUPPORT_CLEARANCE + 0.003
    hand = FakeHand([[0, 0, 0], [-0.2, 0.04, -1.2], [0, 0, 0]], at(z))
    assert touching(hand) == [False, True, False]


def test_a_side_pressed_at_the_support_height_still_touches():
    # the object's side reads in the palm plane: the dropped variant's thin blob
    hand = FakeHand([[0, 0, 0], [-1.49, 0.5, 0.15], [0, 0, 0]], at(SUPPORT_Z + 0.002))
    assert touching(hand) == [False, True, False]


def test_without_a_support_height_a_press_along_the_approach_touches():
    hand = FakeHand([[0, 0, 0], [0.34, 0.09, -1.56], [0, 0, 0]], at(SUPPORT_Z))
    assert touching(hand, support_z=None) == [False, True, False]


@pytest.mark.parametrize("pad, expected", [(0.0, False), (0.48, True)])
def test_a_gripping_finger_touches_while_its_pad_reads(pad, expected):
    # the firmware stopped F2 on its pad; its pad now reads `pad` N (0: under the threshold)
    hand = FakeHand([[0, 0, 0], [pad, 0.0, 0.0], [0, 0, 0]], TIPS,
                    gripping=(False, True, False))
    assert touching(hand) == [False, expected, False]
