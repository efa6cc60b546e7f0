"""Hands: one complete interface, a registry of kinds, names from the embodiment description."""

from __future__ import annotations

import ast
import inspect
import itertools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from mpc.lower.embodiment import DEFAULT_SHAPES, description, list_embodiments
from mpc.resources import data_dir
from mpc.sim.robot.hands import HANDS, Hand, Opposition, ThreeFingerHand, make_hand
from mpc.sim.robot.interface import Clock, RobotModel
from mpc.sim.robot.robot import Robot
from mpc.sim.world.world import World

ROOT = Path(__file__).resolve().parents[2]
CONTROLLERS = ROOT / "mpc" / "sim" / "execution" / "controllers"


def test_every_registered_hand_implements_the_whole_interface() -> None:
    assert Hand.__abstractmethods__ == {"close", "set_force"}
    for kind, cls in HANDS.items():
        assert issubclass(cls, Hand) and not cls.__abstractmethods__, kind
        assert cls.kind == kind
        for name, member in inspect.getmembers(Hand, inspect.isfunction):
            mine = getattr(cls, name)
            assert inspect.signature(mine).parameters.keys() == \
                inspect.signature(member).parameters.keys(), (kind, name)


def test_the_schema_knows_the_registered_kinds() -> None:
    schema = json.loads((data_dir("schemas") / "embodiment.schema.json").read_text())
    assert set(schema["$defs"]["hand"]["properties"]["kind"]["enum"]) == set(HANDS)
    assert set(DEFAULT_SHAPES) == set(HANDS)


def _before(touching: tuple[bool, ...], spread: float) -> bool:
    """The opposition rule the controllers had in code before it became data."""
    if len(touching) < 3:
        return sum(touching) >= 2
    return (touching[2] and (touching[0] or touching[1])) or (
        touching[0] and touching[1] and spread > 1.2)


@pytest.mark.parametrize("name", list_embodiments())
def test_declared_opposition_matches_the_rule_it_replaces(name: str) -> None:
    hand = description(name)["hand"]
    groups = [Opposition.from_data(o) for o in hand["opposition"]]
    fingers = list(hand["fingers"])
    for touching in itertools.product([False, True], repeat=len(fingers)):
        for spread in (0.0, 1.0, 1.2, 1.3, 3.0):
            by_name = dict(zip(fingers, touching, strict=True))
            got = any(g.holds(by_name, spread) for g in groups)
            assert got == _before(touching, spread), (touching, spread)


def test_hands_name_no_urdf_names() -> None:
    """Joint, link and pad names come from the description: no hand module spells one."""
    names: set[str] = set()
    for embodiment in list_embodiments():
        data = description(embodiment)
        hand = data["hand"]
        names |= set(hand["joints"]) | set(hand.get("rubber_links") or [])
        names |= set((hand.get("spread") or {}).values())
        names |= set(hand["fingers"]) | set(data["sensors"].get("tactile", {}).get("pads", []))
    folder = ROOT / "mpc" / "sim" / "robot" / "hands"
    for path in [*folder.glob("*.py"), *CONTROLLERS.glob("*.py")]:
        strings = {n.value for n in ast.walk(ast.parse(path.read_text()))
                   if isinstance(n, ast.Constant) and isinstance(n.value, str)}
        assert not strings & names, (path.name, strings & names)


def _hand_tests(tree: ast.AST) -> list[str]:
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            first = node.args[0] if node.args else None
            if node.func.id == "hasattr" or (node.func.id == "getattr" and not (
                    isinstance(first, ast.Name) and first.id == "self")):
                found.append(f"line {node.lineno}: {node.func.id}")
        if isinstance(node, ast.Attribute) and node.attr == "kind":
            found.append(f"line {node.lineno}: .kind")
    return found


def test_controllers_do_not_test_hands() -> None:
    assert _hand_tests(ast.parse("hasattr(hand, 'settled')\nx = robot.hand.kind == 'a'"))
    for path in CONTROLLERS.glob("*.py"):
        assert not _hand_tests(ast.parse(path.read_text())), path.name


ONE_PER_KIND = {description(n)["hand"]["kind"]: n for n in reversed(list_embodiments())}


@pytest.fixture(params=sorted(ONE_PER_KIND.values()))
def robot(request: pytest.FixtureRequest) -> Any:
    world = World({"surface": {"position": [0.3, 0.5], "size": [1.0, 1.0], "height": 0.0},
                   "objects": []}, seed=1)
    yield Robot(world, description(request.param))
    world.close()


def test_robot_and_world_offer_the_small_interfaces(robot: Robot) -> None:
    for protocol, obj in ((RobotModel, robot), (Clock, robot.clock)):
        members = set(protocol.__annotations__) | {
            n for n, _ in inspect.getmembers(protocol) if not n.startswith("_")}
        missing = [m for m in members if not hasattr(obj, m)]
        assert not missing, (protocol.__name__, missing)


def test_every_hand_answers_every_reading(robot: Robot) -> None:
    hand = robot.hand
    n = len(hand.finger_names)
    assert hand.finger_contacts(0.1) == [False] * n
    assert hand.pad_forces().shape == (n,) and not hand.pad_forces().any()
    assert not hand.opposed([False] * n) and hand.opposed([True] * n)
    pre, grasp = hand.grasp_shapes("pinch_grasp_preshape")
    assert grasp == hand.resolve_shape("pinch_grasp") and pre.endswith("preshape")
    assert hand.settled() in (True, False) and not hand.is_fully_closed()
    world = robot.world
    hand.close(hand.max_speed, 5.0, stop_force=0.5, shape=grasp)
    assert hand.stop_force == 0.5 and hand.closed
    for _ in range(int(3.0 / world.dt)):
        world.step()
    assert hand.settled() and hand.is_fully_closed()       # nothing between the fingers
    if isinstance(hand, ThreeFingerHand):
        assert hand.grasp_shape == grasp


def test_make_hand_reads_names_from_the_description(robot: Robot) -> None:
    hand_data = description(robot.name)["hand"]
    new = {old: f"X{k}" for k, old in enumerate(hand_data["fingers"])}
    renamed = {**hand_data, "fingers": {new[n]: f for n, f in hand_data["fingers"].items()},
               "opposition": [{**o, "sides": [[new[n] for n in side] for side in o["sides"]]}
                              for o in hand_data["opposition"]]}
    hand = make_hand(robot, renamed)
    assert hand.finger_names == [f"X{k}" for k in range(len(renamed["fingers"]))]
    assert hand.pad_links == [robot.link_index(f["pad"]) for f in renamed["fingers"].values()]
    assert np.array_equal(hand.joints, [robot.joint_index(j) for j in hand_data["joints"]])
    with pytest.raises(ValueError, match="no finger 'F9'"):
        make_hand(robot, {**hand_data, "opposition": [{"sides": [["F9"], list(new)]}]})
    with pytest.raises(ValueError, match="fingers"):
        make_hand(robot, {k: v for k, v in hand_data.items() if k != "fingers"})
