"""What a newcomer typed and the first tests missed: self-corrections, "non-", "neither", "off", "for me".

Each case was typed by a fresh tester against the merged code and went wrong there; each test names the
object a person would expect.
"""

import pytest

import seeask
from seeask.language.correction import corrected

STACK = {
    "image": {"width": 640, "height": 480},
    "objects": [
        {"id": "tray", "label": "tray", "box": [100, 200, 400, 400]},
        {"id": "fork-on", "label": "fork", "box": [150, 250, 180, 350]},
        {"id": "fork-off", "label": "fork", "box": [480, 250, 510, 350]},
        {"id": "cup", "label": "cup", "box": [300, 100, 360, 180]},
    ],
}


@pytest.fixture(scope="module")
def desk():
    return seeask.Scene.load("examples/office_desk.json")


@pytest.fixture(scope="module")
def cups():
    return seeask.Scene.load("examples/three_cups.json")


def top(probs: dict[str, float]) -> str:
    return max(probs, key=probs.get)


@pytest.mark.parametrize(
    ("said", "meant"),
    [
        ("the blue one - no, the red one", "the red one"),
        ("blue, sorry I mean red", "red"),
        ("the black, I mean the red marker", "the red marker"),
        ("blue, actually no, red", "red"),
        ("the blue marker, no sorry, the red marker", "the red marker"),
    ],
)
def test_a_self_correction_keeps_what_follows_it(said, meant):
    assert corrected(said) == meant


@pytest.mark.parametrize(
    "said", ["the cup with no lid", "not blue, red", "the red cup, not the blue one", "yes"]
)
def test_no_correction_where_there_is_none(said):
    assert corrected(said) == said


@pytest.mark.parametrize(
    "said", ["no, sorry, the red one", "uh, no, the red one", "so, no, the red one", "mm, no, the red one"]
)
def test_a_no_before_a_pause_stays_the_answer(said):
    answer = seeask.parse_answer(said)
    assert (answer.response, answer.description) == ("no", "the red one")


@pytest.mark.parametrize(
    "instruction",
    [
        "the blue marker, no sorry, the red marker",
        "the black, I mean the red marker",
        "blue, no, the red marker",
    ],
)
def test_a_corrected_instruction_grounds_the_correction(desk, instruction):
    assert top(seeask.ground(desk, instruction)) == "marker-red"


def test_a_dash_corrected_instruction_grounds_the_correction(desk):
    instruction = "the blue\u2014no, the red marker"
    assert top(seeask.ground(desk, instruction)) == "marker-red"


@pytest.mark.parametrize(
    "reply",
    [
        "the blue one - no, the red one",
        "blue, sorry I mean red",
        "blue... actually no, red",
        # a full stop, a question mark or a dash is a pause too (a fresh tester's wrong grasps)
        "blue. no wait, red",
        "uh blue. wait no. red",
        "blue? no, red",
        "blue—no, red",
    ],
)
def test_a_corrected_answer_moves_the_belief_to_the_correction(cups, reply):
    agent = seeask.Agent(cups)
    action = agent.instruct("give me the cup")
    assert action.question == "what_color"
    agent.answer(reply)
    belief = agent.belief
    assert top(belief) == "cup-red" and belief["cup-red"] > 10 * belief["cup-blue"]


@pytest.mark.parametrize(
    ("instruction", "ruled_out"),
    [
        ("the non-blue marker", {"marker-blue"}),
        ("the marker that is neither red nor black", {"marker-red", "marker-black"}),
    ],
)
def test_non_and_neither_rule_out_what_they_name(desk, instruction, ruled_out):
    probs = seeask.ground(desk, instruction)
    assert top(probs) not in ruled_out
    assert all(probs[x] < 0.1 for x in ruled_out)


