"""Failure rules without simulation: the `failure` event, transition priority and the overlap
check (MPC110), force thresholds a robot cannot feel (MPC302), and which transitions of an
ended primitive can still fire (mpc.sim.execution.ending)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from mpc.asm import load
from mpc.asm import vocabulary as v
from mpc.check import validate_bytes
from mpc.lower import compile_asm, list_embodiments
from mpc.lower.embodiment import require
from mpc.sim.execution.controllers.base import Status
from mpc.sim.execution.detectors import Condition, Detector
from mpc.sim.execution.ending import blocked
from tests.test_lower import make_asm


def validate(transitions: list[tuple[str, list[Any]]]) -> list[Any]:
    """Diagnostics of a grasp state `a` with `transitions` (destination, events) to terminals."""
    data = {"statemachine": {
        "states": [{"name": "a", "type": "grasp"}, {"name": "s", "type": "success"},
                   {"name": "f", "type": "failure"}, {"name": "r", "type": "failure"}],
        "transitions": [{"origin": "a", "destination": d, "events": e} for d, e in transitions]}}
    _, diags = validate_bytes(yaml.safe_dump(data).encode(), "t.yaml")
    return [d for d in diags if d.code.code in ("MPC110", "MPC114")]


TIMEOUT = {"timeout": {"duration": 5}}
FEEL = {n: "wrist_ft" in require(n).capabilities for n in list_embodiments()}
NO_WRIST_FT = [n for n, has in FEEL.items() if not has]  # melfa


# --- the vocabulary ------------------------------------------------------------------------------


def test_failure_is_an_event_that_excludes_success() -> None:
    assert "failure" in v.EVENTS and v.exclusive({"success"}, {"failure"})
    assert not v.exclusive({"failure"}, {"timeout"})  # a timeout can still fire after a failure
    [impossible] = validate([("s", ["success", "failure"]), ("f", [TIMEOUT])])
    assert impossible.code.code == "MPC114"


def test_priority_hardware_failure_then_failure_then_the_rest() -> None:
    assert v.priority({"timeout", "hardware_failure"}) < v.priority({"failure"})
    assert v.priority({"failure", "grasp_stable"}) < v.priority({"timeout"})
    assert v.priority({"timeout"}) == v.priority({"grasp_lost"}) == len(v.PRIORITY)


# --- the overlap check (MPC110) ----------------------------------------------------------------


@pytest.mark.parametrize("events", [["hardware_failure"], ["failure"]])
def test_a_timeout_and_a_failure_may_go_to_different_states(events: list[str]) -> None:
    assert validate([("s", ["success"]), ("f", [TIMEOUT]), ("r", events)]) == []


def test_transitions_of_the_same_priority_still_overlap() -> None:
    [d] = validate([("f", ["hardware_failure"]), ("r", ["hardware_failure", "grasp_lost"])])
    assert d.code.code == "MPC110"
    assert d.hint == "make them exclusive: add grasp_stable to the transition to 'f'"


@pytest.mark.parametrize(("pair", "hint"), [
    ((["success", "grasp_stable"], ["success"]),
     "make them exclusive: add grasp_lost to the transition to 'f'"),
    (([TIMEOUT], ["grasp_lost"]),
     "make them exclusive: add grasp_stable to the transition to 'f'"),
    (([TIMEOUT], [{"timeout": {"duration": 9}}]),
     "send them to the same state, or merge them: a transition fires when all its events hold"),
    ((["success"], ["success"]),
     "send them to the same state, or merge them: a transition fires when all its events hold"),
])
def test_the_overlap_hint_uses_the_events_involved(pair: tuple[list[Any], list[Any]],
                                                   hint: str) -> None:
    [d] = validate([("s" if pair[0][0] == "success" else "f", pair[0]),
                    ("f" if pair[0][0] == "success" else "r", pair[1])])
    assert d.code.code == "MPC110"
    assert d.hint == hint
    assert "grasp" not in hint or any("grasp" in str(e) for e in pair[0] + pair[1])


# --- force thresholds a robot cannot feel (MPC302) -----------------------------------------------


def one_state(state: dict[str, Any]) -> Any:
    states = [{"name": "hold", "type": "grasp"}, state] if state["type"] in v.CARRYING else [state]
    return make_asm(states)


@pytest.mark.parametrize("target", NO_WRIST_FT)
@pytest.mark.parametrize("state", [
    {"name": "s", "type": "push", "movement": "guarded", "force_threshold": 5.0,
     "path": [{"position": [0.3, 0.6, 0.1]}]},
    {"name": "s", "type": "move", "movement": "guarded", "force_threshold": 5.0,
     "path": [{"position": [0.3, 0.6, 0.1]}]},
    {"name": "s", "type": "release", "force_threshold": 2.0},
])
def test_a_force_threshold_the_robot_cannot_feel_is_a_compile_error(
        target: str, state: dict[str, Any]) -> None:
    asm = one_state(state)
    bundle, diags = compile_asm(asm, target)
    assert bundle is None
    [d] = [d for d in diags if d.code.code == "MPC302"]
    assert "force_threshold" in d.message and "no wrist force-torque sensor" in d.message
    others = "/".join(n for n, has in FEEL.items() if has)
    assert d.hint == (f"{target} has no wrist force sensor; remove force_threshold or compile "
                      f"for {others}")
    for other in (n for n, has in FEEL.items() if has):
        bundle, diags = compile_asm(asm, other)
        assert bundle is not None, diags


@pytest.mark.parametrize("target", NO_WRIST_FT)
def test_the_error_points_at_the_force_threshold(tmp_path: Path, target: str) -> None:
    task = tmp_path / "push.yaml"
    task.write_text("""statemachine:
  states:
    - name: push_it
      type: push
      movement: guarded
      path: [{position: [0.3, 0.6, 0.1]}]
      force_threshold: 5
    - {name: done, type: success}
    - {name: failed, type: failure}
  transitions:
    - {origin: push_it, destination: done, events: [success]}
    - {origin: push_it, destination: failed, events: [{timeout: {duration: 10}}]}
