"""Ordinals and superlatives: "the leftmost cup", "the one closest to the plate", "the second mug from
the right", "the last one", "the cup nearest the edge", and the count of candidates they rank among
("the middle one of the three").

Each reads into a Superlative: the rank-th most extreme object along a measure (a direction, size,
height, lightness, the distance to the table's edge, or nearness to a landmark), which grounding ranks
among the candidates.
"""

from __future__ import annotations

from seeask.language.entity import Entity, Frame, Superlative
from seeask.language.frame import frame_of
from seeask.language.lexicon import (
    CLOSEST_WORDS,
    COUNT_WORDS,
    COUNTS,
    DIRECTION_MEASURE,
    EDGE_PLACES,
    EDGE_SUPERLATIVES,
    EDGE_WORDS,
    EXTREME_WORDS,
    FILLER_WORDS,
    GENERIC_NOUNS,
    MIDDLE_SIZE_WORDS,
    ORDINALS,
    SIZE_SCALE,
    SIZE_SUFFIXES,
    SUPERLATIVES,
    VIEWER_WORDS,
)
from seeask.language.scanner import Rule, Scanner

_MAX_EDGE_OPENER = max(len(p) for p in (*EDGE_SUPERLATIVES, *EDGE_PLACES))
_ARTICLES = ("the", "a", "an")


def _superlative(s: Scanner) -> bool:
    w0 = s.word()
    frame: Frame = None
    if w0.endswith("most") and w0 not in SUPERLATIVES and w0[:-4].rstrip("-") in DIRECTION_MEASURE:
        measure = DIRECTION_MEASURE[w0[:-4].rstrip("-")]
        s.i += 1
    elif (
        w0 in ("left", "right", "front", "back")
        and s.word(1) in ("-", "most")
        and (s.word(1) == "most" or s.word(2) == "most")
    ):
        measure = DIRECTION_MEASURE[w0]
        s.i += 2 if s.word(1) == "most" else 3
    elif w0 in SUPERLATIVES and not (w0 in s.nouns and not _noun_follows(s)):
        measure = SUPERLATIVES[w0]  # "the lighter" beside a lighter is the lighter; "the lighter one" ranks
        s.i += 1
        if measure[0] == "area":
            s.skip(*SIZE_SUFFIXES)  # "medium-sized", "large-ish"
        if w0 in SIZE_SCALE:
            scaled = Superlative(*measure, negated=s.take_negation(), scale=SIZE_SCALE[w0])
            s.current.superlatives.append(scaled)
            return True
    elif w0 in MIDDLE_SIZE_WORDS and s.word(1 + (s.word(1) == "-")) in ("sized", "size"):
        measure = ("area", 0)  # "mid-sized", "middle-sized", "average size": the one in the middle
        s.i += 1
        s.skip(*SIZE_SUFFIXES)
    elif w0 in EXTREME_WORDS or w0 in CLOSEST_WORDS:
        j = 1
        while s.word(j) in ("to", "the", "on", "at", "from"):
            j += 1
        target = s.word(j)
        if target in DIRECTION_MEASURE and (w0 in EXTREME_WORDS or target not in ("near", "far")):
            measure = DIRECTION_MEASURE[target]  # "furthest to the left", "nearest the front"
            s.i += j + 1
        elif target in VIEWER_WORDS or target == "" or j == 1:
            # "closest to me", "the nearest cup": nearest the viewer; "furthest from you": away
            measure = ("y", -1) if w0 in CLOSEST_WORDS else ("y", +1)
            frame = frame_of([target])
            s.i += j + 1 if target in VIEWER_WORDS else 1
        else:  # "closest to the bowl", "nearest the plate": nearest a landmark
            s.i += 2 if s.word(1) in ("to", "from") else 1
            landmark = Entity()
            s.current.superlatives.append(
                Superlative(
                    "near",
                    +1 if w0 in CLOSEST_WORDS else -1,
                    landmark=landmark,
                    negated=s.take_negation(),
                )
            )
            s.current = landmark
            return True
    else:
        return False
    s.current.superlatives.append(Superlative(*measure, negated=s.take_negation(), frame=frame))
    return True


