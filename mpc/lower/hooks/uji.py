"""Lowering hook for uji: the factory chooses among grasp controllers and preshapes (Sec. 6)."""

from __future__ import annotations

from typing import Any

from mpc.asm.model import Environment, EnvObject, State

# The preshape that suits an object's shape when the ASM leaves the choice to the embodiment.
SHAPE_GRASP = {"cylinder": "cylindrical", "sphere": "spherical", "box": "pinch_grasp"}
TOP_APPROACH = 0.7  # |approach z| above this is a grasp from above
# m: an object whose bottom lies this near another's top stands on it (the task's heights are
# a user's numbers: a stack written as 0.025 + 0.045 may be off by a few mm)
REST_TOLERANCE = 0.005
PAD_THICKNESS = 0.004  # m: the fingertip pads (uji.urdf), which wrap the fingertips' ends
# m: the gap between F1's and F2's pads side by side (spread 0): their spread axes lie
# +-0.025 m off the hand's axis (uji.urdf), the fingers are 0.022 m wide, so 0.05 - 0.022 =
# 0.028 m (tests/sim/test_uji_pinch.py measures it on the model). An object narrower than this
# across passes between them while F3 pushes it (the 2 cm cube: pushed 1.7 cm, never held).
F1_F2_GAP = 0.028
# The BH8-282's two-finger pinch (beyond the paper's shapes): spread 90 deg, F1 against F2, F3
# open; what a fingertip grasp of an object narrower than F1_F2_GAP closes with instead.
TWO_FINGER_PINCH = {"pinch_grasp": "two_finger_pinch",
                    "pinch_grasp_preshape": "two_finger_pinch_preshape"}
# m: the two-finger pinch's preshape opening, F1's pad face to F2's (spread 90 deg turns each
# finger about its knuckle, 0.025 m off the axis, so their pads, 0.093 m out along the hand at
# spread 0, face each other 2 x (0.025 + 0.093) apart; tests/sim/test_uji_lying.py measures
# 0.2376 m on the model)
PINCH_OPENING = 0.237
# |axis z| under this (cos 45 deg): a cylinder lies on its curved side, not on an end face
LYING = 0.7


def choose_controller(state: State, obj: EnvObject | None, embodiment: Any,
                      environment: Environment | None = None) -> str | None:
    """robust_grasp's alignment and sliding phases (Eqs. 1, 2) assume the hand comes down onto
    the supporting plane; for side approaches to a known object, and for one standing on an
    object the open fingertips pass beside (they would close on that one), use the naive grasp
    instead, which closes at the grasp point."""
    del embodiment
    if state.type != "grasp" or obj is None:
        return None
    if abs(obj.approach[2]) < TOP_APPROACH:
        return "naive_grasp"
    support = None if environment is None else _support(obj, environment)
    if support is not None and _passes_beside(state, obj, support):
        return "naive_grasp"
    return "robust_grasp"


def _support(obj: EnvObject, environment: Environment) -> EnvObject | None:
    """The known object `obj` stands on: one whose top lies within REST_TOLERANCE of `obj`'s
    bottom, with `obj`'s centre over its footprint (the task's description, not a sensor)."""
    from mpc.lower import geometry

    def half(o: EnvObject, d: tuple[float, float, float]) -> float | None:
        full = geometry.extent_turned(o.shape, o.data.get("size") or (), o.orientation, d)
        return None if full is None else 0.5 * full

    low = half(obj, (0.0, 0.0, 1.0))
    if low is None:
        return None
    for other in environment.objects:
        up, hx, hy = (half(other, d) for d in ((0, 0, 1), (1, 0, 0), (0, 1, 0)))
        if other is obj or up is None or hx is None or hy is None:
            continue
        top = other.position[2] + up
        if abs(obj.position[2] - low - top) <= REST_TOLERANCE and \
                abs(obj.position[0] - other.position[0]) <= hx and \
                abs(obj.position[1] - other.position[1]) <= hy:
            return other
    return None


