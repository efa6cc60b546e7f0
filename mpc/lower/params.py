"""Lowering: concrete controller parameters (DESIGN.md), one builder per implementation."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from mpc.asm.defaults import DEFAULT_FRICTION, DEFAULT_MASS
from mpc.asm.model import Environment, EnvObject, SpanTable, State, Waypoint
from mpc.asm.vocabulary import PRIMITIVE
from mpc.diagnostics import (
    BAD_VALUE,
    FALLBACK,
    FORCE_UNRESOLVED,
    HOOK_CONTROLLER,
    MISSING_PARAM,
    MISSING_SENSOR,
    NO_FALLBACK,
    OUT_OF_WORKSPACE,
    UNMAPPED_PRIMITIVE,
    Diagnostic,
    Span,
)
from mpc.lower import geometry
from mpc.lower.approach import (
    check_reach,
    grasp_orientation,
    grasp_pose,
    palm_clear,
    reachable_stand_off,
    tips_in,
)
from mpc.lower.embodiment import Embodiment, EmbodimentError, list_embodiments, require

PLACE_PRESS = 0.01  # m: a place aims this far below resting contact, so the force stop fires
# m per side: a grasp without `pregrasp_size` opens its preshape to the object's estimated width
# plus this on each side: one finger width (the BH8-282's fingers are about 2 cm wide), so that a
# centred hand's pads clear the object's faces by a finger and a pad landing on an edge is off by
# less than a finger (what the robust grasp's alignment corrects).
PREGRASP_MARGIN = 0.02
GRAVITY = 9.81  # m/s^2, as the simulated world's
PLACE_MARGIN = 0.05  # m: a place controller may travel this much past the expected contact
# N: what a wrist F/T resolves and the most it reads, where its description gives neither
# (`sensors.wrist_ft.resolution`, `max_force`). The robots' sensor is a JR3 (hardware.md: full
# scale Fx, Fy 100 N, Fz 200 N; no datasheet found); a strain-gauge F/T resolves about a
# thousandth of its full scale, 0.1 N, and a force over the smaller axes' full scale, 100 N, it
# reads saturated. A description's `noise_force` (the reading's standard deviation) raises the
# floor to 3 sigma: a threshold under it trips on noise alone in one reading in 370 (0.27 %),
# every 12 s at the controllers' 30 Hz.
FT_RESOLUTION = 0.1
FT_MAX_FORCE = 100.0
NOISE_SIGMAS = 3.0


@dataclass
class Build:
    """Everything one state's builder sees: the state, its object, the merged defaults."""

    embodiment: Embodiment
    state: State
    obj: EnvObject | None
    environment: Environment
    spans: SpanTable
    defaults: Mapping[str, Any]
    stand_off: Mapping[str, float]
    entry: tuple[float, float, float] | None
    hand_shape_hint: str | None = None
    kinematic: bool = False  # the ASM describes its objects: check and choose approach poses (reach)
    held_shape: str | None = None  # the hand_shape of the grasp that took the object ("": default)
    # concrete shape -> the shape this state's object takes instead (a lowering hook's
    # `shape_overrides`: uji's two-finger pinch for an object narrower than F1-F2's gap)
    shape_overrides: Mapping[str, str] = field(default_factory=dict)
    # the tool-frame axis the state's object is grasped across when not `hand.closing_axis`
    # (a lowering hook's `closing_axis`: uji's two-finger pinch across a long lying cylinder)
    closing_axis: tuple[float, float, float] | None = None
    # why each of `shape_overrides` was chosen (MPC504's hint), when not the hook's own rule
    shape_reasons: Mapping[str, str] = field(default_factory=dict)
    # a move whose success leads to this grasp (the translator's `preshape_moves`): the hand
    # arrives in the grasp's preshape there, so its roll is chosen for that grasp's object
    grasp_after: State | None = None
    grasp_obj: EnvObject | None = None
    # the grasp's preshape and grasp shapes -> the lowering hook's alternatives that keep the
    # open hand clear of a solid no roll of the preshape clears (`clearing_shapes`)
    clearing: Mapping[str, str] = field(default_factory=dict)
    # out: the shapes the grasp after this move takes instead (jaws.pick chose them)
    chosen: dict[str, str] = field(default_factory=dict)
    chosen_reason: str | None = None
    # a move given `distance`: how far (m) from the grasp pose along the approach it stops
    # (palm_clear of it), where jaws.pick checks its open hand when no grasp follows
    stops_at: float | None = None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    path: tuple[Waypoint, ...] = field(init=False)

    def __post_init__(self) -> None:
        self.path = self.state.path  # the model builds the waypoints on each access

    def get(self, abstract: str, concrete: str | None = None) -> Any:
        """The ASM parameter `abstract` if given, else the default of `concrete`."""
        value = self.state.params.get(abstract)
        return value if value is not None else self.defaults.get(concrete or abstract)

    def error(self, code: Any, message: str, span: Span | None = None,
              hint: str | None = None) -> None:
        self.diagnostics.append(Diagnostic(code, message, span or self.state.span, hint))

    @property
    def where(self) -> str:
        return f"state '{self.state.name}' ({self.state.type})"


