"""Lowering hook for uji: the factory chooses among grasp controllers and preshapes (Sec. 6)."""

from __future__ import annotations

from typing import Any

from mpc.asm.model import EnvObject, State

# The preshape that suits an object's shape when the ASM leaves the choice to the embodiment.
SHAPE_GRASP = {"cylinder": "cylindrical", "sphere": "spherical", "box": "pinch_grasp"}
TOP_APPROACH = 0.7  # |approach z| above this is a grasp from above
# m: the gap between F1's and F2's pads side by side (spread 0): their spread axes lie
# +-0.025 m off the hand's axis (uji.urdf), the fingers are 0.022 m wide, so 0.05 - 0.022 =
# 0.028 m (tests/sim/test_uji_pinch.py measures it on the model). An object narrower than this
# across passes between them while F3 pushes it (the 2 cm cube: pushed 1.7 cm, never held).
F1_F2_GAP = 0.028
# The BH8-282's two-finger pinch (beyond the paper's shapes): spread 90 deg, F1 against F2, F3
# open; what a fingertip grasp of an object narrower than F1_F2_GAP closes with instead.
TWO_FINGER_PINCH = {"pinch_grasp": "two_finger_pinch",
                    "pinch_grasp_preshape": "two_finger_pinch_preshape"}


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


def shape_overrides(state: State, obj: EnvObject | None, embodiment: Any) -> dict[str, str] | None:
    """The fingertip grasp of an object narrower than the gap between F1 and F2 (its largest
    horizontal extent, so at any roll) is the two-finger pinch: spread 90 deg, F1 against F2, F3
    open (the BH8-282's pinch; the three-finger pinch pushes such an object between F1 and F2)."""
    del state, embodiment
    if obj is None:
        return None
    from mpc.lower.params import object_width

    width = object_width(obj)
    return dict(TWO_FINGER_PINCH) if width is not None and width < F1_F2_GAP else None
