"""Sec. 5.1 campaign trials, one per failure mode fixed in the grasp controllers: each seeded
trial failed before its fix and lifts its object now (a few seconds each)."""

from __future__ import annotations

from typing import Any

import pytest

from mpc.experiment import grasp as grasp_module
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


def test_fingertips_on_the_table_are_the_support_not_an_off_centre_object(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The plate (1.5 cm): the fingertips reach the table before the palm meets its top; the
    three of them read as one contact 2.7 cm off the axis, which Eq. 1 "corrected" twice, off
    the plate, until the fingers closed on nothing. They lie among the fingertips below the
    estimate's centre: the support, so the sliding grasp (Eq. 2) closes on the plate. (What
    is checked is the grasp, not the lift: whether a two-finger pinch of a 1.5 cm plate then
    survives the lift is another failure mode.)"""
    result, notes = logged_trial(monkeypatch, "plate", "nominal", 2938572495)
    assert any(": the support, " in n for n in notes), notes
    assert not any("off-centre; backing off" in n for n in notes), notes
    assert result["grasp"] == "success", result


def test_force_adaptation_raises_the_squeeze_when_a_side_feels_too_little() -> None:
    """The teddy: a side's pads felt under 5 N at grip_force (the finger pressed partly with
    its link beside the pad) and the grasp was given up as a lost finger; force adaptation now
    raises the squeeze to the hand's maximum once and checks again."""
    result = trial("teddy", "robust", "nominal", 2881088365)
    assert result["success"], result


def test_the_pad_reaches_the_fingertip_that_meets_a_small_object() -> None:
    """The duck: the curled fingertips met it with the distal links' last 2 mm beyond the pads,
    unsensed ("finger lost (only ['F3'] touch)"); the pads now reach 1 mm short of the end,
    so a contact whose normal is over atan(1/4) = 14 degrees off the finger's axis is felt."""
    result = trial("duck", "robust", "nominal", 345225998)
    assert result["success"], result