# --- hand shapes ---------------------------------------------------------------------------


def hand_shape(b: Build, default: str | None) -> str | None:
    """The concrete shape for the state's hand_shape (or `default`), applying fallbacks."""
    wanted = b.state.params.get("hand_shape") or b.hand_shape_hint
    if wanted is None:
        return default
    span = b.state.param_span("hand_shape")
    emb = b.embodiment
    if wanted in emb.shapes:
        return _override(b, str(wanted), span)
    if wanted in emb.fallbacks:
        closest = emb.fallbacks[wanted]
        b.diagnostics.append(Diagnostic(
            FALLBACK, f"{emb.name} has no hand shape '{wanted}'; {b.where} uses '{closest}'", span,
            f"to choose the shape yourself, give hand_shape one of {', '.join(emb.shapes)}"))
        return _override(b, closest, span)
    b.error(NO_FALLBACK, f"{b.where} needs the hand shape '{wanted}', which {emb.name} lacks "
            f"and has no fallback for", span,
            f"{emb.name} has the shapes {', '.join(emb.shapes)}")
    return default


def _override(b: Build, concrete: str, span: Span | None) -> str:
    """`concrete`, or the shape the lowering hook gives this state's object instead (MPC504)."""
    instead = b.shape_overrides.get(concrete)
    if instead is None or instead not in b.embodiment.shapes:
        return concrete
    name = "its object" if b.obj is None else f"'{b.obj.name}'"
    reason = b.shape_reasons.get(concrete)
    b.diagnostics.append(Diagnostic(
        HOOK_CONTROLLER, f"{b.where} uses the hand shape '{instead}' instead of '{concrete}' on "
        f"{b.embodiment.name}: its lowering hook chose it for {name}"
        + (f" ({reason})" if reason else ""), span or b.state.span,
        "the grasp's own preshape would meet that solid at every roll (MPC505) and this one "
        "clears it (README 'Hand shapes'); move the object farther from the solid to grasp "
        "it with the state's shape" if reason else
        "uji: an object narrower than the 2.8 cm gap between F1 and F2, and a cylinder lying "
        "on its side (along its length when it fits the opening, else across its axis), take "
        "the two-finger pinch (F1 against F2, F3 open; README 'Hand shapes'); give another "
        "hand_shape to close otherwise"))
    return instead


# --- motion targets ------------------------------------------------------------------------


def _pose_estimate(obj: EnvObject | None) -> dict[str, Any] | None:
    if obj is None:
        return None
    return {"position": geometry.vec(obj.position),
            "orientation": geometry.quat_from_euler_deg(obj.orientation)}


