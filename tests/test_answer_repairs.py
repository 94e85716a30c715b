"""Answers as people give them: fillers, repeated and repaired yes/no, "what?", and "the other one"."""

import glob
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from spoken_user import SpokenUser, ask_matching, finish_dialogue

import seeask

YES_PHRASES = [
    "yes",
    "yeah",
    "yep",
    "yup",
    "correct",
    "that's right",
    "exactly",
    "mm-hmm",
    "uh-huh",
    "uh huh",
    "I think so",
]
# a yes or no said with little commitment: the same response, flagged hedged (a weaker observation)
HEDGED_YES = [
    "probably",
    "kind of",
    "sort of",
    "kinda",
    "sorta",
    "yeah I guess",
    "I guess so",
    "yeah probably",
]
HEDGED_YES += ["probably yes", "sorta yeah", "kind of, yeah", "yeah, sorta", "yes, I guess", "I guess"]
HEDGED_NO = ["probably not", "I guess not", "nah, probably not", "not really, I guess"]
NO_PHRASES = ["no", "nope", "nah", "not really", "not quite", "wrong", "that's not it", "I don't think so"]
FILLERS = ["uh", "um", "er", "erm", "well", "hmm", "oh", "so", "actually", "umm", "well..."]
CLARIFY = [
    "what?",
    "which one?",
    "sorry?",
    "pardon?",
    "can you repeat that?",
    "huh?",
    "Sorry, what?",
    "pardon me?",
]


@pytest.fixture(scope="module")
def desk():
    return seeask.Scene.load("examples/office_desk.json")


@pytest.mark.parametrize(
    ("text", "response", "description"),
    [
        ("uh, yes", "yes", None),
        ("well... no, the small one", "no", "the small one"),
        ("er, yeah I think so", "yes", None),
        ("no no, the left one", "no", "the left one"),
        ("not quite, further right", "no", "to the right of it"),
        ("yes yes", "yes", None),
        ("mm-hmm", "yes", None),
        ("nope, the other one", "no", "the other one"),
        ("um, well, no. The red one.", "no", "the red one"),
        ("yes... no, the blue one", "no", "the blue one"),  # a later core no repairs the yes
        ("hmm, I don't think so", "no", None),
        ("Uh-huh, that one", "yes", None),
        ("no, a bit more to the left", "no", "to the left of it"),
        ("no, right", "no", "on the right"),  # "right" after a no is the side, not a yes
    ],
)
def test_fillers_and_repairs(text, response, description):
    answer = seeask.parse_answer(text)
    assert (answer.response, answer.description) == (response, description)
    assert not answer.clarify and not answer.unsure


@pytest.mark.parametrize("text", [*CLARIFY, "could you say that again?", "I didn't catch that", "uh, what?"])
def test_a_request_to_repeat_is_flagged_and_says_nothing_else(text):
    answer = seeask.parse_answer(text)
    assert answer.clarify
    assert answer.response is None and answer.description is None and not answer.unsure


@pytest.mark.parametrize(
    "text", ["what colour do you mean, red", "the one which is red", "sorry, the red one"]
)
def test_a_question_word_inside_an_answer_is_not_a_request_to_repeat(text):
    assert not seeask.parse_answer(text).clarify


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.sampled_from(FILLERS), max_size=3),
    st.sampled_from([", ", " ", "... ", " - "]),
    st.sampled_from([("yes", p) for p in YES_PHRASES] + [("no", p) for p in NO_PHRASES]),
    st.booleans(),
    st.booleans(),
    st.sampled_from(["", ".", "!", "..."]),
)
def test_fillers_before_a_yes_or_no_keep_it(fillers, sep, said, repeat, capitalise, end):
    response, phrase = said
    text = "".join(f + sep for f in fillers) + phrase + (f", {phrase}" if repeat else "") + end
    text = text.capitalize() if capitalise else text
    assert seeask.parse_answer(text).response == response, text


