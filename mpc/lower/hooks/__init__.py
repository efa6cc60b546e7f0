"""Lowering: optional factory hooks, `mpc/lower/hooks/NAME.py`, named by `lowering_hook: NAME`.

A hook module may define, each taking `(state, obj, embodiment)` and returning None to keep
the description's choice:
  - `choose_controller(...) -> str | None`: a controller name from the catalogue;
  - `hand_shape(...) -> str | None`: the abstract hand shape when the state names none;
  - `shape_overrides(...) -> dict | None`: concrete shape -> the shape the object takes instead;
  - `clearing_shapes(...) -> dict | None`: for a grasp, its concrete grasp shape -> another whose
    preshape a move before the grasp takes when no roll of its own clears a known solid and the
    other's does (mpc/lower/jaws.py `_clearing`);
  - `too_wide_hint(...) -> str | None`: help put first in MPC350's hint for the state (uji: a
    long lying cylinder the two-finger pinch takes across its axis without the hand_shape).
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType


def load_hook(name: str) -> ModuleType | None:
    """The module mpc.lower.hooks.<name>, if there is one."""
    module = f"mpc.lower.hooks.{name}"
    if not name.isidentifier() or importlib.util.find_spec(module) is None:
        return None
    return importlib.import_module(module)
