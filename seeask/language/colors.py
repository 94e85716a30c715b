"""Colours said of an object: "the blue cup", "light blue", "dark-blue", "bluish", "the navy one", "the
dark one", "a pale dot", "almost black".

A colour word of ``seeask.vocabulary`` (with a shade word before it, or "-ish" on it) becomes a
ColorTerm; a word that is both a colour and a thing ("orange") is the colour only before a noun. A
lightness said without a hue ("the tiny dark one") is a LightnessTerm: lightness is a scale a person
reads without a hue (black, dark grey, grey, light grey, white). A degree before a colour, a lightness
or a comparative ("almost black", "slightly darker", "mid grey") adds nothing.
"""

from __future__ import annotations

from seeask.language.entity import ColorTerm, LightnessTerm
from seeask.language.lexicon import (
    APPROXIMATE_WORDS,
    DEGREE_PHRASES,
    DIRECTION_WORDS,
    GENERIC_NOUNS,
    LIGHTNESS_WORDS,
    NOUN_COLORS,
    SUPERLATIVES,
)
from seeask.language.relations import match_relation
from seeask.language.scanner import Rule, Scanner
from seeask.vocabulary import SHADES, canonical_color, ish_hue, shade


def _color(s: Scanner) -> bool:
    lighter = SHADES.get(s.word(), 0.0)  # "light blue", "dark-blue": a shade word before the hue
    k = (2 if s.word(1) == "-" else 1) if lighter else 0
    word = s.word(k)
    color = canonical_color(word) or ish_hue(word)  # "bluish", "reddish": the hue, said loosely
    if color is None:
        return False
    s.i += k
    if word in NOUN_COLORS and not _noun_follows(s):
        s.i -= k
        return False  # "the orange to the right of ...": the fruit, not the colour
    s.i += 1
    s.skip("-", "colored", "coloured", "ish", "ish-")
    s.current.colors.append(ColorTerm(color, negated=s.take_negation(), shade=lighter or shade(word)))
    return True


def _noun_follows(s: Scanner) -> bool:
    nxt = s.tokens[s.i + 1] if s.i + 1 < len(s.tokens) else None
    return (
        nxt is not None
        and (nxt.pos in ("NOUN", "PROPN") or nxt.text in GENERIC_NOUNS)
        and (match_relation(s, 1) is None and nxt.text not in DIRECTION_WORDS)
    )


def _degree(s: Scanner) -> bool:
    """ "slightly darker", "a bit bigger", "almost black", "mid-grey": the degree says nothing here."""
    for length in (2, 1):
        if s.phrase(0, length) not in DEGREE_PHRASES:
            continue
        k = length + (s.word(length) == "-")
        graded = s.word(k)
        if graded in SUPERLATIVES or graded in LIGHTNESS_WORDS or graded in SHADES or _is_colour(graded):
            s.i += k
            return True
    return False


def _approximate(s: Scanner) -> bool:
    """ "almost black", "nearly white", "off-white": a grey one step from that end of the lightness
    scale (a dark or a light grey); "almost red" is red."""
    if s.word() not in APPROXIMATE_WORDS:
        return False
    k = 1 + (s.word(1) == "-")
    end = canonical_color(s.word(k))
    if end not in ("black", "white"):
        return False
    s.i += k + 1
    shade_ = -1.0 if end == "black" else 1.0
    s.current.colors.append(ColorTerm("gray", negated=s.take_negation(), shade=shade_))
    return True


def _is_colour(word: str) -> bool:
    return canonical_color(word) is not None or ish_hue(word) is not None


def _lightness(s: Scanner) -> bool:
    """ "the tiny dark one", "the dark dot", "the dot that's light": a lightness without a hue, before
    what it describes or after a described object; "turn off the light" keeps its noun."""
    side = LIGHTNESS_WORDS.get(s.word())
    if side is None:
        return False
    nxt = s.tokens[s.i + 1] if s.i + 1 < len(s.tokens) else None
    before_noun = nxt is not None and (
        nxt.pos in ("NOUN", "PROPN") or nxt.text in GENERIC_NOUNS or nxt.text in SUPERLATIVES
    )
    said_of_it = nxt is None and bool(s.current.words)
    if not (before_noun or said_of_it) or (nxt is not None and match_relation(s, 1) is not None):
        return False
    s.i += 1
    s.current.lightness.append(LightnessTerm(side, negated=s.take_negation()))
    return True


# "off-white" before "off the tray" is read as a relation
RULES = (Rule(66, _approximate), Rule(75, _degree), Rule(130, _color), Rule(135, _lightness))