def _passes_beside(state: State, obj: EnvObject, support: EnvObject) -> bool:
    """Whether the robust grasp's open fingertips clear `support`'s sides: the pregrasp
    opening (the state's, else the object's width + 2 x PREGRASP_MARGIN) plus a pad's
    thickness a side (the tips wrap 4 mm beyond the pad faces, uji.urdf) is at least the
    support's narrower horizontal extent, so Eq. 1's descent meets the table beside it."""
    from mpc.lower import geometry
    from mpc.lower.params import PREGRASP_MARGIN, object_width

    given = state.params.get("pregrasp_size")
    width = object_width(obj)
    if given is None and width is None:
        return False
    opening = float(given) if given is not None else float(width) + 2 * PREGRASP_MARGIN
    extents = [geometry.extent_turned(support.shape, support.data.get("size") or (),
                                      support.orientation, d) for d in ((1, 0, 0), (0, 1, 0))]
    if any(e is None for e in extents):
        return False
    return opening + 2 * PAD_THICKNESS >= min(float(e) for e in extents if e is not None)


def hand_shape(state: State, obj: EnvObject | None, embodiment: Any) -> str | None:
    """A grasp without a hand_shape takes the preshape that fits the object's shape; a
    cylinder lying on its side the fingertip grasp (`pinch_grasp`, which `shape_overrides`
    turns into the two-finger pinch when the cylinder fits between F1 and F2)."""
    del embodiment
    if state.type != "grasp" or obj is None:
        return None
    return "pinch_grasp" if _pinched_lying(obj) or _pinched_across(obj) else \
        SHAPE_GRASP.get(obj.shape)


def _pinched_lying(obj: EnvObject) -> bool:
    """A cylinder lying on its curved side (its axis within 45 deg of the table) whose widest
    horizontal extent fits the two-finger pinch's preshape opening with PREGRASP_MARGIN (a
    finger's width) a side: 0.237 - 2 x 0.02 = 0.197 m (a 10 cm can lying: yes).

    Its side meets the table along a line and curves away above it. F3 against F1 and F2 (the
    cylindrical close and the three-finger pinch) pushes with twice a finger's force, and the
    curve tilts the pads' normals (lying_cylinder: 21-23 deg, F3 14.5 N against 7.4 N each):
    the side pushed harder gives and the can rolls on the table (116 deg with the cylindrical
    close, 30 deg with the pinch). The two-finger pinch presses F1 against F2 with equal forces
    along one line, and at the roll the factory chooses (the closing axis across the can's
    narrower extent, F1-F2 along its wider one) it closes on the can's flat end faces (a short
    disc's curved side, also opposed one to one): measured in tests/sim/test_uji_lying.py."""
    from mpc.lower import geometry
    from mpc.lower.params import PREGRASP_MARGIN

    size = obj.data.get("size") or ()
    if obj.shape != "cylinder" or len(size) < 2:
        return False
    if abs(geometry.object_axes(obj.orientation)[2][2]) >= LYING:
        return False
    extents = geometry.horizontal_extents(obj.shape, size, obj.orientation)
    return extents is not None and max(extents) + 2 * PREGRASP_MARGIN <= PINCH_OPENING


def shape_overrides(state: State, obj: EnvObject | None, embodiment: Any) -> dict[str, str] | None:
    """The fingertip grasp of an object narrower than the gap between F1 and F2 (its largest
    horizontal extent, so at any roll), or of a cylinder lying on its side that fits the pinch
    (`_pinched_lying`), is the two-finger pinch: spread 90 deg, F1 against F2, F3 open (the
    BH8-282's pinch; the three-finger pinch pushes a narrow object between F1 and F2 and rolls
    a lying cylinder)."""
    del state, embodiment
    if obj is None:
        return None
    from mpc.lower.params import object_width

    width = object_width(obj)
    narrow = width is not None and width < F1_F2_GAP
    pinched = narrow or _pinched_lying(obj) or _pinched_across(obj)
    return dict(TWO_FINGER_PINCH) if pinched else None


# tool frame: the approach (tool z) and the hand's closing axis (uji.yaml, F3 against F1 and
# F2); the two-finger pinch's spread of 90 deg turns F1 and F2 about their knuckles to face
# each other across the other palm axis, z x closing = tool y
APPROACH_AXIS = (0.0, 0.0, 1.0)


