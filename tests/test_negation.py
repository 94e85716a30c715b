"""A negated answer or instruction rules out what it names: the robot never grasps what the user refused."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from spoken_user import SpokenUser, ask_matching, finish_dialogue

import seeask
from seeask.language.expression import parse_expression
from seeask.vocabulary import CELL_REGIONS, COLORS

NEGATED_COLOUR = [
    "not the blue one",
    "it isn't blue",
    "it's not blue",
    "not blue",
    "anything but blue",
    "the one that isn't blue",
]
NEGATED_TEMPLATES = [
    "not the {c} one",
    "it isn't {c}",
    "it's not {c}",
    "not {c}",
    "anything but {c}",
    "the one that isn't {c}",
    "no, it's not {c}",
    "it is not {c}",
    "definitely not {c}",
    "well, not {c}",
    "any colour but {c}",
]


@pytest.fixture(scope="module")
def desk():
    return seeask.Scene.load("examples/office_desk.json")


def _asking(scene, instruction, kind, **fields):
    """An agent that heard ``instruction`` and asked the first question of ``kind`` matching ``fields``."""
    agent = seeask.Agent(scene)
    agent.listen(instruction)
    return agent, ask_matching(agent, kind, **fields)


@pytest.mark.parametrize("target", ["marker-red", "marker-black"])
@pytest.mark.parametrize("reply", NEGATED_COLOUR)
def test_a_negated_colour_rules_the_colour_out_and_the_robot_never_grasps_it(desk, reply, target):
    agent, _ = _asking(desk, "I need a marker", "what_color")
    before = agent.belief["marker-blue"]
    action = agent.answer(reply)
    assert agent.belief["marker-blue"] < before / 3
    assert agent.belief["marker-blue"] < min(agent.belief["marker-red"], agent.belief["marker-black"])
    grasped, transcript = finish_dialogue(agent, action, SpokenUser(desk, target))
    assert grasped == target, transcript


@pytest.mark.parametrize("reply", NEGATED_COLOUR)
def test_the_negated_colour_is_never_the_option_and_the_description_keeps_the_not(reply):
    answer = seeask.parse_answer(reply, COLORS)
    assert answer.response is None
    terms = parse_expression(answer.description, allow_anaphora=True).colors
    assert [(t.color, t.negated) for t in terms] == [("blue", True)]


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(COLORS), st.sampled_from(NEGATED_TEMPLATES))
def test_no_negated_colour_is_taken_as_the_answer(colour, template):
    assert seeask.parse_answer(template.format(c=colour), COLORS).response != colour


def test_a_negated_colour_beside_a_positive_one_picks_the_positive(desk):
    answer = seeask.parse_answer("not the blue one, the red one", COLORS)
    assert answer.response == "red"
    agent, _ = _asking(desk, "I need a marker", "what_color")
    agent.observe("not blue, red")
    assert max(agent.belief, key=agent.belief.get) == "marker-red"
    assert agent.belief["marker-blue"] < 0.01


@pytest.mark.parametrize(
    "reply", ["not at the back", "not on the right", "it's not at the back", "anything but the back"]
)
def test_a_negated_place_rules_the_place_out(desk, reply):
    agent, _ = _asking(desk, "I need a marker", "where")  # the blue marker lies at the back on the right
    assert seeask.parse_answer(reply, CELL_REGIONS).response is None
    before = agent.belief["marker-blue"]
    agent.observe(reply)
    assert agent.belief["marker-blue"] < before / 3


def test_a_negated_direction_rules_the_direction_out(desk):
    # relative to the stapler in the centre: the red and black markers lie left, the blue one right
    agent, action = _asking(desk, "I need a marker", "where_relative", reference=desk.index("stapler"))
    assert seeask.parse_answer("not to the left of it", action.args["options"]).response is None
    agent.observe("not to the left of it")
    assert max(agent.belief, key=agent.belief.get) == "marker-blue"


def test_a_yes_no_question_answered_by_a_negated_statement_is_a_no(desk):
    for reply in ["it's not blue", "no, it's not blue", "nope, it isn't blue"]:
        answer = seeask.parse_answer(reply)
        assert (answer.response, answer.description) == ("no", "not blue")
    beliefs = []
    for reply in ["no", "no, it's not blue", "it isn't blue"]:
        agent, _ = _asking(desk, "I need a marker", "is_color", color="blue")
        agent.observe(reply)
        beliefs.append(agent.belief["marker-blue"])
    assert beliefs[0] < 0.1
    # the restatement is one observation, not two: a wrong "no" stays as recoverable as a bare one
    assert beliefs[1] == pytest.approx(beliefs[0]) and beliefs[2] == pytest.approx(beliefs[0])


def test_no_not_the_red_one_the_black_one_rules_red_out_and_black_in(desk):
    agent, _ = _asking(desk, "I need a marker", "do_you_mean", target=desk.index("marker-red"))
    answer = seeask.parse_answer("no, not the red one, the black one")
    assert (answer.response, answer.description) == ("no", "not the red one, the black one")
    agent.observe("no, not the red one, the black one")
    assert agent.belief["marker-black"] > 0.9
    assert agent.belief["marker-red"] < 0.01


@pytest.mark.parametrize(
    "reply",
    ["no, not that one, the black one", "the black one, not that one", "not that one but the black one"],
)
def test_not_that_one_negates_the_pointed_object_only(desk, reply):
    agent, _ = _asking(desk, "I need a marker", "point", target=desk.index("marker-red"))
    agent.observe(reply)
    assert max(agent.belief, key=agent.belief.get) == "marker-black"
    assert agent.belief["marker-black"] > 0.8 and agent.belief["marker-red"] < 0.05


@pytest.mark.parametrize(
    "instruction",
    [
        "the marker that isn't blue",
        "any marker but the blue one",
        "not the blue marker",
        "a marker, not blue",
    ],
)
def test_a_negated_instruction_does_not_favour_what_it_excludes(desk, instruction):
    probs = seeask.ground(desk, instruction)
    assert probs["marker-blue"] < 0.1
    assert min(probs["marker-red"], probs["marker-black"]) > 0.4


@pytest.mark.parametrize("target", ["marker-red", "marker-black"])
def test_a_negated_instruction_dialogue_never_grasps_the_excluded_marker(desk, target):
    agent = seeask.Agent(desk)
    action = agent.instruct("any marker but the blue one")
    grasped, transcript = finish_dialogue(agent, action, SpokenUser(desk, target))
    assert grasped == target, transcript


def test_do_you_mean_the_red_cup_no_not_the_red_one_the_green_one():
    # three cups (red, blue, green) beside a green bottle and a red apple
    scene = seeask.Scene.load("examples/three_cups.json")
    agent = seeask.Agent(scene)
    agent.listen("give me the cup")
    asked = ask_matching(agent, "do_you_mean", target=scene.index("cup-red"))
    assert "red cup" in asked.text
    action = agent.answer("no, not the red one, the green one")
    assert agent.belief["cup-green"] > 0.85
    assert agent.belief["cup-red"] < 0.01 and agent.belief["cup-green"] > 10 * agent.belief["bottle"]
    grasped, transcript = finish_dialogue(agent, action, SpokenUser(scene, "cup-green"))
    assert grasped == "cup-green", transcript


@pytest.mark.parametrize(
    ("text", "meant", "ruled_out"),
    [
        ("the glass that isn't clear", "glass-2", "glass-1"),  # a negated look
        ("the can that is not soup", "can-1", "can-2"),  # a negated noun said of the head
        ("the plate without a banana", "plate-2", "plate-1"),  # "without": nothing of that kind on it
        ("the plate without anything", "plate-2", "plate-1"),
    ],
)
def test_what_a_relative_clause_or_without_denies_is_ruled_out(text, meant, ruled_out):
    from pathlib import Path

    folder = Path(__file__).parent / "human_phrasing" / "scenes"
    name = "plate_banana" if "plate" in text else "described_kitchen"
    probs = seeask.ground(seeask.Scene.load(folder / f"{name}.json"), text)
    assert max(probs, key=probs.get) == meant and probs[ruled_out] < 0.5 * probs[meant], probs


@pytest.mark.parametrize(
    ("instruction", "meant"),
    [("not the fork, the spoon left of it", "spoon-1"), ("not the fork, the spoon right of it", "spoon-2")],
)
def test_it_after_a_negated_kind_is_the_thing_the_sentence_named(instruction, meant):
    """ "it" in "not the fork, the spoon left of it" is the fork, not an object under discussion."""
    probs = seeask.ground(seeask.Scene.load("examples/kitchen_utensils.json"), instruction)
    assert max(probs, key=probs.get) == meant, probs
