"""Relations and landmarks: "the cup left of the bowl", "next to it", "between the cup and the bowl".

A relation phrase of the lexicon (the longest that starts at the cursor) opens a new entity, its
landmark, which the words after it describe; relations nest ("the cup left of the bowl behind the
bottle": the bottle is the bowl's landmark). A phrase that refers back ("to its left") relates to the
object under discussion, and "by itself" relates to nothing at all.
"""

from __future__ import annotations

from seeask.language.entity import Entity, RelationTerm, Superlative
from seeask.language.lexicon import (
    ANAPHORIC_RELATIONS,
    CORNER_WORDS,
    COUNT_WORDS,
    DEGREE_PHRASES,
    DETERMINERS,
    DIRECTION_WORDS,
    FILLER_WORDS,
    GENERIC_NOUNS,
    LOCATION_FILLER,
    NEEDS_LANDMARK,
    OPPOSITE_STACKING_PHRASES,
    ORDINALS,
    PILE_WORDS,
    RELATED_TO_NOTHING,
    RELATION_PHRASES,
)
from seeask.language.scanner import Rule, Scanner
from seeask.vocabulary import RELATIONS, canonical_color

_MAX_PHRASE = max(len(p) for p in (*RELATION_PHRASES, *ANAPHORIC_RELATIONS))
_MAX_NOTHING = max(len(p) for p in RELATED_TO_NOTHING)
# on or under all the others of its kind: the top (+1) or the bottom (-1) of their pile
_PILED = {"on": +1, "beneath": -1, "under": -1}
# what may stand between a relation word and its landmark's noun: "the three", "the left", "the second"
_LANDMARK_MODIFIERS = COUNT_WORDS | frozenset(ORDINALS) | DIRECTION_WORDS | {"-", "most"}
# nouns that finish a place on the table rather than name a landmark: "on the left side", "the far end"
_PLACE_PARTS = LOCATION_FILLER | CORNER_WORDS | DIRECTION_WORDS | {"row", "line", "column"}


def match_relation(s: Scanner, k: int = 0) -> tuple[str, int, bool] | None:
    """(kind, length, anaphoric) of the longest relation phrase starting k tokens ahead, or None."""
    for length in range(_MAX_PHRASE, 0, -1):
        phrase = s.phrase(k, length)
        if phrase in ANAPHORIC_RELATIONS:
            return ANAPHORIC_RELATIONS[phrase], length, True
        kind = RELATION_PHRASES.get(phrase)
        if kind is None:
            continue
        landmark = s.content_after(k + length)
        if not landmark or landmark in PILE_WORDS:
            continue  # no landmark ("the cup in front"), or a pile, which is a place
        if _names_a_landmark(s, k + length) and not (kind == "among" and landmark in COUNT_WORDS):
            return kind, length, False  # "near the left apple", "right of the three bottles"
        if kind in _PILED and _the_others(s, k + length):
            return kind, length, False  # "under all the others"
        if landmark in COUNT_WORDS and kind != "between":
            continue  # a count of the candidates ("in the middle of the three")
        if length == 1 and phrase[0] in NEEDS_LANDMARK and landmark in DIRECTION_WORDS | CORNER_WORDS:
            continue  # "on the left", "in the corner": a location, not a relation
        if kind in ("near", "far") and landmark in DIRECTION_WORDS - {"near"}:
            continue  # "closer to the top": a comparative location, not nearness to an object
        return kind, length, False
    return None


def _the_others(s: Scanner, k: int = 0) -> int:
    """The length of "the others", "all the others", "the other two", "the rest (of them)" k tokens
    ahead (0 when there is none)."""
    j = k
    while s.word(j) in ("all", "the"):
        j += 1
    if s.word(j) in ("others", "rest"):
        j += 1
    elif s.word(j) == "other" and s.word(j + 1) in COUNT_WORDS | {"ones"}:
        j += 2
    else:
        return 0
    return j - k + 2 if s.phrase(j, 2) == ("of", "them") else j - k