@pytest.mark.parametrize(
    "reply", ["neither red nor green", "neither the red nor the green one", "not red or green"]
)
def test_neither_as_an_answer_rules_out_both_and_never_grasps_them(cups, reply):
    """To "What colour is it?", "neither red nor green" once grasped the red cup at 0.99."""
    agent = seeask.Agent(cups)
    assert agent.instruct("give me the cup").question == "what_color"
    action = agent.answer(reply)
    belief = agent.belief
    assert top(belief) == "cup-blue"
    assert belief["cup-red"] < 0.2 and belief["cup-green"] < 0.2
    assert action.target not in ("cup-red", "cup-green")


@pytest.mark.parametrize("instruction", ["give me the fork off the tray", "the fork outside the tray"])
def test_off_and_outside_are_not_on(instruction):
    scene = seeask.Scene.from_dict(STACK)
    assert top(seeask.ground(scene, instruction)) == "fork-off"
    assert top(seeask.ground(scene, "the fork on the tray")) == "fork-on"


@pytest.mark.parametrize(
    "instruction", ["grab the red cup for me", "bring the red cup over here", "the red cup to me"]
)
def test_a_request_that_ends_after_the_object(cups, instruction):
    assert top(seeask.ground(cups, instruction)) == "cup-red"


ROW_OF_CUPS = {
    "image": {"width": 640, "height": 480},
    "objects": [
        {"id": "bowl", "label": "bowl", "box": [20, 300, 120, 380]},
        {"id": "cup-1", "label": "cup", "box": [200, 300, 250, 380]},
        {"id": "cup-2", "label": "cup", "box": [330, 300, 380, 380]},
        {"id": "cup-3", "label": "cup", "box": [460, 300, 510, 380]},
    ],
}


@pytest.mark.parametrize(
    ("reply", "meant"),
    [
        ("second from the left", "cup-2"),
        ("the second one", "cup-2"),
        ("the leftmost", "cup-1"),
        ("the third one", "cup-3"),
        ("the second from the right", "cup-2"),
    ],
)
def test_ordinals_in_answers_count_among_the_objects_under_discussion(reply, meant):
    """After "give me the cup", "second from the left" is the second cup, not the second object (a bowl)."""
    agent = seeask.Agent(seeask.Scene.from_dict(ROW_OF_CUPS))
    agent.instruct("give me the cup")
    agent.answer(reply)
    assert top(agent.belief) == meant and agent.belief[meant] > 0.5


@pytest.mark.parametrize("reply", ["right", "uh, right", "right, I think", "the right one"])
def test_a_bare_right_to_a_relative_question_is_the_side_not_a_yes(reply):
    options = ["left", "right", "front", "behind", "itself"]
    assert seeask.parse_answer(reply, options).response == "right"
    assert seeask.parse_answer("right").response == "yes"  # to a yes/no question it still agrees


@pytest.mark.parametrize(
    ("instruction", "meant"),
    [
        ("the cup on the right... no wait, the left one", "cup-red"),
        ("the cup on the left, no wait, the right one", "cup-green"),
        ("the cup on the right, sorry, the middle one", "cup-blue"),
    ],
)
def test_a_correction_to_the_one_keeps_the_kind_it_withdrew(cups, instruction, meant):
    """ "the left one" after "the cup on the right" is the left cup, not the leftmost thing (the apple)."""
    assert top(seeask.ground(cups, instruction)) == meant


@pytest.mark.parametrize(
    "instruction", ["no wait, the left cup", "wait, the left cup", "sorry, the left cup"]
)
def test_an_instruction_that_opens_with_a_correction_means_what_follows(cups, instruction):
    """ "no wait, the left cup" corrects the robot: it is the left cup, not "not the left cup"."""
    assert top(seeask.ground(cups, instruction)) == "cup-red"


@pytest.mark.parametrize(
    "instruction",
    ["probably the blue one", "I'd say the blue one", "I think the blue one", "maybe the blue cup"],
)
def test_a_hedge_before_the_object_is_not_its_name(cups, instruction):
    assert top(seeask.ground(cups, instruction)) == "cup-blue"