def _path_waypoints(b: Build) -> list[dict[str, Any]]:
    out = []
    for k, w in enumerate(b.path):
        orientation = None if w.orientation is None else geometry.quat_from_euler_deg(w.orientation)
        out.append({"position": geometry.vec(w.position), "orientation": orientation})
        _check_workspace(b, w.position, b.spans.at(("states", b.state.index, "path", k)), k + 1,
                         orientation)
    if out and out[-1]["orientation"] is None and b.obj is not None:
        out[-1]["orientation"] = _clear_waypoint(b, b.obj, out[-1]["position"])
    elif out and b.obj is not None:
        _clear_waypoint(b, b.obj, out[-1]["position"], out[-1]["orientation"])
    return out


def _clear_waypoint(b: Build, obj: EnvObject, position: list[float],
                    given: list[float] | None = None) -> list[float] | None:
    """An orientation for a path's last waypoint that has none, where the hand is open and a
    roll about the object's approach would meet a known solid (jaws.pick); the hand sweeps
    there along the approach from the state's entry, when known. With its own orientation
    (`given`) the roll is kept and only the hand shape may change (jaws.keep_roll)."""
    from mpc.lower import jaws

    if not b.kinematic or not (b.environment.obstacles or len(b.environment.objects) > 1):
        return None
    a = geometry._norm(obj.approach)
    sweep = 0.0 if b.entry is None else max(
        0.0, sum((p - e) * c for p, e, c in zip(position, b.entry, a, strict=True)))
    if given is not None:
        jaws.keep_roll(b, obj, position, given, sweep)
        return given
    base, _ = grasp_orientation(b, obj, position)
    return jaws.pick(b, obj, position, base, sweep, waypoint=True)


def _check_workspace(b: Build, position: Any, span: Span, number: int | None = None,
                     orientation: list[float] | None = None) -> None:
    """MPC303 when `position` (waypoint `number` of the path, else the state's computed target)
    lies outside the embodiment's workspace and, where the ASM describes objects (the robot
    model is loaded then), the arm's inverse kinematics finds no solution for it either (with
    the waypoint's orientation, else the tool pointing down, as the box is measured): which
    point, where, the bounds, and how to fix it (the nearest point inside; for a computed
    target, what it is computed from). The box is a summary whose corners the arm reaches: the
    Panda reaches 5 cm above its box's top and the Melfa 2 cm beyond its y bound."""
    low, high = b.embodiment.workspace
    why = geometry.outside(position, low, high)
    if not why or _reached(b, position, orientation):
        return
    what = f"waypoint {number}" if number else "the target"
    at = ", ".join(f"{v:g}" for v in position)
    bounds = f"[{_join(low)}] .. [{_join(high)}]"
    inside = [round(min(max(float(v), lo), hi), 6) for v, lo, hi in zip(position, low, high,
                                                                       strict=True)]
    fix = (f"move waypoint {number} inside, e.g. to the nearest point ({_join(inside)})"
           if number else _target_fix(b, inside))
    b.error(OUT_OF_WORKSPACE, f"{what} of {b.where} at ({at}) is outside {b.embodiment.name}'s "
            f"workspace {bounds} (task frame, m): {'; '.join(why)}", span,
            f"{fix}; `mpc targets --task FILE` lists the robots that can run the task")


def _reached(b: Build, position: Any, orientation: list[float] | None) -> bool:
    """Whether the arm's inverse kinematics puts the tool at `position` (with `orientation`,
    else pointing down); False without the model (an ASM without objects)."""
    if not b.kinematic:
        return False
    from mpc.lower import reach

    quat = orientation or geometry.approach_quat((0.0, 0.0, -1.0))
    return reach.probe(b.embodiment) is not None and reach.reachable(
        b.embodiment, geometry.vec(position), quat)


def _join(values: Any) -> str:
    return ", ".join(f"{float(v):g}" for v in values)


