"""The belief at grasp time: ECE and the reliability bins (seeask.sim.bench.calibration)."""

import numpy as np
import pytest

from seeask.sim.bench.calibration import grasp_calibration, reliability
from seeask.sim.bench.episode import EpisodeResult


def test_ece_of_a_hand_made_set_matches_the_hand_computation():
    # 10 bins: two grasps at 0.15 (one right), two at 0.85 (both right), one at 0.95 (wrong), one at 1.0
    # (right, in the last bin with the 0.95). By hand: bin 0.1-0.2: |0.5 - 0.15| x 2/6; bin 0.8-0.9:
    # |1 - 0.85| x 2/6; bin 0.9-1.0: mean confidence 0.975, accuracy 0.5: |0.5 - 0.975| x 2/6.
    rep = reliability([0.15, 0.15, 0.85, 0.85, 0.95, 1.0], [False, True, True, True, False, True])
    assert rep["ece"] == pytest.approx((0.35 + 0.15 + 0.475) * 2 / 6)
    assert [(b["low"], b["n"]) for b in rep["bins"]] == [(0.1, 2), (pytest.approx(0.8), 2), (0.9, 2)]
    assert rep["bins"][2]["confidence"] == pytest.approx(0.975) and rep["bins"][2]["accuracy"] == 0.5
    assert rep["top1"] == pytest.approx(4 / 6) and rep["n"] == 6


def test_a_perfectly_calibrated_set_has_an_ece_near_zero_and_an_overconfident_one_does_not():
    rng = np.random.default_rng(0)
    confidence = rng.uniform(0, 1, 20_000)
    right = rng.random(20_000) < confidence  # right exactly as often as it says
    assert reliability(confidence, right)["ece"] < 0.02
    overconfident = np.minimum(confidence + 0.2, 1.0)  # the same grasps, said 20 points surer
    assert reliability(overconfident, right)["ece"] > 0.15


def test_grasp_calibration_judges_each_methods_grasps_and_leaves_out_episodes_without_one():
    def result(method, belief, success):
        r = EpisodeResult(method, 0, 0, 0, "terse", "self", "cup-1", "the cup", 2)
        r.grasp_belief, r.success = belief, success
        return r

    results = {
        "A": [result("A", 0.95, True), result("A", 0.95, False), result("A", None, False)],
        "B": [result("B", 0.55, True)],
    }
    cal = grasp_calibration(results, bins=5)
    assert cal["bins"] == 5
    assert cal["methods"]["A"]["n"] == 2 and cal["methods"]["A"]["ece"] == pytest.approx(0.45)
    assert cal["methods"]["B"]["ece"] == pytest.approx(0.45)