def _noun_follows(s: Scanner) -> bool:
    """True when the word at the cursor is said of what follows ("the lighter cup", "the lighter of the
    two", "the lighter one"), not a noun itself ("the lighter", "the lighter please")."""
    nxt = s.tokens[s.i + 1] if s.i + 1 < len(s.tokens) else None
    if nxt is None or nxt.text in FILLER_WORDS:
        return False
    return nxt.pos in ("NOUN", "PROPN") or nxt.text in GENERIC_NOUNS or nxt.text == "of"


def _edge(s: Scanner) -> bool:
    """ "the one nearest the edge of the table", "the mug at the edge", "the bowl farthest from the edge":
    ranked by the distance to the table's edge (grounding takes the nearest side of the workspace).

    A named side ranks along that side: "nearest the front edge" is the frontmost, "at the far edge" the
    backmost.
    """
    for length in range(_MAX_EDGE_OPENER, 0, -1):
        opener = s.phrase(0, length)
        if opener in EDGE_SUPERLATIVES or opener in EDGE_PLACES:
            break
    else:
        return False
    j = length
    while s.word(j) in _ARTICLES:
        j += 1
    if j == length and opener in EDGE_PLACES:
        return False  # "the near edge": "near" says which edge, it is no place word here
    side = s.word(j) if s.word(j) in DIRECTION_MEASURE else None
    j += side is not None
    if s.word(j) in s.workspace:  # "the table edge", "the table's edge"
        j += 2 if s.word(j + 1) in ("'s", "s") else 1
    if s.word(j) not in EDGE_WORDS:
        return False
    if side not in (None, "near", "far") and opener in EDGE_PLACES:
        return False  # "at the left edge": a location, which the location words read
    j += 1
    k = j + 1
    while s.word(k) in _ARTICLES:
        k += 1
    if s.word(j) == "of":  # "the edge of the table"; "the edge of the plate" is the plate's, a landmark
        if s.word(k) not in s.workspace:
            return False
        j = k + 1
    s.i += j
    near = EDGE_SUPERLATIVES.get(opener) or EDGE_PLACES[opener]
    if side is None:
        measure, sign = "edge", near
    else:  # nearest the front edge: the frontmost; farthest from it: the backmost
        measure, sign = DIRECTION_MEASURE[side][0], -near * DIRECTION_MEASURE[side][1]
    s.current.superlatives.append(Superlative(measure, sign, negated=s.take_negation()))
    return True


def _ordinal(s: Scanner) -> bool:
    rank = ORDINALS.get(s.word())
    if rank is None:
        return False
    s.i += 1
    ranked = SUPERLATIVES.get(s.word())
    if ranked is not None and ranked[1] != 0:  # "the second biggest", "the third darkest"
        s.i += 1
        s.current.superlatives.append(Superlative(*ranked, rank=rank, negated=s.take_negation()))
        return True
    # the counting direction, if said: "second from the right", "third on the left"
    measure, sign = "x", -1
    for j in range(0, 4):
        if s.word(j) in ("from", "on", "at", "in") and s.word(j + 1) in (
            "the",
            "left",
            "right",
            "front",
            "back",
        ):
            k = j + 1 + (s.word(j + 1) == "the")
            if s.word(k) in DIRECTION_MEASURE:
                measure, sign = DIRECTION_MEASURE[s.word(k)]
                del s.tokens[s.i + j : s.i + k + 1]  # consumed: not read again as a location
                break
    if rank == -1:  # "the last one (on the right)": the most extreme the other way round
        rank, sign = 1, (-sign if measure == "x" and sign == -1 else sign)
    s.current.superlatives.append(Superlative(measure, sign, rank=rank, negated=s.take_negation()))
    return True


def _count(s: Scanner) -> bool:
    """ "of the three", "of the two cups": how many candidates there are, which grounding knows."""
    j = 1 if s.word() == "of" else 0
    while s.word(j) in ("the", "these", "those"):
        j += 1
    if s.word(j) not in COUNT_WORDS:
        return False
    s.i += j + 1
    ranked = SUPERLATIVES.get(s.word())
    if s.word(-1) in COUNTS and ranked is not None and ranked[1] != 0:  # "of the two small mugs"
        s.i += 1
        rank = COUNTS[s.word(-2)]
        s.current.superlatives.append(Superlative(*ranked, rank=rank, within=True, negated=s.take_negation()))
    return True


# the edge goes before relations and superlatives, which would read it as a landmark
RULES = (Rule(65, _edge), Rule(80, _superlative), Rule(90, _ordinal), Rule(110, _count))