def _target_fix(b: Build, inside: list[float]) -> str:
    if b.state.type == "place":
        return "the place goes down from where the state is entered: give it a path inside"
    obj = b.obj.name if b.obj else "the object"
    return (f"the target is '{obj}' less the state's `distance` along its approach: move the "
            f"object (the nearest point inside is ({_join(inside)})) or shorten `distance`")


def _rest_height(b: Build) -> float:
    """Tool height at which the state's object, held at its centre, touches the surface.

    The object's centre stands half its height above what it rests on: from its shape and size
    (a box, cylinder or sphere), so an object picked from a shelf or a block is put down on the
    table (its height above the surface where it started would stop the place's travel at the
    shelf's height: "no support within max_distance"); a mesh is planned as its model's
    bounding box (`translator.boxed_meshes`), so that box's half height; a mesh whose model
    does not load, or an object lying tilted, its start height above the surface. Whatever is
    higher under the place point (a block, another object) meets the object sooner and stops
    the place there."""
    surface = float((b.environment.surface or {}).get("height", 0.0))
    if b.obj is None:
        return surface + 0.02
    half = geometry.extent_along(b.obj.shape, b.obj.data.get("size") or (), b.obj.orientation[2],
                                 (0.0, 0.0, 1.0), b.obj.orientation)
    if half is None or any(b.obj.orientation[:2]):  # a mesh, or an object lying tilted
        half = b.obj.position[2] - surface
    return surface + max(half, 0.0)


def _stand_off_waypoint(b: Build) -> list[dict[str, Any]]:
    obj = b.obj
    if obj is None:  # no arm motion, only the hand shape (the checker warns: MPC204)
        return []
    movement = b.state.params.get("movement", "free")
    distance = b.state.params.get("distance")
    if distance is not None and b.state.type == "move":
        b.stops_at = palm_clear(b, obj, float(distance))
    centre, quat = grasp_pose(b, obj)
    if distance is None:
        distance = reachable_stand_off(b, obj, centre, quat,
                                        float(b.stand_off.get(movement, 0.12)))
        if movement == "guarded":  # the close stand-off a grasp closes at
            distance = tips_in(b, obj, distance)
    position = geometry.stand_off(centre, obj.approach, palm_clear(b, obj, float(distance)))
    _check_workspace(b, position, b.state.span)
    check_reach(b, obj, position, centre, quat)
    return [{"position": position, "orientation": quat}]


def _place_down_waypoint(b: Build) -> list[dict[str, Any]]:
    if b.entry is None:
        b.error(UNMAPPED_PRIMITIVE,
                f"{b.where}: {b.embodiment.name} places with the transport controller and needs "
                "to know where to put the object down",
                hint="give the place state a path, or reach it from a state with a path")
        return []
    position = geometry.vec((b.entry[0], b.entry[1], _rest_height(b) - PLACE_PRESS))
    _check_workspace(b, position, b.state.span)
    return [{"position": position, "orientation": None}]


def _waypoints(b: Build) -> list[dict[str, Any]]:
    if b.path:
        return _path_waypoints(b)
    if b.state.type == "place":
        return _place_down_waypoint(b)
    if getattr(PRIMITIVE.get(b.state.type), "stand_off", False):
        return _stand_off_waypoint(b)
    return []


def _last_target(b: Build) -> list[float] | None:
    waypoints = _path_waypoints(b)
    if not waypoints:
        b.error(MISSING_PARAM, f"{b.where} has no path to slide the object along",
                hint="add a path with the target position")
        return None
    return waypoints[-1]["position"]


# --- what the state asks the robot to sense -------------------------------------------------