@pytest.mark.parametrize(
    ("text", "response"), [(t, "yes") for t in HEDGED_YES] + [(t, "no") for t in HEDGED_NO]
)
def test_a_hedged_yes_or_no_keeps_its_response_and_says_it_is_hedged(text, response):
    answer = seeask.parse_answer(text)
    assert (answer.response, answer.description, answer.hedged) == (response, None, True), answer
    assert not answer.clarify and not answer.unsure


@settings(max_examples=100, deadline=None)
@given(
    st.lists(st.sampled_from(FILLERS), max_size=2),
    st.sampled_from([("yes", p) for p in HEDGED_YES] + [("no", p) for p in HEDGED_NO]),
    st.sampled_from(["", ".", "!", "..."]),
)
def test_fillers_before_a_hedged_answer_keep_it_hedged(fillers, said, end):
    response, phrase = said
    answer = seeask.parse_answer("".join(f + ", " for f in fillers) + phrase + end)
    assert (answer.response, answer.hedged) == (response, True)


@settings(max_examples=150, deadline=None)
@given(
    st.lists(st.sampled_from(FILLERS), max_size=2),
    st.sampled_from(["no", "nope", "nah", "no no"]),
    st.sampled_from(["the red one", "the one on the left", "the one behind the stapler"]),
)
def test_fillers_keep_the_description_after_a_no(fillers, no, description):
    text = "".join(f + ", " for f in fillers) + f"{no}, {description}"
    answer = seeask.parse_answer(text)
    assert (answer.response, answer.description) == ("no", description)


# -- the agent ------------------------------------------------------------------------------------------


def _pending(agent):
    return agent.history[-1].text


@pytest.mark.parametrize("text", CLARIFY)
def test_what_repeats_the_question_with_no_belief_update(desk, text):
    agent = seeask.Agent(desk)
    first = agent.instruct("I need a marker")
    belief, asked = agent.belief_vector, agent.questions_asked
    again = agent.answer(text)
    assert np.array_equal(agent.belief_vector, belief)
    assert agent.questions_asked == asked
    assert (again.kind, again.question, again.target, again.args) == (
        first.kind,
        first.question,
        first.target,
        first.args,
    )
    assert again.text.startswith(first.text.rstrip("?"))
    # the question is still pending: its answer now counts as an answer to it
    agent.answer("it's red")
    assert max(agent.belief, key=agent.belief.get) == "marker-red"


def test_a_repeated_pointing_points_at_the_same_object_and_names_it(desk):
    agent = seeask.Agent(desk)
    agent.listen("I need a marker")
    first = ask_matching(agent, "point", target=desk.index("marker-black"))
    belief = agent.belief_vector
    again = agent.answer("sorry?")
    assert again.kind == "point" and again.target == first.target == "marker-black"
    assert "black marker" in again.text
    assert np.array_equal(agent.belief_vector, belief)


def test_what_again_repeats_again_and_only_a_fourth_moves_on(desk):
    """A fresh tester's second "what?" once got a pointing at another object: repeats stay the question."""
    agent = seeask.Agent(desk)
    first = agent.instruct("I need a marker")
    belief = agent.belief_vector
    for text in ("what?", "huh?", "sorry?"):
        again = agent.answer(text)
        assert (again.kind, again.question, again.target) == (first.kind, first.question, first.target)
        assert again.text.startswith(first.text.rstrip("?"))
    moved = agent.answer("what?")
    assert not moved.text.startswith(first.text.rstrip("?"))
    assert np.array_equal(agent.belief_vector, belief)


@pytest.mark.parametrize("path", sorted(glob.glob("examples/*.json")))
def test_which_one_gets_a_rephrasing_that_singles_the_object_out(path):
    """To a reader of the words alone (label, colour, place), the repeated "Do you mean" names one object."""
    scene = seeask.Scene.load(path)
    reader = SpokenUser(scene, scene.ids[0])
    agent = seeask.Agent(scene)
    agent.listen(f"give me the {scene.objects[0].name}")
    for i, question in enumerate(agent.questions):
        if question.kind == "do_you_mean":
            agent.ask(i)
            again = agent.answer("which one?")
            assert again.target == scene.ids[question.target]
            phrase = re.match(r"Do you mean (.+?)\?", again.text).group(1)
            assert reader.resolve(phrase) == question.target, again.text