def test_a_contact_that_moves_with_the_hand_is_the_support(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The duck with +-5 cm, +-15 deg: F2's fingertip met the table beside it, above the
    (perturbed) estimate's centre, so Eq. 1 "corrected" towards it twice and the close found
    nothing. After one correction the contact read where it read before (a plane meets the
    same fingertip wherever the hand is; a point of the object would read the shift nearer
    the axis): the support, and the hand closes there (Eq. 2). (What is checked is that
    judgement: with the 6 cm/s approach this trial's close then loses a finger, which the
    retries handle or not; the lift is another failure mode.)"""
    _, notes = logged_trial(monkeypatch, "duck", "perturbed", 2113983218)
    grasp = [n for n in notes if "robust_grasp: align" in n]
    assert "off-centre; backing off" in grasp[0], notes
    assert "where it read before the last correction: the support, 1 correction(s)" in \
        grasp[1], notes


def test_a_tilted_hand_turns_about_its_fingertip_on_the_support(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The thin blob with +-5 cm, +-15 deg: one fingertip met the table, the others passed
    over the blob 2-4 cm above it and the fingers closed on nothing. The hand now turns
    about that fingertip until a second contact presses, then closes (Eq. 2) on the blob.
    (Campaign seed 0's blob_thin trial 2: the trial this test first used no longer levels
    since the retries changed.)"""
    result, notes = logged_trial(monkeypatch, "blob_thin", "perturbed", 3441243266)
    grasp = [n for n in notes if "robust_grasp: align" in n]
    assert "turning about it to level the fingertips" in grasp[1], notes
    assert "about the fingertip, contact centred" in grasp[2], notes
    assert result["success"], result


def test_the_levelling_ends_once_the_pivot_stands_above_another_fingertip(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The thin box with +-5 cm, +-15 deg (campaign seed 0's trial 5): a fingertip on its top,
    taken for the support, was the pivot of a levelling turn that went on to 34 deg (3 s)
    before the turn's end found the others below it. The pivot is judged every tick now:
    the turn ends at 13 deg (1.1 s), the pivot on the object, and Eq. 1 corrects over it."""
    _, notes = logged_trial(monkeypatch, "thin_box", "perturbed", 760159103)
    ended = [n for n in notes if "is after turning" in n]
    assert ended, notes
    angle = float(ended[0].split("after turning ")[1].split(" deg")[0])
    assert angle < 20.0, ended[0]


def test_a_retry_beside_the_object_backs_off_to_the_pregrasp_height(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The box with +-5 cm, +-15 deg (campaign seed 0's trial 6): the close lost a finger, F1
    alone pressing the box's side; the retry backed off 3 cm from the Eq. 2 height, reopened
    and moved 4.8 cm across the hand into the box's side, which fell over (no later close
    found it). The retry now backs off to the pre-grasp height before it reopens and moves,
    and the next close lifts the box."""
    result, notes = logged_trial(monkeypatch, "box", "perturbed", 3314348056)
    assert any("finger lost (only ['F1'] touch): back off to the pre-grasp height" in n
               for n in notes), notes
    assert result["success"], result


def test_force_adaptation_does_not_raise_a_squeeze_that_cannot_hold(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The box with +-5 cm, +-15 deg (campaign seed 0's trial 5): F1 and F3 stopped on it with
    no pad feeling anything at 10 N (pads [0.0, 0.0, 0.0] N), and force adaptation raised the
    squeeze to 20 N for another 0.5 s, a push no pad felt (a thin box tipped from 27 to 77 deg
    so). A side under 5 x 10 / 20 = 2.5 N cannot reach the 5 N hold level at 20 N: the finger
    is lost at once. (Since a stopped finger whose pad reads 0 N no longer touches, F3 there
    does not oppose F1 and the close is a finger lost before force adaptation: either way the
    first retry comes with no raise.)"""
    _, notes = logged_trial(monkeypatch, "box", "perturbed", 528351220)
    retry = [i for i, n in enumerate(notes) if "(retry 1)" in n]
    assert retry, notes
    assert "finger lost" in notes[retry[0]], notes
    assert not any("squeezing with 20.0 N" in n for n in notes[:retry[0]]), notes


def logged_trial(monkeypatch: pytest.MonkeyPatch, obj: str, reading: str, seed: int,
                 controller: str = "robust") -> tuple[dict[str, Any], list[str]]:
    """A trial and the notes of its controllers (the grasp's and the lift's)."""
    notes: list[str] = []
    drive = grasp_module.drive

    def logged(*args: Any, **kwargs: Any) -> str:
        status = drive(*args, **kwargs)
        notes.extend(args[4])
        return status

    monkeypatch.setattr(grasp_module, "drive", logged)
    return trial(obj, controller, reading, seed), notes


def test_pads_that_push_a_flat_object_out_of_the_hand_are_no_stable_grasp(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The plate: pads [11.05, 8.0, 6.94] N once read stable and the lift lost the plate at
    its top: the pads pressed the plate's top (force vectors along the approach, more out of
    the hand than friction holds) while the distal links' ends pinched its edges. That is no
    stable grasp: here the test lift's pads [10.13, 5.53, 7.62] N push 13.7 N out where
    friction holds 6.5 N, and the hand re-grasps, turned a quarter turn, with the pinch."""
    result, notes = logged_trial(monkeypatch, "plate", "nominal", 2302983042)
    assert any("out of the hand" in n and "turn 90 deg" in n for n in notes), notes
    assert result["success"], result


def test_a_lift_whose_pads_feel_nothing_fails(monkeypatch: pytest.MonkeyPatch) -> None:
    """The plate, naive grasp (the robust grasp's test lift now catches the thin blob's slip
    this test used): the grasp squeezed, the plate slipped out at the start of the lift, and
    the lift (transport, hold) reported success with nothing held. Its hold check ends it
    with "grasp lost" once every pad has felt nothing for 0.1 s."""
    result, notes = logged_trial(monkeypatch, "plate", "nominal", 2038394635, "naive")
    assert result["grasp"] == "success" and result["lift"] == "failure", result
    assert any("transport: grasp lost" in n for n in notes), notes


def test_the_test_lift_judges_the_grip_off_the_support(monkeypatch: pytest.MonkeyPatch) -> None:
    """The plate: pads that read stable at the table ([0.0, 7.1, 5.3] N) held it pressed into
    the table, whose reaction added to their forces, and it slipped out in the lift. The grasp
    now lifts it 1.5 cm and judges it there (here every pad read 0.0 N once off the table),
    re-grasps a quarter turn round, and the lift holds. (The trial that showed it, seed
    184603765, passes that rule since the approach runs at 6 cm/s and fails another, every
    pad tilted over the plate's edges; this one, campaign seed 0's plate index 5, fails it
    first.)"""
    result, notes = logged_trial(monkeypatch, "plate", "nominal", 2174614079)
    assert any("grasp not stable: test lift" in n for n in notes), notes
    assert any("after a test lift" in n for n in notes), notes
    assert result["success"], result


def test_the_pad_wraps_the_fingertips_end() -> None:
    """The teddy: the fingers closed along the table and met its limbs with the distal links'
    unsensed ends, the pads felt 0.2 N and the grasp "closed on nothing". The pads now wrap
    the fingertips' ends (as the BH8-282's fingertip cells reach its very tip), and the
    firmware stops a finger on its pad's force across the hand, not on the support under the
    fingertip."""
    result = trial("teddy", "robust", "nominal", 3757798638)
    assert result["success"], result


def test_a_lone_fingertip_above_another_rests_on_the_object(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The sphere with +-5 cm, +-15 deg (the estimate 3.9 cm too high): a fingertip met the
    sphere's shoulder below the estimate's centre and the contact was taken for the support;
    the fingers closed over the sphere's top on nothing. Another fingertip lay over 1 cm below
    it, and no fingertip reaches below one resting on the support: the object, corrected
    over with Eq. 1."""
    result, notes = logged_trial(monkeypatch, "sphere", "perturbed", 1219467229)
    assert any("above another fingertip" in n and "the object, not the support" in n
               for n in notes), notes
    assert result["success"], result


def test_the_finger_lost_shift_aims_at_the_object_beyond_the_pad(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The mug with +-5 cm, +-15 deg lay across the closing axis beyond F1 (25 mm off the
    axis); only F1's pad felt it, pushed back towards the axis. The shift used to stop at the
    pad (y +0.025 m, the mug still outside the fingers); it now goes half the estimated width
    beyond the pad, against the pad's force, and the next close grasps the mug."""
    result, notes = logged_trial(monkeypatch, "mug", "perturbed", 2780218057)
    lost = [n for n in notes if "finger lost (only ['F1'] touch)" in n]
    assert lost and float(lost[0].split(" y ")[1].split()[0]) > 0.04, notes
    assert result["success"], result


def test_a_close_on_nothing_with_nothing_located_searches_across_the_closing_axis(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A close found nothing and no contact lay off the axis; instead of failing (or moving
    half-way over the contact taken for the support), the hand turns a quarter turn about the
    approach and closes again across the first close's strip. (The thin box with +-5 cm,
    +-15 deg, campaign seed 0's trial 1: the box trial this test used loses a finger first
    since force adaptation gives up a side that no raise can bring to the hold level.)"""
    _, notes = logged_trial(monkeypatch, "thin_box", "perturbed", 2513444990)
    assert any("turn 90 deg about the approach and close across" in n for n in notes), notes


def test_the_pregrasp_margin_is_the_lowerings() -> None:
    """beyond_pads halves the estimated width as the pregrasp size less the lowering's margin."""
    from mpc.lower.params import PREGRASP_MARGIN
    from mpc.sim.execution.controllers import robust_grasp
    assert robust_grasp.PREGRASP_MARGIN == PREGRASP_MARGIN


def test_a_pad_pressing_the_objects_rim_is_no_stable_grasp(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The plate (campaign seed 0's nominal index 3, at a 55 deg yaw): the test lift read pads
    [5.44, 10.24, 22.6] N squeezing 11.3 N, which passed both rules; F1's pad pressed the
    plate's rim with its face, its normal tilted 27 deg out of the palm plane while F2's, on
    the same side, lay in it (-1 deg), and the plate turned about the other pads in the hold
    after the lift until it fell. A pad tilted past atan(hold_fraction x mu) = 26 deg beside a
    flat one now makes the hand re-grasp a quarter turn round with the pinch, and it holds."""
    result, notes = logged_trial(monkeypatch, "plate", "nominal", 2715649353)
    assert any("F1's pad tilted 27 deg" in n and "presses the object's rim" in n
               and "turn 90 deg" in n for n in notes), notes
    assert result["success"], result


def test_pads_all_tilted_over_a_flat_objects_edges_are_no_stable_grasp(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The plate (campaign seed 0's nominal index 4, at a -11 deg yaw): every pad tilted 32-39
    deg out of the palm plane over the plate's edges; the test lift read pads [4.73, 4.38,
    7.46] N pushing 9.8 N out of the hand against 11.4 N of friction, which passed, and the
    plate crept out of the fingertips in the 15 cm lift. No pad's friction held its own push
    with the grip's margin (atan(hold_fraction x mu) = 26 deg): now that is no stable grasp,
    and the hand re-grasps a quarter turn round with the pinch, which holds."""
    result, notes = logged_trial(monkeypatch, "plate", "nominal", 184603765)
    assert any("every pad tilted past 26 deg" in n and "F1 39, F2 32, F3 37 deg" in n
               and "turn 90 deg" in n for n in notes), notes
    assert result["success"], result