def _pinched_across(obj: EnvObject) -> bool:
    """A cylinder lying on its side too long for the two-finger pinch along its length
    (`_pinched_lying` false: its widest horizontal extent + 2 x PREGRASP_MARGIN over the
    opening) whose diameter fits it across (2 r + 2 x PREGRASP_MARGIN <= PINCH_OPENING): the
    pinch closes across its axis, F1 and F2 pressing the curved sides one to one along a line
    through the axis (no side pushed harder, so it does not roll on the table). The cylindrical
    close across the axis, F3 against F1 and F2, rolled a 2.5 x 20 cm can 79 deg (tests/sim/
    test_uji_lying.py measures both)."""
    from mpc.lower import geometry
    from mpc.lower.params import PREGRASP_MARGIN

    size = obj.data.get("size") or ()
    if obj.shape != "cylinder" or len(size) < 2 or _pinched_lying(obj):
        return False
    if abs(geometry.object_axes(obj.orientation)[2][2]) >= LYING:
        return False
    return 2.0 * float(size[0]) + 2 * PREGRASP_MARGIN <= PINCH_OPENING


def too_wide_hint(state: State, obj: EnvObject | None, embodiment: Any) -> str | None:
    """MPC350's first help for a state whose own `hand_shape` does not open over a cylinder
    lying on its side that the two-finger pinch takes across its axis (`_pinched_across`: a
    grasp without hand_shape takes it, `hand_shape` and `closing_axis`)."""
    del embodiment
    if obj is None or not state.params.get("hand_shape") or not _pinched_across(obj):
        return None
    diameter = 2000.0 * float((obj.data.get("size") or (0.0,))[0])
    return (f"leave out the state's hand_shape (and the preshape move's before it): uji then "
            f"grasps '{obj.name}' with the two-finger pinch across its axis, F1 against F2 "
            f"over its {diameter:.0f} mm diameter (README 'Hand shapes')")


def closing_axis(state: State, obj: EnvObject | None,
                 embodiment: Any) -> tuple[float, float, float] | None:
    """The tool-frame axis a long lying cylinder (`_pinched_across`) is grasped across: the
    two-finger pinch's F1-F2 axis, the approach crossed with the hand's closing axis (F3's),
    so the roll puts F1 and F2 across the cylinder's axis (every state of that object, so the
    moves before the grasp arrive at that roll)."""
    del state
    if obj is None or not _pinched_across(obj):
        return None
    from mpc.lower import geometry

    axis = geometry._unit(embodiment.data["hand"].get("closing_axis") or (1.0, 0.0, 0.0))
    return tuple(round(v, 9) for v in geometry._cross(APPROACH_AXIS, axis))  # type: ignore[return-value]


# the three-finger grasps (F3 against F1 and F2) and the two-finger pinch that replaces them
# beside a solid no roll of their preshape clears
THREE_FINGER_GRASPS = ("cylindrical", "pinch_grasp", "spherical")


def clearing_shapes(state: State, obj: EnvObject | None, embodiment: Any) -> dict[str, str] | None:
    """The shapes a grasp from above may take instead of its own when its open preshape meets
    a known solid at every roll about the approach (jaws._clearing tries them at the preshape
    move before the grasp, and takes them only when they clear every solid): the two-finger
    pinch for a three-finger grasp. F3 opposes F1 and F2 across the closing axis, so whatever
    the roll one of them reaches towards the solid beside the object; and narrowing the opening
    (`pregrasp_size`) does not move F1's and F2's knuckles, 5 cm apart across the closing axis
    (push_then_grasp, the box against the wall: 9.0 mm into it at every pregrasp_size
    0.055-0.188 m). The pinch's F1 and F2 close along the hand's other axis with F3 folded flat
    in the palm plane, so with the pair along the solid no finger reaches it. Only for an
    object the pinch's preshape opening takes with PREGRASP_MARGIN a side (as `_pinched_lying`)
    and no narrower than the F1-F2 gap (those already take the pinch: `shape_overrides`)."""
    del embodiment
    if state.type != "grasp" or obj is None or abs(obj.approach[2]) < TOP_APPROACH:
        return None
    from mpc.lower import geometry
    from mpc.lower.params import PREGRASP_MARGIN, object_width

    width = object_width(obj)
    extents = geometry.horizontal_extents(obj.shape, obj.data.get("size") or (),
                                           obj.orientation)
    if width is None or width < F1_F2_GAP or extents is None or \
            min(extents) + 2 * PREGRASP_MARGIN > PINCH_OPENING:
        return None
    return dict.fromkeys(THREE_FINGER_GRASPS, TWO_FINGER_PINCH["pinch_grasp"])