def _force_threshold(b: Build, *, pads_feel_load: bool) -> Any:
    """The state's force_threshold, after checking the robot can feel it (MPC302 if not): a
    wrist F/T feels any contact; without one, only the load of an object held between tactile
    pads (`pads_feel_load`: the transport controller's fallback, Eq. 3 on the pads)."""
    asked = b.state.params.get("force_threshold")
    caps = b.embodiment.capabilities
    if asked is not None and "wrist_ft" not in caps and not (pads_feel_load and "tactile" in caps):
        emb = b.embodiment.name
        felt = "" if "tactile" not in caps or b.state.type == "release" else (
            " (its tactile pads feel a force only through an object the hand holds)")
        b.error(MISSING_SENSOR, f"{b.where} asks for a force_threshold of {asked:g} N, but {emb} "
                f"has no wrist force-torque sensor to feel it{felt}",
                b.state.param_span("force_threshold"),
                f"{emb} has no wrist force sensor; remove force_threshold or compile for "
                f"{_wrist_ft_targets()}")
    _resolved(b)
    return b.get("force_threshold")


def ft_limits(embodiment: Embodiment) -> tuple[float, float, str] | None:
    """(the least force, the most force the wrist F/T resolves, how the least was found), from
    its description (sensors.wrist_ft: `resolution`, `noise_force`, `max_force`; the defaults
    above); None without a wrist F/T."""
    ft = (embodiment.data.get("sensors") or {}).get("wrist_ft")
    if not ft:
        return None
    resolution = float(ft.get("resolution", FT_RESOLUTION))
    noisy = NOISE_SIGMAS * float(ft.get("noise_force", 0.0))
    least, why = (noisy, f"{NOISE_SIGMAS:g} sigma of its {ft['noise_force']:g} N noise") \
        if noisy > resolution else (resolution, "its resolution")
    return least, float(ft.get("max_force", FT_MAX_FORCE)), why


def _resolved(b: Build) -> None:
    """MPC515 (warning) for a state's own `force_threshold` that the wrist F/T cannot tell:
    under its resolution (or its noise's 3 sigma) the stop fires at once, on noise or the hand's
    own motion (a place at 0.01 N stopped after 0 mm with the object still held); over its most
    it never fires."""
    asked = b.state.params.get("force_threshold")
    limits = ft_limits(b.embodiment)
    if asked is None or limits is None:
        return
    least, most, why = limits
    emb, span = b.embodiment.name, b.state.param_span("force_threshold")
    if asked < least:
        b.diagnostics.append(Diagnostic(
            FORCE_UNRESOLVED, f"{b.where} stops at a force_threshold of {asked:g} N, under what "
            f"{emb}'s wrist force sensor resolves ({least:g} N, {why}): the stop can fire at once, "
            "on noise or the hand's own motion", span,
            f"give a force_threshold of at least {least:g} N (sensors.wrist_ft.resolution and "
            "noise_force in the description set this floor)"))
    elif asked > most:
        b.diagnostics.append(Diagnostic(
            FORCE_UNRESOLVED, f"{b.where} stops at a force_threshold of {asked:g} N, over the most "
            f"{emb}'s wrist force sensor reads ({most:g} N): the stop never fires", span,
            f"give a force_threshold of at most {most:g} N, or none for no force stop "
            "(sensors.wrist_ft.max_force in the description sets this limit)"))


def _wrist_ft_targets() -> str:
    names = []
    for name in list_embodiments():
        try:
            if "wrist_ft" in require(name).capabilities:
                names.append(name)
        except EmbodimentError:
            continue
    return "/".join(names) or "a robot with a wrist force-torque sensor"


# --- builders, one per implementation --------------------------------------------------------


def transport(b: Build) -> dict[str, Any]:
    d = b.defaults
    return {
        "waypoints": _waypoints(b),
        "mode": b.get("movement", "mode"),
        "fixed_axes": list(b.get("fixed_axes") or []),
        "max_velocity": b.get("velocity", "max_velocity"),
        "max_angular_velocity": d["max_angular_velocity"],
        "max_acceleration": b.get("acceleration", "max_acceleration"),
        "force_threshold": _force_threshold(b, pads_feel_load=bool(d["hold"])),
        "position_tolerance": d["position_tolerance"],
        "orientation_tolerance": d["orientation_tolerance"],
        "hand_shape": hand_shape(b, d.get("hand_shape")),
        "hold": bool(d["hold"]),
    }


