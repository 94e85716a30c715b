import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import seeask
from seeask.pomdp.questions import RELATIVE_OPTIONS
from seeask.vocabulary import CELL_REGIONS, COLORS


@pytest.mark.parametrize(
    ("text", "response", "description"),
    [
        ("No, the other one to the right.", "no", "the other one to the right"),
        ("no, the one behind it", "no", "the one behind it"),
        ("yes", "yes", None),
        ("that's right", "yes", None),
        ("yep, that one", "yes", None),
        ("Correct!", "yes", None),
        ("the red one", None, "the red one"),
        ("not that one, the one behind the bowl", "no", "the one behind the bowl"),
        ("nope, it's the blue one", "no", "the blue one"),
        ("no, it's at the front.", "no", "at the front"),
        ("Yes, the first one on the left.", "yes", "the first one on the left"),
        ("no.", "no", None),
        # negation stays in the description, so grounding it rules out what it names
        ("it's not blue", "no", "not blue"),
        ("no, it's not blue", "no", "not blue"),
        ("no, not the red one, the green one", "no", "not the red one, the green one"),
        ("definitely not red", "no", "not red"),
        ("that's not it", "no", None),
        ("that's not it, the red one", "no", "the red one"),
        ("it is red", None, "red"),  # "it is" is a yes only on its own
    ],
)
def test_response_and_description(text, response, description):
    answer = seeask.parse_answer(text)
    assert (answer.response, answer.description) == (response, description)
    assert not answer.unsure


@pytest.mark.parametrize("text", ["I'm not sure", "I don't know", "no idea", "can't tell"])
def test_unsure(text):
    answer = seeask.parse_answer(text)
    assert answer.unsure and answer.response is None and answer.description is None


@pytest.mark.parametrize(
    ("text", "options", "response", "description"),
    [
        ("the red one", COLORS, "red", None),
        ("it's grey", COLORS, "gray", None),
        ("red, on the left", COLORS, "red", "on the left"),
        ("front left", CELL_REGIONS, "front left", None),
        ("on the left", CELL_REGIONS, "left", None),
        ("in the middle", CELL_REGIONS, "centre", None),
        # "near" before "the" is a preposition, not the near (front) row; "the far edge" is the back: the
        # simulated users' "near the far edge" was read as the front (docs/calibration.md)
        ("near the far edge, on the right side of the table", CELL_REGIONS, "back right", None),
        ("near the far edge", CELL_REGIONS, "back", None),
        ("near the front edge", CELL_REGIONS, "front", None),
        ("at the far end", CELL_REGIONS, "back", None),
        ("on the far left", CELL_REGIONS, "left", None),
        ("the near left corner", CELL_REGIONS, "front left", None),
        ("on the left, near the edge", CELL_REGIONS, "left", None),
        ("behind it", RELATIVE_OPTIONS, "behind", None),
        ("no, to the left of it", RELATIVE_OPTIONS, "left", None),
        ("yes, that's the one", RELATIVE_OPTIONS, "itself", None),
        ("not the blue one", COLORS, None, "not the blue one"),
        ("not blue, red", COLORS, "red", "not blue"),
        ("anything but blue", COLORS, None, "anything but blue"),
        ("not on the left, on the right", CELL_REGIONS, "right", "not on the left"),
        ("not to the left of it", RELATIVE_OPTIONS, None, "not to the left of it"),
        ("no, it isn't behind it", RELATIVE_OPTIONS, None, "not behind it"),
        ("uh, red", COLORS, "red", None),
        ("yelow", COLORS, "yellow", None),  # a dropped letter, as in instructions
        ("the gren one", COLORS, "green", None),
    ],
)
def test_options(text, options, response, description):
    answer = seeask.parse_answer(text, options)
    assert (answer.response, answer.description) == (response, description)


def test_an_answer_with_nothing_in_it_is_empty():
    assert seeask.parse_answer("").is_empty
    assert seeask.parse_answer("...").is_empty


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=80), st.sampled_from([None, COLORS, CELL_REGIONS, RELATIVE_OPTIONS]))
def test_parse_answer_never_raises(text, options):
    answer = seeask.parse_answer(text, options)
    assert answer.response is None or answer.response in (
        "yes",
        "no",
        *(options or ()),
        "left",
        "right",
        "front",
        "back",
    )
