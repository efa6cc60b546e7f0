"""Lowering hook for uji: the factory chooses among grasp controllers and preshapes (Sec. 6)."""

from __future__ import annotations

from typing import Any

from mpc.asm.model import EnvObject, State

# The preshape that suits an object's shape when the ASM leaves the choice to the embodiment.
SHAPE_GRASP = {"cylinder": "cylindrical", "sphere": "spherical", "box": "pinch_grasp"}
TOP_APPROACH = 0.7  # |approach z| above this is a grasp from above


def choose_controller(state: State, obj: EnvObject | None, embodiment: Any) -> str | None:
    """robust_grasp's alignment and sliding phases (Eqs. 1, 2) assume the hand comes down onto
    the supporting plane; for side approaches to a known object use the naive grasp instead."""
    del embodiment
    if state.type != "grasp" or obj is None:
        return None
    return "robust_grasp" if abs(obj.approach[2]) >= TOP_APPROACH else "naive_grasp"


def hand_shape(state: State, obj: EnvObject | None, embodiment: Any) -> str | None:
    """A grasp without a hand_shape takes the preshape that fits the object's shape."""
    del embodiment
    if state.type != "grasp" or obj is None:
        return None
    return SHAPE_GRASP.get(obj.shape)
