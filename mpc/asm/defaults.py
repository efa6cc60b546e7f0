"""The default environment: used when an ASM describes no object (as the paper's Fig. 2 leaves out)."""

from __future__ import annotations

from typing import Any

# An object's or surface's lateral friction and an object's mass (kg) when its description
# gives none: the simulated world (mpc/sim/world/world.py) and the planner's estimates
# (mpc/lower/params.py: the friction a slide must overcome) use the same values.
DEFAULT_FRICTION = 0.8
DEFAULT_MASS = 0.1

# A table whose top is the task frame's z = 0, and a 5 x 5 x 10 cm box of 150 g where the
# bundled tasks expect the target object, approached from the top.
DEFAULT_ENVIRONMENT: dict[str, Any] = {
    "surface": {"position": [0.2, 0.55], "size": [1.0, 0.8], "height": 0.0},
    "objects": [
        {
            "name": "target",
            "shape": "box",
            "size": [0.05, 0.05, 0.10],
            "mass": 0.15,
            "position": [0.2, 0.6, 0.05],
            "orientation": [0.0, 0.0, 0.0],
            "approach": [0.0, 0.0, -1.0],
        }
    ],
}


def environment_or_default(asm_data: dict[str, Any]) -> dict[str, Any]:
    """The ASM's environment when it names objects, else the default one."""
    env = asm_data.get("environment") or {}
    return env if env.get("objects") else DEFAULT_ENVIRONMENT