def _names_a_landmark(s: Scanner, k: int) -> bool:
    """True when, k tokens ahead, a landmark's own modifiers (a count, an ordinal, a place word) come
    before a noun, perhaps after its colours and adjectives: "near the left apple", "on top of two
    boxes", "right of the three bottles", "right of two black shoes", "on the top shelf". The modifiers
    then describe the landmark, and the noun is its head ("of the three red ones" counts candidates)."""
    j = s.i + k
    while j < len(s.tokens) and s.tokens[j].text in DETERMINERS:
        j += 1
    first = j
    while j < len(s.tokens) and s.tokens[j].text in _LANDMARK_MODIFIERS:
        j += 1
    if j == first:
        return False
    while j + 1 < len(s.tokens) and (
        s.tokens[j].pos == "ADJ" or canonical_color(s.tokens[j].text) is not None
    ):
        j += 1
    if j >= len(s.tokens):
        return False
    tok = s.tokens[j]
    return tok.pos in ("NOUN", "PROPN") and tok.text not in _PLACE_PARTS | FILLER_WORDS | GENERIC_NOUNS


def _relation(s: Scanner) -> bool:
    found = match_relation(s)
    if found is None:
        return False
    kind, length, anaphoric = found
    if s.phrase(0, length) in OPPOSITE_STACKING_PHRASES:
        s.negate_next = not s.negate_next  # "off the tray": not on it
    s.i += length
    others = _the_others(s) if kind in _PILED else 0
    if others:  # "the notebook lying on the others": the top of their pile
        s.i += others
        s.current.superlatives.append(Superlative("stack", _PILED[kind], negated=s.take_negation()))
        return True
    landmark = Entity(anaphor=anaphoric)
    s.attach_relation(kind, landmark)
    if not anaphoric:
        s.current = landmark
    return True


def _just_beside(s: Scanner) -> bool:
    """ "just right of the middle one", "a bit left of the vase", "slightly behind the cup": on that side
    of the landmark and the nearest one there."""
    for length in (2, 1):
        if s.phrase(0, length) not in DEGREE_PHRASES | {("just",)}:
            continue
        found = match_relation(s, length)
        if found is None or found[0] not in RELATIONS or found[2]:
            return False
        owner = s.current
        s.i += length
        _relation(s)
        owner.superlatives.append(Superlative("near", +1, landmark=s.current))
        return True
    return False


def _related_to_nothing(s: Scanner) -> bool:
    """ "the cup by itself", "the empty plate": near (under) nothing, the negation of "near anything"."""
    for length in range(_MAX_NOTHING, 0, -1):
        kind = RELATED_TO_NOTHING.get(s.phrase(0, length))
        if kind is not None:
            s.i += length
            anything = Entity(generic=True, words=["anything"])
            s.current.relations.append(RelationTerm(kind, anything, negated=not s.take_negation()))
            return True
    return False


def _second_landmark(s: Scanner) -> bool:
    """ "between the cup and the bowl": "and" opens the second landmark of the open "between"."""
    if s.word() != "and" or s.open_between is None:
        return False
    s.i += 1
    s.open_between.second = Entity()
    s.current = s.open_between.second
    s.open_between = None
    return True


def other_landmarks_take_the_kind(entity: Entity) -> None:
    """ "the spoon left of the other one": the landmark is another object of the described kind."""
    landmarks = [r.landmark for r in entity.relations] + [r.second for r in entity.relations if r.second]
    landmarks += [s.landmark for s in entity.superlatives if s.landmark is not None]
    for landmark in landmarks:
        if landmark.other and landmark.phrase is None and entity.phrase is not None:
            landmark.phrase = entity.phrase
            landmark.generic = False


RULES = (
    Rule(40, _related_to_nothing),
    Rule(69, _just_beside),
    Rule(70, _relation),
    Rule(120, _second_landmark),
)
