"""Issue 8's bar: one-shot grounding of referring expressions written as people write them.

The expected targets come from tests/human_phrasing (an oracle written from the scenes alone); the whole
suite is grounded once per module and each class is judged on its own, so a failure names the phrasings
that broke.
"""

from __future__ import annotations

import pytest
from human_phrasing.evaluate import (
    CLASS_MINIMUM,
    HERE,
    Outcome,
    SuiteError,
    by_class,
    describe_failure,
    evaluate,
    load_expressions,
    load_scene_dicts,
    score,
)

CLASS_BAR = 0.9
OVERALL_BAR = 0.95
SHARP = 0.9


@pytest.fixture(scope="module")
def outcomes() -> list[Outcome]:
    return evaluate(HERE)


def assert_class_top1(outcomes: list[Outcome], cls: str) -> None:
    group = by_class(outcomes)[cls]
    s = score(group)
    failures = "\n".join(describe_failure(o) for o in group if not o.correct)
    assert s.rate >= CLASS_BAR, f"{cls}: top-1 {s.correct}/{s.n} = {s.rate:.3f} < {CLASS_BAR}\n{failures}"


def test_suite_meets_the_issue_size():
    scenes = load_scene_dicts(HERE)
    expressions = load_expressions(HERE, scenes)
    counts = {cls: sum(e.cls == cls for e in expressions) for cls in CLASS_MINIMUM}
    short = {cls: (counts[cls], need) for cls, need in CLASS_MINIMUM.items() if counts[cls] < need}
    assert len(scenes) >= 22 and len(expressions) >= 320 and not short, (len(scenes), len(expressions), short)
    assert {e.scene for e in expressions} == set(scenes), "every scene file is used by some expression"


def test_wide_photos_keep_every_object_in_the_central_third():
    """The wide scenes exist to show that image thirds mean nothing when the objects sit in the middle."""
    wide = {name: d for name, d in load_scene_dicts(HERE).items() if name.startswith("wide_")}
    assert len(wide) >= 4
    for name, d in wide.items():
        w, h = d["image"]["width"], d["image"]["height"]
        for obj in d["objects"]:
            x0, y0, x1, y1 = obj["box"]
            assert w / 3 <= x0 < x1 <= 2 * w / 3 and h / 3 <= y0 < y1 <= 2 * h / 3, (name, obj["id"])


def test_positions_agree_with_boxes():
    """Where 3D positions are given, right in metres is right in pixels and further away is higher up."""
    for name, d in load_scene_dicts(HERE).items():
        placed = [o for o in d["objects"] if "position" in o]
        for a in placed:
            for b in placed:
                if a["position"][0] < b["position"][0] - 0.05:
                    assert a["box"][0] + a["box"][2] < b["box"][0] + b["box"][2], (name, a["id"], b["id"])
                if a["position"][1] < b["position"][1] - 0.05:
                    assert a["box"][3] > b["box"][3], (name, a["id"], b["id"])


def test_negation(outcomes):
    assert_class_top1(outcomes, "negation")


def test_relative_location(outcomes):
    assert_class_top1(outcomes, "relative_location")


def test_stacking(outcomes):
    assert_class_top1(outcomes, "stacking")


def test_proximity(outcomes):
    assert_class_top1(outcomes, "proximity")


def test_between(outcomes):
    assert_class_top1(outcomes, "between")


def test_speaker_frame(outcomes):
    assert_class_top1(outcomes, "speaker_frame")


def test_synonym(outcomes):
    assert_class_top1(outcomes, "synonym")


def test_typo(outcomes):
    assert_class_top1(outcomes, "typo")


def test_near_kind(outcomes):
    assert_class_top1(outcomes, "near_kind")


def test_free_color(outcomes):
    assert_class_top1(outcomes, "free_color")


def test_other_ordinal(outcomes):
    assert_class_top1(outcomes, "other_ordinal")


def test_disjunction(outcomes):
    assert_class_top1(outcomes, "disjunction")


def test_near_kind_names_are_sharp(outcomes):
    """Issue 8 item 5: naming one of a near-kind pair ("the ladle" beside two spoons) is near certain."""
    group = by_class(outcomes)["near_kind"]
    vague = [o for o in group if not o.correct or o.p_expected < SHARP]
    listed = "\n".join(describe_failure(o) for o in vague)
    assert len(vague) <= (1 - CLASS_BAR) * len(group), f"{len(vague)}/{len(group)} below p={SHARP}\n{listed}"


def test_description(outcomes):
    assert_class_top1(outcomes, "description")


def test_plain_human(outcomes):
    assert_class_top1(outcomes, "plain_human")


def test_refuses_absent_objects(outcomes):
    """Every absent thing refused, but the lines marked open_miss (known, with why); one of those that
    passes now must lose its mark, so a fix is seen and a mark never hides a regression."""
    fixed = [o for o in outcomes if o.expression.open_miss and o.correct]
    assert not fixed, "now passing, remove open_miss: " + ", ".join(
        f"line {o.expression.line}" for o in fixed
    )
    absent_grounded = [
        o for o in outcomes if o.expression.refuse and not o.correct and not o.expression.open_miss
    ]
    present_refused = [o for o in outcomes if not o.expression.refuse and o.refused]
    listed = "\n".join(describe_failure(o) for o in absent_grounded + present_refused)
    assert not absent_grounded and not present_refused, (
        f"{len(absent_grounded)} absent thing(s) grounded, "
        f"{len(present_refused)} present object(s) refused\n{listed}"
    )


def test_overall_top1_at_least_95_percent(outcomes):
    present = [o for o in outcomes if not o.expression.refuse]
    s = score(present)
    failures = "\n".join(describe_failure(o) for o in present if not o.correct)
    assert s.rate >= OVERALL_BAR, f"top-1 {s.correct}/{s.n} = {s.rate:.3f} < {OVERALL_BAR}\n{failures}"


def test_a_tie_at_the_top_is_not_a_pick():
    expr = load_expressions(HERE, load_scene_dicts(HERE))[0]
    tied = Outcome(expr, {expr.target: 0.5, "other": 0.5}, None)
    noise = Outcome(expr, {expr.target: 0.5 + 1e-12, "other": 0.5 - 1e-12}, None)
    ahead = Outcome(expr, {expr.target: 0.51, "other": 0.49}, None)
    assert not tied.correct and not noise.correct and ahead.correct


def test_a_malformed_suite_line_is_named(tmp_path):
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "desk.json").write_text(
        '{"objects": [{"id": "cup-1", "label": "cup", "box": [0, 0, 9, 9]}]}'
    )
    (tmp_path / "expressions.jsonl").write_text(
        '{"scene": "desk", "text": "the cup", "target": "cup-1", "class": "synonym"}\n'
        '{"scene": "desk", "text": "the mug", "target": "mug-9", "class": "synonym"}\n'
    )
    with pytest.raises(
        SuiteError, match=r"expressions.jsonl:2: target 'mug-9' is not an object of scene 'desk'"
    ):
        evaluate(tmp_path)
