"""Experiment stage (Sec. 5): campaigns of simulated trials, their summaries and plots."""

from __future__ import annotations

from typing import Any

__all__ = ["run_cross_embodiment", "run_empty_box", "run_grasp"]


def run_grasp(*args: Any, **kwargs: Any) -> dict[str, Any]:
    """Sec. 5.1 (see mpc.experiment.grasp.run_grasp)."""
    from mpc.experiment.grasp import run_grasp as run

    return run(*args, **kwargs)


def run_empty_box(*args: Any, **kwargs: Any) -> dict[str, Any]:
    """Sec. 5.2 (see mpc.experiment.empty_box.run_empty_box)."""
    from mpc.experiment.empty_box import run_empty_box as run

    return run(*args, **kwargs)


def run_cross_embodiment(*args: Any, **kwargs: Any) -> dict[str, Any]:
    """Sec. 5.3 (see mpc.experiment.cross.run_cross_embodiment)."""
    from mpc.experiment.cross import run_cross_embodiment as run

    return run(*args, **kwargs)
