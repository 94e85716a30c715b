"""KnowNo's conformal rule: the threshold on a set small enough to check by hand, and the asking it drives."""

from __future__ import annotations

import numpy as np
import pytest

import seeask
from seeask.config import AgentConfig
from seeask.pomdp.conformal import conformal_quantile, prediction_set
from seeask.sim.bench.episode import EpisodeResult
from seeask.sim.bench.knowno import calibration


def test_the_quantile_of_nine_scores_by_hand():
    scores = [0.9, 0.1, 0.5, 0.3, 0.7, 0.2, 0.8, 0.4, 0.6]
    # n = 9: coverage 0.8 takes the ceil(10 x 0.8) = 8th smallest; 0.5 the 5th; 0.95 needs the 10th of 9
    assert conformal_quantile(scores, 0.8) == pytest.approx(0.8)
    assert conformal_quantile(scores, 0.5) == pytest.approx(0.5)
    assert conformal_quantile(scores, 0.95) == 1.0  # too few scores: every object stays in the set
    with pytest.raises(ValueError, match="coverage"):
        conformal_quantile(scores, 1.0)


def test_the_set_holds_every_object_at_least_one_minus_q_hat_likely():
    belief = np.array([0.05, 0.6, 0.25, 0.1])
    assert prediction_set(belief, 0.2).tolist() == [1, 2]  # likeliest first
    assert prediction_set(belief, 0.1).tolist() == [1, 2, 3]
    assert prediction_set(belief, 0.7).tolist() == []


def test_calibration_covers_the_target_in_the_share_asked_for():
    results = []
    for i, b in enumerate([0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1]):
        r = EpisodeResult("SeeAsk w/o interaction", 0, i, i, "terse", "self", "cup-1", "the cup", 5)
        r.first_target_belief = b
        results.append(r)
    report = calibration(results, coverage=0.8)
    # scores 1 - b are 0.1 ... 0.9; the 8th smallest is 0.8, so the set is every object at least 0.2 likely
    assert report["q_hat"] == pytest.approx(0.8) and report["threshold"] == pytest.approx(0.2)
    assert report["coverage_reached"] == pytest.approx(8 / 9)


def test_knowno_asks_while_the_set_holds_two_objects_and_grasps_once_it_holds_one(three_cups):
    config = AgentConfig(policy="conformal", conformal_threshold=0.2, question_types=("do_you_mean",))
    agent = seeask.Agent(three_cups, config)
    action = agent.instruct("give me the cup")
    members = prediction_set(agent.belief_vector, 0.2)
    assert len(members) > 1 and action.kind == "point"
    assert action.target == three_cups.ids[members[0]]  # its likeliest member
    while action.kind != "grasp":
        assert len(prediction_set(agent.belief_vector, 0.2)) > 1
        action = agent.answer("yes" if action.target == "cup-blue" else "no")
    assert action.target == "cup-blue" and len(prediction_set(agent.belief_vector, 0.2)) <= 1
    sure = seeask.Agent(three_cups, config.model_copy(update={"conformal_threshold": 0.95}))
    assert sure.instruct("give me the cup").kind == "grasp"  # a set of at most one: no question


def test_knowno_reads_the_committed_threshold_and_says_how_to_make_a_missing_one(monkeypatch, tmp_path):
    from seeask.errors import SeeAskError
    from seeask.sim.bench import knowno
    from seeask.sim.bench.methods import BY_NAME

    method = BY_NAME[knowno.KNOWNO]
    assert method.agent_config(3).conformal_threshold == knowno.threshold()
    assert method.agent_config(3).max_questions == 3
    monkeypatch.setattr(knowno, "DATA", tmp_path / "knowno.json")
    knowno.threshold.cache_clear()
    try:
        with pytest.raises(SeeAskError, match="seeask bench knowno"):
            method.agent_config(3)
        assert BY_NAME["SeeAsk"].agent_config(3).policy == "pomdp"  # the others need no threshold
    finally:
        knowno.threshold.cache_clear()
