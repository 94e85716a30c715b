"""The tokens the scanner reads: spaCy's, lower-cased, with run-together words split and slips respelled.

Also the request around the object phrase ("could you please give me ... for me"), which is dropped
before the scan: it says what to do with the object, not which object.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from seeask.language.clauses import object_span
from seeask.language.lexicon import (
    COL_WORDS,
    DIRECTION_COMPOUND_TAILS,
    DIRECTION_WORDS,
    MIDDLE_WORDS,
    ROW_WORDS,
)
from seeask.language.nlp import load_nlp
from seeask.language.spelling import is_changed_colour, is_dropped_or_swapped, is_english, is_swap
from seeask.language.task_words import MOTION_VERBS, REQUEST_TAILS, REQUEST_WORDS
from seeask.language.wordnet import default_wordnet
from seeask.vocabulary import COLOR_SYNONYMS, COLORS, canonical_color, split_color_compound

if TYPE_CHECKING:
    from spacy.tokens import Token as SpacyToken


@dataclass
class Token:
    text: str  # lower case
    pos: str
    lemma: str


def tokens_of(text: str) -> list[Token]:
    """spaCy tokens of ``text``, lower-cased, with punctuation dropped, run-together words split
    ("lefthand", "lightblue") and slips of the closed word classes respelled ("gren", "rigth")."""
    doc = load_nlp()(text.lower())
    span = object_span(doc)  # in a request of clauses, only the action's object
    indices = range(len(doc)) if span is None else span.indices
    respelled = {} if span is None else span.respelled
    tokens = [
        Token(respelled[i], "ADP", respelled[i]) if i in respelled else Token(t.text, t.pos_, _lemma(t))
        for i, t in ((i, doc[i]) for i in indices)
        if not t.is_punct and not t.is_space
    ]
    tokens = [part for tok in tokens for part in _split(tok)]
    return [_respelled(tok, tokens[k + 1] if k + 1 < len(tokens) else None) for k, tok in enumerate(tokens)]


def _lemma(tok: SpacyToken) -> str:
    """spaCy's lemma, but a plural noun WordNet names as a thing of its own keeps its form ("scissors",
    "tongs": the lemmatizer's "scissor" and "tong" name nothing, and "the glasses" are no glass)."""
    if tok.pos_ == "NOUN" and tok.lemma_ != tok.text and default_wordnet().is_plural_noun(tok.text):
        return tok.text
    return tok.lemma_


# the closed word classes a slip is read back onto: colours and directions
CLOSED_WORDS = frozenset(COLORS) | frozenset(COLOR_SYNONYMS) | frozenset(ROW_WORDS) | frozenset(COL_WORDS)
CLOSED_WORDS |= MIDDLE_WORDS


def _split(tok: Token) -> list[Token]:
    """A word that is not English but two closed-class words run together, as those two words; a place
    said loosely ("leftish", "middleish") as the place."""
    if tok.text.endswith("ish") and tok.text[:-3] in DIRECTION_WORDS:
        return [Token(tok.text[:-3], "ADJ", tok.text[:-3])]
    if is_english(tok.text):
        return [tok]
    parts = split_color_compound(tok.text)
    if parts is None:
        cuts = [
            (tok.text[:cut], tok.text[cut:])
            for cut in range(3, len(tok.text) - 2)
            if tok.text[:cut] in DIRECTION_WORDS and tok.text[cut:] in DIRECTION_COMPOUND_TAILS
        ]
        parts = cuts[0] if cuts else None
    return [tok] if parts is None else [Token(w, "ADJ", w) for w in parts]


def _respelled(tok: Token, following: Token | None) -> Token:
    """``tok``, or the one colour or direction word it is a slip of (``respelled``)."""
    meant = respelled(tok.text, before_noun=following is not None and following.pos in ("NOUN", "PROPN"))
    return tok if meant == tok.text else Token(meant, "ADJ", meant)


def respelled(word: str, *, before_noun: bool = False) -> str:
    """``word``, or the one colour or direction word it is a slip of: a letter dropped or two swapped
    ("gren", "rigth"), or before a noun one letter of a colour of 5 letters or more changed ("the grean
    cup"; of 28,358 one-letter slips of the household names that are not English, 15 read as another
    closed word by the first rule, "bown" as brown, 27 by both, scripts/slip_risk.py). An English word
    is a slip only as a swap of neighbouring letters before a noun ("the bleu toothbrush")."""
    if word in CLOSED_WORDS:
        return word
    if not is_english(word):
        # a dropped letter or a swap; a changed letter makes slips of names too ("eray"), so only onto a
        # colour of 5 letters or more and before a noun ("the grean cup")
        meant = [
            w
            for w in CLOSED_WORDS
            if is_dropped_or_swapped(word, w)
            or (before_noun and canonical_color(w) is not None and is_changed_colour(word, w))
        ]
    elif before_noun:
        meant = [w for w in CLOSED_WORDS if canonical_color(w) is not None and is_swap(word, w)]
    else:
        meant = []
    if len({canonical_color(w) or w for w in meant}) != 1:
        return word  # no slip, or a slip of two different words ("pnk": pink or punk is no guess)
    return meant[0]


def strip_request(tokens: list[Token]) -> list[Token]:
    """Drop the request around the object phrase: "could you please give me ..." and "... for me",
    with a verb of going said before the request's verb ("go grab me ...", "come and get ...")."""
    i = 0
    while i < len(tokens) and (
        tokens[i].text in REQUEST_WORDS
        or tokens[i].pos in ("AUX", "INTJ", "SCONJ")
        or _goes_to_request(tokens, i)
    ):
        if tokens[i].text == "it" or (tokens[i].text in ("that", "this") and i + 1 < len(tokens)):
            break
        i += 1
    end = len(tokens)
    for tail in sorted(REQUEST_TAILS, key=len, reverse=True):
        if end - i > len(tail) and tuple(t.text for t in tokens[end - len(tail) : end]) == tail:
            end -= len(tail)
            break
    return tokens[i:end]


def _goes_to_request(tokens: list[Token], i: int) -> bool:
    """True at a verb of going (or the "and" after it) that leads on to the request's verb: "go" of "go
    grab me the mug", "come and get the cup", "go snag me the jar"."""
    k = i
    while k < len(tokens) and (tokens[k].lemma in MOTION_VERBS or tokens[k].text == "and"):
        k += 1
    return k > i and k < len(tokens) and (tokens[k].text in REQUEST_WORDS or tokens[k].pos == "VERB")