def place(b: Build) -> dict[str, Any]:
    max_distance = b.defaults["max_distance"]
    if b.path:
        _path_waypoints(b)  # only checked: the place controller moves down to contact
    if b.entry is not None:
        max_distance = round(max(b.entry[2] - _rest_height(b), 0.0) + PLACE_MARGIN, 6)
    _resolved(b)  # without a wrist F/T the place feels the pads' load (its own threshold)
    return {
        "velocity": b.get("velocity"),
        "force_threshold": b.get("force_threshold"),
        "max_distance": max_distance,
        "direction": geometry.vec(b.defaults["direction"]),
        "hold": bool(b.defaults["hold"]),
    }


def release(b: Build) -> dict[str, Any]:
    pre = _release_preshape(b)
    return {
        "hand_shape": hand_shape(b, b.defaults["hand_shape"]),
        "open_time": b.defaults["open_time"],
        "retreat_velocity": b.get("velocity", "retreat_velocity"),
        "retreat_distance": b.get("distance", "retreat_distance"),
        "force_threshold": _force_threshold(b, pads_feel_load=False),
        "clear_opening": pregrasp_size(b, pre),
        "clear_preshape": pre,
        "jammed_shape": b.defaults["jammed_shape"],
    }


def _release_preshape(b: Build) -> str | None:
    """The concrete preshape of the grasp that took the released object (None when unknown or
    the hand has none): a release opens back along it, only as far as `clear_opening`, and opens
    fully after its retreat (controllers/release.py)."""
    if b.held_shape is None:
        return None
    wanted = b.held_shape
    if not wanted:  # the grasp kept its controller's default shape
        mapped = b.embodiment.primitive("grasp") or {}
        controller = b.embodiment.data["controllers"].get(mapped.get("controller"), {})
        wanted = (controller.get("defaults") or {}).get("hand_shape") or ""
    emb = b.embodiment
    grasp = emb.fallbacks.get(wanted, wanted).removesuffix("_preshape")
    pre = f"{grasp}_preshape"
    pre = pre if pre in emb.shapes else emb.fallbacks.get(pre, "")
    pre = b.shape_overrides.get(pre, pre)   # the preshape the grasp opened to (hook)
    return pre if pre in emb.shapes else None


def _holds(b: Build) -> str:
    """What a grip holds, worded for the hand's kind: two jaws press the object from two sides;
    a hand's opposition groups (the BH8-282's F3 against F1 and F2) press it from the two sides
    of a group, the side pressing less setting the normal force: either way friction holds
    about 2 x grip x the pads' friction."""
    hand = b.embodiment.data["hand"]
    if hand.get("kind") == "parallel":
        return "friction on both jaws' pads holds about 2 x grip x the pads' friction"
    groups = [g.get("sides") or () for g in hand.get("opposition") or ()]
    sides = " against ".join(" and ".join(side) for side in groups[0]) if groups else ""
    return ("friction where the opposing fingertips press" + (f" ({sides})" if sides else "")
            + " holds about 2 x grip x the pads' friction")


def _grip_force(b: Build) -> Any:
    """The state's grip_force, after checking the hand can press it (MPC203 if not): the
    parallel grasp succeeds once the pads read within 15 % of it, and the hand's motors
    saturate at `hand.max_force` per finger, so a grip above that never settles ("no stable
    grasp in 5 s" at run time); the three-finger grasps (robust and naive) squeeze at most
    `hand.max_force` a fingertip too (force adaptation raises the squeeze to it, no further)."""
    asked = b.state.params.get("grip_force")
    most = float(b.embodiment.data["hand"].get("max_force", math.inf))
    if asked is not None and float(asked) > most:
        emb = b.embodiment.name
        b.error(BAD_VALUE, f"{b.where} asks for a grip_force of {float(asked):g} N, but {emb}'s "
                f"hand presses at most {most:g} N a finger (hand.max_force)",
                b.state.param_span("grip_force"),
                f"give grip_force at most {most:g} N ({_holds(b)}), or compile for a robot "
                "with a stronger hand")
    return b.get("grip_force")


