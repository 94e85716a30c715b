"""Replies that are not answers, as people say them (issue 24): not seeing what the robot named,
rejecting a grasp, saying what a thing is called. Phrasings are our own."""

from __future__ import annotations

import pytest

from seeask.language.replies import Naming, denies_seeing, naming, rejection, word_forms


@pytest.mark.parametrize(
    "text",
    [
        "I don't see that",
        "i can't see it",
        "I do not see any bottle there.",
        "there is no purple bottle",
        "There's no bottle!",
        "what purple bottle?",
        "which bottle?",
        "I see no bottle",
        "no, I don't see one",
        "there isn't one",
        "it's not there",
        "hmm, there's nothing there",
    ],
)
def test_not_seeing_what_the_robot_named(text):
    assert denies_seeing(text)


@pytest.mark.parametrize(
    "text", ["what?", "what do you mean?", "yes", "no", "the red one", "it is behind it", "not the bottle"]
)
def test_answers_and_requests_to_repeat_are_not_denials(text):
    assert not denies_seeing(text)


@pytest.mark.parametrize(
    ("text", "rest"),
    [
        ("no wait, the other one", "the other one"),
        ("not that one", ""),
        ("Wrong one.", ""),
        ("that's the wrong one", ""),
        ("wrong one, the left one", "the left one"),
        ("nope", ""),
        ("no, the red one", "the red one"),
        ("the other one", "the other one"),
        ("the other cup please", "the other cup please"),
        ("no, give me the banana", "the banana"),
    ],
)
def test_words_that_reject_a_grasp(text, rest):
    assert rejection(text) == rest


@pytest.mark.parametrize("text", ["give me the banana", "the red one", "the cup on the left", "thanks"])
def test_a_new_instruction_does_not_reject_the_grasp(text):
    assert rejection(text) is None


@pytest.mark.parametrize(
    ("text", "named"),
    [
        ("that's a stapler", Naming("stapler")),
        ("This is a stapler.", Naming("stapler")),
        ("it's called a hole punch", Naming("hole punch")),
        ("this one is a stapler", Naming("stapler")),
        ("no, that's a stapler", Naming("stapler", None, "no")),
        ("yes, that's the pencil", Naming("pencil", None, "yes")),
        ("the pencil is the black one on the left", Naming("pencil", "the black one on the left")),
        ("the pencil is that one", Naming("pencil")),
        ("the long black one is the pencil", Naming("pencil", "the long black one")),
        ("that's a teddy bear", Naming("teddy bear")),
    ],
)
def test_saying_what_a_thing_is_called(text, named):
    assert naming(text) == named


@pytest.mark.parametrize(
    "text", ["that's the red one", "it's the one on the left", "yes", "that is the one", "the red one please"]
)
def test_descriptions_name_no_word(text):
    assert naming(text) is None


def test_a_word_is_kept_under_its_plainest_form():
    assert word_forms("the pencils")[:2] == ["pencil", "pencils"]
    assert word_forms("long pencil") == ["long pencil", "pencil"]
    assert word_forms("teddy bear")[0] == "teddy bear"