def test_which_one_then_the_answer_to_the_repeat_counts_for_the_question():
    scene = seeask.Scene.load("examples/annotated_photo.json")  # four cups in a square around a plate
    user = SpokenUser(scene, "cup-2")
    agent = seeask.Agent(scene)
    agent.listen("give me the cup")
    ask_matching(agent, "do_you_mean", target=scene.index("cup-2"))
    before = agent.belief["cup-2"]
    again = agent.answer("which one?")
    assert agent.belief["cup-2"] == before
    assert user.reply(again) == "yes"
    action = agent.answer("yes")
    assert agent.belief["cup-2"] > 1.5 * before
    grasped, transcript = finish_dialogue(agent, action, user)
    assert grasped == "cup-2", transcript


def test_the_other_one_means_another_of_the_kind_last_named(desk):
    agent = seeask.Agent(desk)
    agent.listen("I need a marker")
    red = desk.index("marker-red")
    ask_matching(agent, "do_you_mean", target=red)
    agent.answer("nope, the other one")
    belief = agent.belief
    assert belief["marker-red"] < 0.01
    assert belief["marker-black"] + belief["marker-blue"] > 0.98


def test_the_other_one_refers_back_to_the_last_object_named_when_the_question_names_none(desk):
    # "Do you mean the red marker?" "no"; "Is it black?" "no, the other one": neither red nor black
    agent = seeask.Agent(desk)
    agent.listen("I need a marker")
    red = desk.index("marker-red")
    ask_matching(agent, "do_you_mean", target=red)
    agent.observe("no")
    ask_matching(agent, "is_color", color="black")
    agent.observe("no, the other one")
    assert max(agent.belief, key=agent.belief.get) == "marker-blue"
    assert agent.belief["marker-blue"] > 0.9


def test_further_right_after_pointing_moves_belief_to_the_right(desk):
    # pointing at the red marker (left, middle row): "further right" means the blue marker (back right)
    agent = seeask.Agent(desk)
    agent.listen("I need a marker")
    red = desk.index("marker-red")
    ask_matching(agent, "point", target=red)
    before = agent.belief["marker-blue"]
    agent.observe("not quite, further right")
    assert agent.belief["marker-blue"] > max(before, agent.belief["marker-black"])
    assert agent.belief["marker-red"] < 0.05


def test_a_repeated_colour_question_offers_the_colours_of_the_likely_objects(desk):
    agent = seeask.Agent(desk)
    agent.listen("I need a marker")
    ask_matching(agent, "what_color")
    again = agent.answer("pardon?")
    offered = set(again.text.replace(",", " ").replace("?", " ").split())
    assert {"red", "black", "blue"} <= offered and "orange" not in offered  # the notebook is orange


@pytest.mark.parametrize(
    "hedge",
    ["I think so but not sure", "yes but I'm not sure", "i think so, not sure though", "probably", "sorta"],
)
def test_a_hedged_yes_is_a_weaker_yes(desk, hedge):
    """ "I think so but not sure" moves the belief the same way as "yes", but less far."""
    moved = {}
    for reply in ("yes", hedge):
        agent = seeask.Agent(desk)
        agent.listen("I need a marker")
        red = desk.index("marker-red")
        ask_matching(agent, "do_you_mean", target=red)
        before = agent.belief["marker-red"]
        agent.answer(reply)
        moved[reply] = agent.belief["marker-red"]
    assert before < moved[hedge] < moved["yes"]
    assert seeask.parse_answer(hedge).description is None  # "not sure" describes no object


def test_a_hedged_no_is_a_weaker_no(desk):
    left = {}
    for reply in ("no", "no but not sure"):
        agent = seeask.Agent(desk)
        agent.listen("I need a marker")
        ask_matching(agent, "do_you_mean", target=desk.index("marker-red"))
        before = agent.belief["marker-red"]
        agent.answer(reply)
        left[reply] = agent.belief["marker-red"]
    assert left["no"] < left["no but not sure"] < before
