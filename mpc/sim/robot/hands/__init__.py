"""Simulation stage: hands: the registry of hand kinds (`hand.kind` -> class) and `make_hand`.

The base class (`base.Hand`) knows no kind; each kind is registered here, as robosuite
registers its grippers in `robosuite/models/grippers/__init__.py`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from mpc.sim.robot.hands.base import Hand, Opposition
from mpc.sim.robot.hands.parallel import ParallelHand
from mpc.sim.robot.hands.three_finger import ThreeFingerHand
from mpc.sim.robot.interface import RobotModel

__all__ = ["HANDS", "Hand", "Opposition", "ParallelHand", "ThreeFingerHand", "make_hand",
           "register"]

HANDS: dict[str, type[Hand]] = {"parallel": ParallelHand, "three_finger": ThreeFingerHand}


def register(kind: str, cls: type[Hand]) -> None:
    """Make `hand.kind: KIND` build `cls` (a Hand implementing the whole interface)."""
    HANDS[kind] = cls


def make_hand(robot: RobotModel, description: Mapping[str, Any]) -> Hand:
    """The Hand of kind `description["kind"]` (default parallel) on `robot`."""
    kind = description.get("kind", "parallel")
    if kind not in HANDS:
        raise ValueError(f"unknown hand kind {kind!r} (have {', '.join(sorted(HANDS))})")
    return HANDS[kind](robot, description)
