"""Simulated perception: its accuracy, calibrated confidences, kept truths, opaque ids and whose
confusions it uses (a detector's and a colour survey's, never the agent's)."""

from __future__ import annotations

import json
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest

from seeask.sim.bench.calibrated_labels import FLOOR, TRUE_RUNNER_UP, label_distribution
from seeask.sim.bench.confusions import category_confusion, closed_set_stand_ins, color_confusion, measured
from seeask.sim.bench.detector_confusions import confusions
from seeask.sim.bench.perception_calibration import draws, reliability
from seeask.sim.bench.simulated_perception import _to_closed_set, perceive
from seeask.sim.world.catalogue import COCO_CLASSES
from seeask.sim.world.tabletop import generate_world
from seeask.vocabulary import COLORS


def top1(seeds, noise):
    category = color = total = 0
    for seed in seeds:
        world = generate_world(seed)
        truth = {o.id: o for o in world.objects}
        seen = perceive(world, noise, seed=1)
        for obj in seen.scene.objects:
            real = seen.truth[obj.id]
            if real is not None:
                total += 1
                category += obj.name == truth[real].category.name
                c = obj.attributes["color"]
                color += max(c, key=c.get) == truth[real].color
    return category / total, color / total


def test_noise_levels_match_their_documented_accuracy():
    assert top1(range(20), "none") == (1.0, 1.0)
    category, color = top1(range(150), "paper")
    assert 0.85 <= category <= 0.91
    assert 0.80 <= color <= 0.86
    low, high = top1(range(60), "low"), top1(range(60), "high")
    assert low[0] > category > high[0] and low[1] > color > high[1]


@pytest.fixture(scope="module")
def drawn():
    return draws(range(120), "severe", "paper", per_world=2)


def test_a_confident_top_label_is_right_more_often_and_as_often_as_it_says(drawn):
    """Fails if the confidence says nothing of correctness (the old uniform 0.55-0.95 draw)."""
    for attribute in ("category", "colour"):
        c = np.array(drawn[attribute]["confidence"])
        right = np.array(drawn[attribute]["right"])
        assert len(c) > 1500 and c.min() >= FLOOR
        sure, unsure = right[c >= 0.9].mean(), right[c < 0.7].mean()
        assert sure > unsure + 0.25, (attribute, sure, unsure)
        assert reliability(c, right)["ece"] < 0.035, attribute
        # shuffling which detections were right keeps the accuracy but breaks the calibration
        shuffled = np.random.default_rng(0).permutation(right)
        assert abs(shuffled[c >= 0.9].mean() - shuffled[c < 0.7].mean()) < 0.1


def test_the_truth_keeps_some_probability_in_most_errors(drawn):
    for attribute in ("category", "colour"):
        kept = drawn[attribute]["truth_kept"]
        assert len(kept) > 150 and 0.78 <= np.mean(kept) <= 0.92, attribute


def test_a_wrong_top_label_leaves_the_truth_as_runner_up_most_often():
    names, rows = category_confusion()
    rng = np.random.default_rng(3)
    second = wrong = 0
    for _ in range(4000):
        dist = label_distribution(rng, names.index("mug"), names, rows, 0.5)
        ranked = sorted(dist, key=dist.get, reverse=True)
        if ranked[0] != "mug":
            wrong += 1
            second += len(ranked) > 1 and ranked[1] == "mug"
        assert ranked[0] != ranked[-1] or len(ranked) == 1
        assert dist[ranked[0]] >= FLOOR - 1e-3 and sum(dist.values()) == pytest.approx(1.0, abs=0.01)
    assert abs(second / wrong - TRUE_RUNNER_UP) < 0.04


def test_detection_ids_are_opaque_and_drawn_afresh_for_every_draw():
    """Fails if an id (or the order of the objects) tells which world object a detection is."""
    first_is_target = draws_seen = 0
    for seed in range(40):
        world = generate_world(seed, style="severe")
        target = world.ambiguous_ids[0]
        names = {o.category.name for o in world.objects}
        mappings = []
        for draw in range(5):
            seen = perceive(world, "paper", seed=draw)
            text = json.dumps(seen.scene.to_dict())
            assert all(o.id not in text for o in world.objects)  # no world id anywhere in what is seen
            assert all(i.startswith("det-") and not any(n in i for n in names) for i in seen.scene.ids)
            mappings.append(tuple(sorted(seen.truth.items())))
            if seen.detection_of(target) is not None:
                draws_seen += 1
                first_is_target += seen.scene.ids[0] == seen.detection_of(target)
        assert len(set(mappings)) == 5  # each draw names the objects afresh
    share = first_is_target / draws_seen
    assert 0.03 < share < 0.18, share  # about 1 in 8-13 objects: the list's order says nothing