def _check_opening(b: Build) -> None:
    """MPC350 / MPC507 for the state's object against the hand's opening (opening.py), at the
    roll the grasp closes at (grasp_pose)."""
    if b.obj is None or not b.kinematic:
        return
    from mpc.lower.jaws import open_shape
    from mpc.lower.opening import check_opening

    check_opening(b, b.obj, grasp_pose(b, b.obj)[1], open_shape(b), PREGRASP_MARGIN)
    if not any(d.code.code == "MPC350" for d in b.diagnostics):
        from mpc.lower.approach import check_pads

        check_pads(b, b.obj)  # MPC351: the pads reach enough of it from the grasp point


def grasp(b: Build) -> dict[str, Any]:
    _check_opening(b)
    return {
        "hand_shape": hand_shape(b, b.defaults["hand_shape"]),
        "contact_force": b.defaults["contact_force"],
        "grip_force": _grip_force(b),
        "close_velocity": b.get("velocity", "close_velocity"),
        "settle_time": b.defaults["settle_time"],
        "approach_to": grasp_point(b),
    }


def grasp_point(b: Build) -> list[float] | None:
    """Where the tool point closes on the state's object: where a guarded move to the object
    would put it (the `move` primitive's guarded `stand_off`, deeper for a palm that would
    touch: `_palm_clear`), the pose every shipped task grasps from; None without an object. A
    parallel grasp entered from a farther stand-off first moves there (controllers/grasp.py)."""
    if b.obj is None:
        return None
    move = b.embodiment.primitive("move") or {}
    distance = tips_in(b, b.obj, float((move.get("stand_off") or {}).get("guarded", 0.0)))
    centre, _ = grasp_pose(b, b.obj)
    return geometry.stand_off(centre, b.obj.approach, palm_clear(b, b.obj, distance))


def object_width(obj: EnvObject | None) -> float | None:
    """The object's largest horizontal extent (m) from its description; None for a mesh."""
    size = None if obj is None else obj.data.get("size")
    if obj is None or not size:
        return None
    if obj.shape == "box" and len(size) >= 2:
        return float(max(size[0], size[1]))
    if obj.shape in ("cylinder", "sphere"):
        return 2.0 * float(size[0])
    return None


def pregrasp_size(b: Build, shape: str | None = None) -> float | None:
    """Table 3's pregrasp size: the ASM's, else the catalogue's, else the object's estimated width
    plus PREGRASP_MARGIN a side (None, the preshape's own opening, when neither is known)."""
    given = b.get("pregrasp_size")
    if given is not None:
        return float(given)
    if shape is not None and shape.removesuffix("_preshape") in (
            name.removesuffix("_preshape") for name in b.shape_overrides.values()):
        # a shape the hook substitutes opens to its own preshape: the two-finger pinch's pads
        # are vertical only there; narrowed to the width + 2 x PREGRASP_MARGIN (6 cm for a 2 cm
        # cube) they lean 62 deg and the fingertips reach 1.5 cm inside the faces' opening
        # (uji.urdf: the hand's pregrasp sizes measure pad faces), landing on a small object's
        # top under an 8 mm error; from the preshape (23.7 cm) they sweep down to the table first
        return None
    width = object_width(b.obj)
    return None if width is None else round(min(width + 2 * PREGRASP_MARGIN, 1.0), 6)


def robust_grasp(b: Build) -> dict[str, Any]:
    _check_opening(b)
    d = b.defaults
    shape = hand_shape(b, d["hand_shape"])
    return {
        "hand_shape": shape,
        "vx": d["vx"],
        "vz": b.get("velocity", "vz"),
        "torque_threshold": d["torque_threshold"],
        "fz_threshold": d["fz_threshold"],
        "contact_force": d["contact_force"],
        "grip_force": _grip_force(b),
        "max_approach": d["max_approach"],
        "pregrasp_size": pregrasp_size(b, shape),
    }


