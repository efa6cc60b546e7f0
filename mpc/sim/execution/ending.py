"""Simulation stage: which transitions of a state can still fire once its primitive has ended.

When a controller returns SUCCESS or FAILURE the arm holds still and the runner keeps
evaluating the state's transitions; the run ends as soon as none of them can fire any more. A
transition can fire while each of its events holds or can still come to hold:

- `success` only after SUCCESS, `failure` only after FAILURE: the status is final;
- `timeout` always: the clock runs on, so its duration elapses (or has);
- an event an injection is still due to force, until it is injected; one an injection blocks
  (`success` under an injected hardware_failure, `grasp_stable` under grasp_lost) never;
- every other event (grasp_stable, grasp_lost, hardware_failure: sensor events) for the longest
  debounce of its detectors after the end, so that it is evaluated at least once with the
  primitive over (a debounced detector needs that long to confirm what it reads), and after
  that for as long as it holds: the arm and hand hold their commands, so what the sensors read
  then stays (a transport that ended holding the object keeps `grasp_stable`, and a
  `{timeout, grasp_stable}` transition fires when its clock runs out). One that does not hold
  by then will not come to: nothing new comes to the sensors, so a transition on
  hardware_failure alone does not keep a run alive until the maximum time.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import Any

from mpc.sim.execution.controllers.base import Status
from mpc.sim.execution.detectors import Condition

STATUS_EVENTS = {"success": Status.SUCCESS, "failure": Status.FAILURE}
CLOCK_EVENTS = ("timeout",)
ENDED = {Status.SUCCESS: "succeeded", Status.FAILURE: "failed"}

Transitions = Sequence[tuple[Mapping[str, Any], Sequence[Condition]]]


def settle_time(condition: Condition) -> float:
    """Seconds after the end a sensor event stays live: its detectors' longest debounce."""
    return max((float(d.params.get("debounce", 0.0)) for d, _ in condition.detectors),
               default=0.0)


def why_dead(condition: Condition, status: Status, since_end: float,
             due: Collection[str]) -> str:
    """Why `condition` can never hold again in this stay, or "" while it still can."""
    event = condition.event
    if condition.forced:
        return ""
    if condition.suppressed:
        return f"{event} is blocked by the injected fault"
    if event in STATUS_EVENTS:
        wanted = STATUS_EVENTS[event]
        return "" if status is wanted else f"the primitive {ENDED[status]}"
    if event in CLOCK_EVENTS or event in due:
        return ""
    if since_end >= settle_time(condition) - 1e-9 and not condition.last:
        return f"{event} did not hold after the primitive ended"
    return ""


def blocked(transitions: Transitions, status: Status, since_end: float,
            due: Collection[str] = ()) -> list[str]:
    """Per transition, why it can no longer fire; [] when one of them still can. A state
    without transitions is blocked with no reasons to give: ["it has no transitions"]."""
    reasons = []
    for tr, conditions in transitions:
        why = next((w for c in conditions if (w := why_dead(c, status, since_end, due))), "")
        if not why:
            return []
        events = ", ".join(e["event"] for e in tr["events"])
        reasons.append(f"to '{tr['destination']}' on {{{events}}}: {why}")
    return reasons or ["it has no transitions"]


def reason(state: Mapping[str, Any], status: Status, why: str, reasons: Sequence[str]) -> str:
    """The trace's reason for a run that ends because no transition can fire any more."""
    what = f"controller '{state['controller']}' {ENDED[status]} in state '{state['name']}'"
    if status is Status.FAILURE:
        what += f" ({why})"
    return f"{what} and no transition can fire any more: {'; '.join(reasons)}"
