"""The user model fitted to logged dialogues recovers the rates the users answered with."""

from __future__ import annotations

import numpy as np
import pytest

from seeask.dialogue_log import DialogueRecord, Outcome, ParsedAnswer, TurnRecord
from seeask.sim.bench.fit_observations import FitError, check_calibration_seeds, fit, wilson


def _turn(kind: str, action: dict, response: str | None = None) -> TurnRecord:
    parsed = ParsedAnswer(response=response, description=None) if kind == "answer" else None
    return TurnRecord(
        kind=kind, user="...", parsed=parsed, robot="...", action=action, belief={}, questions_asked=0
    )


def _dialogue(rng: np.random.Generator, error: float, asks: int, kind: str) -> DialogueRecord:
    """A logged dialogue whose user answers ``asks`` yes/no questions about one object of four, each wrong
    with probability ``error``; the object asked about is the target a quarter of the time."""
    ids = ["a", "b", "c", "d"]
    target = str(rng.choice(ids))
    turns = [_turn("instruct", {"kind": "say"})]
    for _ in range(asks):
        asked = str(rng.choice(ids))
        action = (
            {"kind": "point", "target": asked}
            if kind == "point"
            else {"kind": "ask", "question": "do_you_mean", "target": asked}
        )
        turns[-1] = turns[-1].model_copy(update={"action": action})
        truthful = asked == target
        says_yes = truthful if rng.random() >= error else not truthful
        turns.append(_turn("answer", {"kind": "say"}, "yes" if says_yes else "no"))
    return DialogueRecord(
        id="synthetic",
        scene={},
        config={},
        turns=turns,
        outcome=Outcome(finished=False, grasped=None, questions=asks, target=target),
    )


def test_a_fitted_user_error_recovers_the_rate_the_user_erred_at():
    rng = np.random.default_rng(0)
    records = [_dialogue(rng, 0.15, 5, "do_you_mean") for _ in range(600)]
    fitted = fit(records)["user_error"]
    assert fitted["n"] == 3000
    assert abs(fitted["rate"] - 0.15) < 0.02
    low, high = fitted["interval"]
    assert low < 0.15 < high and high - low < 0.03


def test_the_pointing_model_is_fitted_apart_from_spoken_questions():
    rng = np.random.default_rng(1)
    records = [_dialogue(rng, 0.0, 4, "do_you_mean") for _ in range(200)]
    records += [_dialogue(rng, 0.3, 4, "point") for _ in range(300)]
    report = fit(records)
    assert report["user_error"]["rate"] == 0.0 and report["user_error"]["interval"][1] < 0.01
    assert abs(report["pointing"]["rate"] - 0.3) < 0.04
    # a wrong "yes" is a yes about another object: its share among the yeses, not among all answers
    wrong_yes = report["pointing"]["wrong_yes"]
    # (P(yes) = 0.25 * 0.7 + 0.75 * 0.3 = 0.4, of which 0.225 is about another object: 0.5625)
    assert wrong_yes["n"] < report["pointing"]["n"] and abs(wrong_yes["rate"] - 0.5625) < 0.06


def test_answers_that_are_neither_yes_nor_no_and_dialogues_without_truth_are_left_out():
    rng = np.random.default_rng(2)
    unread = _dialogue(rng, 0.0, 3, "do_you_mean")
    unread.turns[1].parsed.response = None
    no_target = _dialogue(rng, 0.0, 3, "do_you_mean")
    no_target.outcome.target = None
    report = fit([unread, no_target, _dialogue(rng, 0.0, 3, "point")])
    assert report["answers_not_yes_or_no"] == 1 and report["dialogues_without_truth"] == 1
    assert report["user_error"]["n"] == 2 and report["pointing"]["n"] == 3
    with pytest.raises(FitError, match="nothing to fit"):
        fit([no_target])


def test_the_wilson_interval_is_the_textbook_one():
    low, high = wilson(3, 20)  # Wilson (1927) score interval of 3/20 at 95%: 0.0524 to 0.3604
    assert round(low, 4) == 0.0524 and round(high, 4) == 0.3604
    assert wilson(0, 10)[0] == 0.0


def test_the_fit_refuses_seeds_outside_the_calibration_range():
    assert check_calibration_seeds([0, 1, 2]) == [0, 1, 2]
    with pytest.raises(FitError, match="seeds 0-4"):
        check_calibration_seeds([3, 5])
    with pytest.raises(FitError, match="no seeds"):
        check_calibration_seeds([])