def test_false_detections_are_unknown_to_the_truth_and_renamed_only_for_the_arm():
    for seed in range(30):
        seen = perceive(generate_world(seed), "high", seed=2)
        ghosts = [i for i, real in seen.truth.items() if real is None]
        if ghosts:
            break
    world_scene = seen.in_world_ids()
    assert ghosts[0] in world_scene.ids
    assert {seen.truth[i] for i in seen.scene.ids if seen.truth[i]} <= set(world_scene.ids)
    assert [o.box for o in world_scene.objects] == [o.box for o in seen.scene.objects]


def test_category_confusions_come_from_the_measured_detector():
    names, rows = category_confusion()
    row = dict(zip(names, rows[names.index("fork")], strict=True))
    assert max(row, key=row.get) == "spoon"  # the detector sees a fork as a spoon first
    mug = dict(zip(names, rows[names.index("mug")], strict=True))
    assert mug["cup"] > 10 * mug["banana"]
    assert np.allclose(rows.sum(axis=1), 1) and np.all(np.diag(rows) == 0)
    assert rows[~np.eye(len(names), dtype=bool)].min() > 0  # never seen is rare, not impossible
    assert measured()["command"].startswith("seeask bench perception")
    assert set(measured()["objects"]) == set(names)


def test_colour_confusions_follow_the_survey_colours_in_cielab():
    rows = color_confusion()

    def nearest(color):
        return COLORS[int(np.argmax(rows[COLORS.index(color)]))]

    assert nearest("red") == "orange" and nearest("purple") == "blue" and nearest("gray") == "silver"
    white = rows[COLORS.index("white")]
    assert white[COLORS.index("silver")] > 20 * white[COLORS.index("blue")]


def test_simulated_perception_loads_none_of_the_agents_language_or_scorers():
    code = (
        "import sys; import seeask.sim.bench.simulated_perception as p\n"
        "from seeask.sim.world.tabletop import generate_world\n"
        "p.perceive(generate_world(1), 'paper', seed=1, closed_vocabulary=True)\n"
        "print(sorted(m for m in sys.modules if m.startswith(('seeask.language', 'seeask.perception', "
        "'seeask.grounding', 'seeask.pomdp', 'seeask.agent'))))"
    )
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert loaded.strip() == "[]"


def test_the_confusion_counts_take_each_objects_nearest_other_profile():
    """Three categories of hand-made detector responses: a is nearer b than c, c nearer b than a."""
    a, b, c = np.array([0.8, 0.2, 0.0]), np.array([0.5, 0.5, 0.0]), np.array([0.0, 0.4, 0.6])
    responses = [("a", a), ("a", a), ("b", b), ("b", b), ("c", c), ("c", c)]
    counts = confusions(responses)
    assert counts["profiles"]["a"] == pytest.approx(a.tolist())
    assert counts["mistaken_for"] == {"a": {"b": 2}, "b": {"a": 2}, "c": {"b": 2}}
    assert counts["objects"] == {"a": 2, "b": 2, "c": 2} and counts["nearest_profile_top1"] == 1.0


def test_expected_calibration_error_by_hand():
    confidence = [0.95, 0.95, 0.95, 0.95, 0.65, 0.65]
    right = [True, True, True, False, True, False]
    rep = reliability(confidence, right)
    # bins 0.9-1.0: accuracy 0.75 at 0.95; 0.6-0.7: 0.5 at 0.65
    assert rep["ece"] == pytest.approx(4 / 6 * 0.2 + 2 / 6 * 0.15)
    assert [b["n"] for b in rep["bins"]] == [2, 4]


def test_closed_and_open_vocabulary_share_one_noise_draw_and_ids():
    same_missed = compared = 0
    for seed in range(25):
        world = generate_world(seed)
        open_seen = perceive(world, "high", seed=3)
        closed_seen = perceive(world, "high", seed=3, closed_vocabulary=True)
        open_objects = {o.id: o for o in open_seen.scene.objects}
        for obj in closed_seen.scene.objects:
            assert obj.id in open_objects and closed_seen.truth[obj.id] == open_seen.truth[obj.id]
            seen = open_objects[obj.id]
            assert obj.box == seen.box and obj.position == seen.position
            assert obj.attributes["color"] == seen.attributes["color"]
            assert obj.label_distribution == pytest.approx(_to_closed_set(seen.label_distribution), abs=2e-3)
            compared += 1
        missed = {o.id for o in world.objects} - set(open_seen.truth.values())
        same_missed += missed.isdisjoint(closed_seen.truth.values())
    assert compared > 100 and same_missed == 25


def test_closed_vocabulary_reports_only_coco_classes():
    for seed in range(10):
        scene = perceive(generate_world(seed), "paper", closed_vocabulary=True).scene
        assert all(label in COCO_CLASSES for obj in scene.objects for label in obj.label_distribution)
    stand_ins = closed_set_stand_ins()
    assert stand_ins["mug"] == "cup" and all(v is None or v in COCO_CLASSES for v in stand_ins.values())
    assert Counter(v is None for v in stand_ins.values())[False] >= 25
