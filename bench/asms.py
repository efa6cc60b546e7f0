"""Generated ASMs for the benchmarks: a chain of guarded moves with timeouts."""

from __future__ import annotations

from typing import Any


def chain(n: int) -> dict[str, Any]:
    """n move states, each with a path, a success transition to the next and a timeout to the
    failure state; then a success and a failure state (n + 2 states, 2n transitions)."""
    states: list[dict[str, Any]] = [
        {"name": f"m{i}", "type": "move", "movement": "guarded" if i % 2 else "free",
         "path": [{"position": [0.1 + 0.3 * ((i * 7) % 10) / 10, 0.5, 0.2]}], "velocity": 0.2}
        for i in range(n)
    ]
    states += [{"name": "done", "type": "success"}, {"name": "failed", "type": "failure"}]
    transitions = []
    for i in range(n):
        nxt = f"m{i + 1}" if i + 1 < n else "done"
        transitions.append({"origin": f"m{i}", "destination": nxt, "events": [{"type": "success"}]})
        transitions.append({"origin": f"m{i}", "destination": "failed",
                            "events": [{"type": "timeout", "duration": 10.0}]})
    return {"name": f"chain{n}", "initial": "m0", "states": states, "transitions": transitions}


def warning_chain(n: int) -> dict[str, Any]:
    """`chain(n)` with the timeout kept on the first state only: every other move state draws
    a warning (MPC501, no failure exit), so the file has n - 1 diagnostics to print."""
    data = chain(n)
    data["transitions"] = [t for t in data["transitions"]
                           if t["destination"] != "failed" or t["origin"] == "m0"]
    return {**data, "name": f"warnings{n}"}