def naive_grasp(b: Build) -> dict[str, Any]:
    _check_opening(b)
    d = b.defaults
    shape = hand_shape(b, d["hand_shape"])
    return {
        "hand_shape": shape,
        "max_approach": d["max_approach"],
        "contact_force": d["contact_force"],
        "grip_force": _grip_force(b),
        "pregrasp_size": pregrasp_size(b, shape),
        "approach_to": grasp_point(b),
    }


def slide(b: Build) -> dict[str, Any]:
    d = b.defaults
    force_range = b.state.params.get("force_range") or (d["force_min"], d["force_max"])
    return {
        "target": _last_target(b),
        "mode": b.get("movement", "mode"),  # the hand's orientation is held whatever the mode
        "force_min": force_range[0],
        "force_max": force_range[1],
        "velocity": b.get("velocity"),
        "down_velocity": d["down_velocity"],
        "position_tolerance": d["position_tolerance"],
        "hand_shape": hand_shape(b, d["hand_shape"]),
        **_drag_estimate(b),
    }


def _drag_estimate(b: Build) -> dict[str, Any]:
    """What the planner knows of the slid object (controllers/slide.py checks that the hand
    really drags it): `object_weight` (N, its mass), `drag_friction` (the Coulomb coefficient
    between it and the surface: Bullet's combined friction, the product of the two, each
    DEFAULT_FRICTION unless given), `grip_friction` (between the hand's pads and the object:
    `hand.pad_friction` x the object's; None where the description gives no pad friction) and
    `drop_limit` (m: half its height; a hand that sinks this far below where it pressed on the
    object has slid off it). None without an object."""
    obj = b.obj
    if obj is None:
        return {"object_weight": None, "drag_friction": None, "grip_friction": None,
                "drop_limit": None}
    surface = b.environment.surface or {}
    own = float(obj.data.get("friction", DEFAULT_FRICTION))
    mu = own * float(surface.get("friction", DEFAULT_FRICTION))
    pad = b.embodiment.data["hand"].get("pad_friction")
    half = geometry.extent_along(obj.shape, obj.data.get("size") or (), obj.orientation[2],
                                 (0.0, 0.0, 1.0), obj.orientation)
    return {"object_weight": round(float(obj.data.get("mass", DEFAULT_MASS)) * GRAVITY, 6),
            "drag_friction": round(mu, 6),
            "grip_friction": None if pad is None else round(own * float(pad), 6),
            "drop_limit": None if half is None else round(half, 6)}


def generic(b: Build) -> dict[str, Any]:
    """An implementation without a builder of its own: its defaults, each overridden by the ASM
    parameter of the same name; `hand_shape` with fallbacks; `waypoints` from the path."""
    params = {key: b.get(key) for key in b.defaults}
    if "hand_shape" in params:
        params["hand_shape"] = hand_shape(b, b.defaults["hand_shape"])
    if "path" in getattr(PRIMITIVE.get(b.state.type), "parameters", ()):
        params["waypoints"] = _waypoints(b)
    return params


BUILDERS: dict[str, Callable[[Build], dict[str, Any]]] = {
    "transport": transport,
    "place": place,
    "release": release,
    "grasp": grasp,
    "robust_grasp": robust_grasp,
    "naive_grasp": naive_grasp,
    "slide": slide,
}


def build(implementation: str, b: Build) -> dict[str, Any]:
    """The concrete parameters of `implementation` for the state in `b`: every catalogue default
    (the controller reads nothing else), the builder's values from the state over them, and
    the object."""
    params = {**b.defaults, **BUILDERS.get(implementation, generic)(b)}
    params["object"] = b.obj.name if b.obj else None
    params["object_pose_estimate"] = _pose_estimate(b.obj)
    return params
