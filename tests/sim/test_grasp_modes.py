"""Sec. 5.1 campaign trials, one per failure mode fixed in the grasp controllers: each seeded
trial failed before its fix and lifts its object now (a few seconds each)."""

from __future__ import annotations

from typing import Any

from mpc.experiment.grasp import grasp_trial


def trial(obj: str, controller: str, reading: str, seed: int) -> dict[str, Any]:
    return grasp_trial({"experiment": "grasp", "object": obj, "controller": controller,
                        "reading": reading, "estimate": "bbox", "seed": seed, "index": 0,
                        "condition": f"{controller}-{reading}"})


def test_the_naive_grasp_leaves_the_judgement_to_the_lift() -> None:
    """It failed on its own stability check ("a side of the grip under 5.0 N, pad forces
    [0.0, 4.37, 5.91] N") before the lift; it closed with only the stop force, so F1 stalled
    short of feeling it. Now it squeezes and the lift holds the box."""
    result = trial("box", "naive", "nominal", 2310941373)
    assert result["grasp"] == "success" and result["success"], result


def test_fingertips_on_the_table_are_the_support_not_an_off_centre_object() -> None:
    """The plate (1.5 cm): the fingertips reach the table before the palm meets its top; the
    three of them read as one contact 2.7 cm off the axis, which Eq. 1 "corrected" twice, off
    the plate, until the fingers closed on nothing. They lie among the fingertips below the
    estimate's centre: the support, so the sliding grasp (Eq. 2) closes on the plate."""
    result = trial("plate", "robust", "nominal", 2938572495)
    assert result["success"], result
