"""`seeask bench colour-words`: the agent meets the colour words the simulated users say."""

from __future__ import annotations

import pytest

from seeask.sim.bench.colour_words import (
    WordReading,
    markdown,
    painted_colours,
    read_words,
    spoken_words,
    summary,
)


def test_what_users_say_of_a_colour_sums_to_everyone_and_goes_beyond_basic_words():
    for painted in painted_colours():
        said = spoken_words(painted)
        assert sum(said.values()) == pytest.approx(1.0)
        assert len(said) >= 4  # the basic word and several survey names
    assert "scarlet" in spoken_words("red") and "medium grey" in spoken_words("gray")


def test_the_agent_reads_its_own_colour_names_right_and_a_word_with_no_colour_as_none():
    readings = read_words({"red": {"red": 0.5, "zzz": 0.5}, "gray": {"grey": 1.0}, "white": {"white": 1.0}})
    by_word = {r.word: r for r in readings}
    assert by_word["red"].answer_right and by_word["red"].instruction_right
    assert by_word["grey"].answer == "gray" and by_word["white"].instruction == "white"
    assert by_word["zzz"].answer is None and not by_word["zzz"].answer_right


def test_the_summary_weighs_words_by_how_often_users_say_them():
    readings = [
        WordReading("red", "scarlet", 0.75, "red", "red"),
        WordReading("red", "cherry", 0.25, None, "pink"),
    ]
    s = summary(readings)
    assert s["answer"] == {"distinct_words_right": 0.5, "as_said_right": 0.75}
    assert s["instruction"]["as_said_right"] == 0.75
    table = markdown(readings, "seeask bench colour-words")
    assert "| red | cherry | 25% | **none** | **pink** |" in table
