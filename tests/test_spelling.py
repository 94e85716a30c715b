"""Slips of the keyboard in the closed word classes and in names (seeask.language.spelling).

"gren" is green and "rigth" right; "lefthand" and "lightblue" are two words run together; English words
("tray", "tight", "bright") are read as written, except a swap of neighbouring letters before a noun
("the bleu toothbrush"). Names: "cuo" is a cup and "cpu" a cup where a cup is on the table.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from seeask.language.expression import ROW_WORDS, parse_expression
from seeask.language.lexicon import COL_WORDS, COMPARATIVE_WORDS, RELATED_TO_NOTHING
from seeask.language.spelling import is_dropped_or_swapped, is_english, is_slip, is_swap
from seeask.vocabulary import COLORS, SHADES, canonical_color

HUES = [c for c in COLORS if len(c) >= 4]
DIRECTIONS = ["left", "right", "front", "back", "top", "bottom"]
words = st.text(alphabet="abcdefghijklmnopqrstuvwxyz", min_size=1, max_size=9)


def dropped(word: str, i: int) -> str:
    return word[:i] + word[i + 1 :]


def swapped(word: str, i: int) -> str:
    return word[:i] + word[i + 1] + word[i] + word[i + 2 :]


@settings(max_examples=200, deadline=None)
@given(words, words)
def test_a_swap_is_one_slip_and_both_ways(a, b):
    assert is_swap(a, b) == is_swap(b, a)
    if is_swap(a, b):
        assert is_slip(a, b) and is_dropped_or_swapped(a, b) and sorted(a) == sorted(b)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(HUES + DIRECTIONS), st.data())
def test_a_dropped_or_swapped_letter_of_a_colour_or_direction_reads_as_it(word, data):
    i = data.draw(st.integers(0, len(word) - 2))
    typo = data.draw(st.sampled_from([dropped(word, i), swapped(word, i)]))
    if typo == word or is_english(typo):
        return  # "bak" for back is also a word of its own; "gray" lacks no letter
    meant = parse_expression(f"the {word} cup").describe()
    got = parse_expression(f"the {typo} cup").describe()
    # the slip is read as the word, or left alone when it is as near another word ("gren": green, grey)
    assert got == meant or typo in got, (typo, got)


@pytest.mark.parametrize(
    ("text", "reading"),
    [
        ("the gren apple", "apple green"),
        ("the rigth spoon", "spoon right"),
        ("the cup on the rigth", "cup right"),
        ("the bleu toothbrush", "toothbrush blue"),  # an English word, swapped, before a noun
        ("the sliver spoon", "spoon silver"),
        ("the oragne on the left", "orange left"),  # the fruit: no noun follows the colour
        ("the tray", "tray"),  # one letter off gray, but a word: read as written
        ("the bright cup", "bright cup"),
        ("the tight lid", "tight lid"),
        ("the bleu", "bleu"),  # a swap into an English word counts only before a noun
        ("the yelow apple", "apple yellow"),
        ("the grean cup", "cup green"),  # a changed letter of a long colour, before a noun
        ("the greem cup", "cup green"),
        ("the cup that is grean", "cup grean"),  # a changed letter counts only before a noun
        ("the rad cup", "rad cup"),  # an English word, and a changed letter of a short colour
        ("the whise cup", "cup white"),  # the cost, counted by scripts/slip_risk.py
    ],
)
def test_slips_of_closed_words(text, reading):
    assert parse_expression(text).describe() == reading


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(sorted(SHADES)), st.sampled_from(HUES))
def test_a_shade_run_into_its_colour_reads_as_two_words(shade_word, hue):
    one, two = parse_expression(f"the {shade_word}{hue} mug"), parse_expression(f"the {shade_word} {hue} mug")
    assert [(c.color, c.shade) for c in one.colors] == [(c.color, c.shade) for c in two.colors]
    assert one.colors[0].color == canonical_color(hue) and one.colors[0].shade == SHADES[shade_word]


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(sorted(COL_WORDS)), st.sampled_from(["hand", "side"]), st.booleans())
def test_a_direction_run_into_hand_or_side_reads_as_two_words(side, tail, before_noun):
    one, two = (
        (f"the {w} spoon" if before_noun else f"the spoon on the {w}")
        for w in (f"{side}{tail}", f"{side} {tail}")
    )
    assert parse_expression(one).describe() == parse_expression(two).describe() == f"spoon {side}"


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from(sorted(COMPARATIVE_WORDS)),
    st.sampled_from(["to the ", "to ", "the ", ""]),
    st.sampled_from(DIRECTIONS),
)
def test_a_comparative_before_a_direction_is_that_direction_among_the_kind(comparative, filler, direction):
    entity = parse_expression(f"the pen {comparative} {filler}{direction}")
    plain = parse_expression(f"the {direction} pen")
    assert entity.phrase == "pen" and not entity.relations
    assert [(t.rows, t.cols) for t in entity.locations] == [(t.rows, t.cols) for t in plain.locations]


def test_closer_to_an_object_is_still_nearness():
    (rel,) = parse_expression("the pen closer to the book").relations
    assert rel.kind == "near" and rel.landmark.phrase == "book"


def test_higher_is_a_row_word_like_upper():
    assert ROW_WORDS["higher"] == ROW_WORDS["upper"]
    assert parse_expression("the higher knife").locations[0].rows == frozenset([ROW_WORDS["upper"]])


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(sorted(RELATED_TO_NOTHING)), st.sampled_from(["", "that isn't ", "that is not "]))
def test_a_phrase_of_nothing_nearby_or_on_top_is_that_relation_to_nothing(phrase, negation):
    (rel,) = parse_expression(f"the cup {negation}{' '.join(phrase)}").relations
    assert rel.kind == RELATED_TO_NOTHING[phrase] and rel.landmark.generic and rel.landmark.phrase is None
    assert rel.negated == (negation == "")  # "by itself": not near anything; "that isn't alone": near one


def test_a_pipeline_without_lemma_tables_falls_back_to_wordnet_nouns(monkeypatch):
    import seeask.language.spelling as spelling

    monkeypatch.setattr(spelling, "_lemma_tables", lambda: None)
    spelling.is_english.cache_clear()
    try:
        assert spelling.is_english("tray") and spelling.is_english("the")  # a noun, a stop word
        assert not spelling.is_english("gren")
    finally:
        spelling.is_english.cache_clear()
