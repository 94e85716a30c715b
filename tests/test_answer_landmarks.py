"""Answers that place the object by a landmark ("the one nearest the fork", "the one next to the plate",
"the one behind the bowl") move the belief to that candidate among the objects under discussion (issue 8).

The scene: three cups in a row; a plate just left of the left cup, a bowl in front of the middle cup, a
fork and a knife just right of the right cup. The expected cup of every answer was read off the boxes by
hand. The knife lies as near the fork as any cup, and the plate and bowl are landmarks, not candidates:
neither may take the belief after "give me the cup".
"""

from __future__ import annotations

import pytest

import seeask

SCENE = {
    "image": {"width": 1280, "height": 720},
    "objects": [
        {"id": "cup-1", "label": "cup", "box": [300, 300, 360, 380]},
        {"id": "cup-2", "label": "cup", "box": [600, 300, 660, 380]},
        {"id": "cup-3", "label": "cup", "box": [900, 300, 960, 380]},
        {"id": "plate-1", "label": "plate", "box": [180, 300, 280, 380]},
        {"id": "bowl-1", "label": "bowl", "box": [580, 430, 680, 510]},
        {"id": "fork-1", "label": "fork", "box": [990, 300, 1010, 400]},
        {"id": "knife-1", "label": "knife", "box": [1030, 300, 1050, 400]},
    ],
}

ANSWERS = [
    ("the one nearest the fork", "cup-3"),
    ("it's the one closest to the fork", "cup-3"),
    ("the one by the fork", "cup-3"),
    ("the one next to the plate", "cup-1"),
    ("the one beside the plate", "cup-1"),
    ("the one closest to the plate", "cup-1"),
    ("the one behind the bowl", "cup-2"),
    ("the one near the bowl", "cup-2"),
    ("the one just behind the bowl", "cup-2"),
]


@pytest.fixture(scope="module")
def scene() -> seeask.Scene:
    return seeask.Scene.from_dict(SCENE)


@pytest.mark.parametrize(("answer", "meant"), ANSWERS)
def test_an_answer_by_a_landmark_picks_that_cup(scene, answer, meant):
    agent = seeask.Agent(scene)
    agent.instruct("give me the cup")
    before = agent.belief
    agent.answer(answer)
    after = agent.belief
    assert max(after, key=after.get) == meant, after
    assert after[meant] > 0.6 and after[meant] > 1.5 * before[meant]
    cups = sum(after[c] for c in ("cup-1", "cup-2", "cup-3"))
    assert cups > 0.95  # the landmark, the knife by the fork: none is taken for the cup


@pytest.mark.parametrize(
    ("answer", "meant"),
    [("no, the one nearest the fork", "cup-3"), ("no, the one next to the plate", "cup-1")],
)
def test_a_no_with_a_landmark_moves_the_belief_to_that_cup(scene, answer, meant):
    agent = seeask.Agent(scene)
    agent.listen("give me the cup")
    middle = scene.index("cup-2")
    agent.ask(
        next(i for i, q in enumerate(agent.questions) if q.kind == "do_you_mean" and q.target == middle)
    )
    agent.answer(answer)
    after = agent.belief
    assert max(after, key=after.get) == meant and after["cup-2"] < 0.1, after


def test_the_whole_dialogue_grasps_the_cup_by_the_fork(scene):
    agent = seeask.Agent(scene)
    action = agent.instruct("give me the cup")
    for _ in range(4):
        if action.kind == "grasp":
            break
        action = agent.answer("the one nearest the fork" if action.target != "cup-3" else "yes")
    assert action.kind == "grasp" and action.target == "cup-3", agent.history


@pytest.mark.parametrize(
    ("answer", "options"),
    [
        ("the one behind the bowl", "where"),
        ("the one left of the bowl", "where"),
        ("the one in front of the red bowl", "colour"),
        ("the one behind the bowl", "relative"),
        ("the one next to the blue plate", "colour"),
    ],
)
def test_a_landmark_s_words_answer_no_question_themselves(answer, options):
    """ "the one in front of the red bowl" to "What colour is it?" does not say the cup is red, and "behind
    the bowl" to "Where is it on the table?" does not say "at the back": the words belong to the bowl."""
    from seeask.pomdp.questions import RELATIVE_OPTIONS
    from seeask.vocabulary import CELL_REGIONS, COLORS, REGIONS

    choices = {"where": (*CELL_REGIONS, *REGIONS), "colour": COLORS, "relative": RELATIVE_OPTIONS}[options]
    parsed = seeask.parse_answer(answer, list(dict.fromkeys(choices)))
    assert parsed.response is None and parsed.description == answer


def test_the_target_s_own_colour_is_still_the_option_beside_a_landmark():
    from seeask.vocabulary import COLORS

    parsed = seeask.parse_answer("the red one in front of the blue bowl", COLORS)
    assert parsed.response == "red" and "blue bowl" in parsed.description


def test_behind_the_bowl_to_where_on_the_table_picks_the_cup_behind_it(scene):
    agent = seeask.Agent(scene)
    agent.listen("give me the cup")
    agent.ask(next(i for i, q in enumerate(agent.questions) if q.kind == "where"))
    agent.answer("the one behind the bowl")
    after = agent.belief
    assert max(after, key=after.get) == "cup-2" and after["bowl-1"] < 0.02, after