""")
    asm, diags = load(task)
    assert asm is not None, diags
    _, diags = compile_asm(asm, target)
    [d] = [d for d in diags if d.code.code == "MPC302"]
    assert (d.span.line, d.span.col) == (7, 7)


@pytest.mark.parametrize("target", NO_WRIST_FT)
def test_without_a_wrist_ft_a_force_is_felt_through_the_held_object(target: str) -> None:
    """A transport or place holds the object between the tactile pads: their load change is the
    force Eq. 3 stops on (the Melfa's Table 5 place)."""
    for state in ({"name": "s", "type": "transport", "movement": "guarded", "force_threshold": 5.0,
                   "path": [{"position": [0.3, 0.6, 0.1]}]},
                  {"name": "s", "type": "place", "force_threshold": 5.0,
                   "path": [{"position": [0.3, 0.6, 0.1]}]}):
        bundle, diags = compile_asm(one_state(state), target)
        assert bundle is not None, diags
        assert bundle["fsm"]["states"][1]["params"]["force_threshold"] == 5.0


# --- which transitions of an ended primitive can still fire --------------------------------------


class Fixed(Detector):
    """A detector with a fixed reading and an optional debounce."""

    def __init__(self, value: bool, debounce: float = 0.0) -> None:
        super().__init__({"debounce": debounce} if debounce else {}, None)  # type: ignore[arg-type]
        self.value = value

    def holds(self, probe: Any) -> bool:
        return self.value


def transition(*events: tuple[str, float]) -> tuple[dict[str, Any], list[Condition]]:
    conditions = [Condition(e, "all", [(Fixed(False, debounce), False)]) for e, debounce in events]
    return ({"destination": "next", "events": [{"event": e} for e, _ in events]}, conditions)


def test_status_events_are_final() -> None:
    assert blocked([transition(("success", 0))], Status.FAILURE, 0.0) == [
        "to 'next' on {success}: the primitive failed"]
    assert blocked([transition(("failure", 0))], Status.FAILURE, 9.0) == []
    assert blocked([transition(("failure", 0))], Status.SUCCESS, 0.0) == [
        "to 'next' on {failure}: the primitive succeeded"]


def test_a_timeout_keeps_a_state_alive_and_sensor_events_only_for_their_debounce() -> None:
    assert blocked([transition(("timeout", 0))], Status.FAILURE, 100.0) == []
    sensor = [transition(("grasp_lost", 0.1))]
    assert blocked(sensor, Status.FAILURE, 0.05) == []
    assert blocked(sensor, Status.FAILURE, 0.1) == [
        "to 'next' on {grasp_lost}: grasp_lost did not hold after the primitive ended"]
    assert blocked([transition(("hardware_failure", 0))], Status.FAILURE, 1 / 240) != []
    assert blocked([transition(("timeout", 0), ("grasp_stable", 0))], Status.FAILURE, 0.01) == [
        "to 'next' on {timeout, grasp_stable}: grasp_stable did not hold after the primitive "
        "ended"]


def test_an_injection_still_due_keeps_its_event_alive_and_a_blocked_one_is_dead() -> None:
    hardware = [transition(("hardware_failure", 0))]
    assert blocked(hardware, Status.FAILURE, 5.0, due={"hardware_failure"}) == []
    tr, [success] = transition(("success", 0))
    success.suppressed = True
    assert blocked([(tr, [success])], Status.SUCCESS, 0.0) == [
        "to 'next' on {success}: success is blocked by the injected fault"]
    assert blocked([], Status.FAILURE, 0.0) == ["it has no transitions"]


def test_grasp_lost_in_a_grasp_state_waits_for_the_grasp_to_end() -> None:
    """A grasp that is still closing, searching or retrying has lost nothing: grasp_lost (the
    fingers closed on nothing) holds there only once the controller has ended, when its
    FAILURE holds too and `failure` wins by priority; elsewhere it holds at once."""
    from mpc.sim.execution.detectors import Probe

    lost = Condition("grasp_lost", "any", [(Fixed(True), False)])
    probe = Probe(None)  # type: ignore[arg-type]
    assert lost.holds(probe)  # a transport's grasp_lost: at once
    lost.after_end = True  # what the runner sets in a grasp primitive's state
    assert not lost.holds(probe)
    probe.status = Status.FAILURE
    assert lost.holds(probe)
    lost.forced, probe.status = True, Status.RUNNING
    assert lost.holds(probe)  # an injected grasp_lost is not held back
    assert v.priority({"failure"}) < v.priority({"grasp_lost"})


def test_a_sensor_event_that_still_holds_keeps_its_transition_alive() -> None:
    """A transport that ended holding the object: `{timeout, grasp_stable}` (wait, then go on
    while still holding) must fire when the clock runs out. The run used to end 2 s into a 3 s
    wait on every robot, "grasp_stable did not hold after the primitive ended", with the object
    held (a user's hand-over task); an event that held when last sampled stays live, one that
    did not is dead after its debounce, as before."""
    tr, [timer, stable] = transition(("timeout", 0), ("grasp_stable", 0.1))
    stable.detectors = [(Fixed(True, 0.1), False)]
    probe = type("P", (), {"status": Status.SUCCESS})()
    assert stable.holds(probe)  # type: ignore[arg-type]
    assert blocked([(tr, [timer, stable])], Status.SUCCESS, 2.0) == []
    stable.detectors = [(Fixed(False, 0.1), False)]
    assert not stable.holds(probe)  # type: ignore[arg-type]
    assert blocked([(tr, [timer, stable])], Status.SUCCESS, 2.0) == [
        "to 'next' on {timeout, grasp_stable}: grasp_stable did not hold after the primitive ended"]
