"""Negation and corrections: "the cup that is not red", "anything but the blue one", "the red thing that
isn't the mug", "the cup on the right... no wait, the left one", "not the fork, the spoon left of it".

A negation word waits (``Scanner.negate_next``) for the term after it, which takes it: a colour, place,
relation or rank is negated; a kind becomes the kind the object is not (``Entity.excluded``). A
correction (``seeask.language.correction``) withdraws what was said first and keeps what it did not
repeat.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from seeask.language.correction import split_correction, withdrawn_opening
from seeask.language.entity import Entity
from seeask.language.lexicon import (
    EXCEPTIVE_QUANTIFIERS,
    GENERIC_NOUNS,
    NEGATION_PHRASES,
    NEGATIONS,
    VIEWER_WORDS,
)
from seeask.language.relations import match_relation
from seeask.language.scanner import Rule, Scanner


def _negation(s: Scanner) -> bool:
    if s.phrase(0, 2) in NEGATION_PHRASES:
        s.negate_next = True
        s.i += 2
        return True
    exceptive = s.word() == "but" and any(t.text in EXCEPTIVE_QUANTIFIERS for t in s.tokens[: s.i])
    if s.word() in NEGATIONS or exceptive:  # "any marker but the blue one"
        s.negate_next = True
        s.i += 1
        return True
    return False


def _excluded_kind(s: Scanner) -> bool:
    """ "the red thing that isn't the mug", "not the hammer, the other one": not that kind; "the can that
    is not soup": not what the words say of it."""
    tok = s.tokens[s.i]
    if not s.negate_next or tok.text in VIEWER_WORDS | s.workspace | GENERIC_NOUNS:
        return False
    said_of_the_head = tok.pos == "ADJ" and bool(s.current.words)  # "the glass that isn't clear"
    if not (tok.pos in ("NOUN", "PROPN") or said_of_the_head) or _negation_reaches_on(s):
        return False
    s.current.excluded = " ".join(filter(None, [s.current.excluded, tok.lemma]))
    s.take_negation()
    s.i += 1
    return True


def _negation_reaches_on(s: Scanner) -> bool:
    """ "not the banana on the plate": a leading negation covers the relation after the noun."""
    described = s.current.words or s.current.colors or s.current.generic
    return not described and match_relation(s, 1) is not None


def parse_corrected(text: str, parse: Callable[[str], Entity]) -> Entity:
    """The Entity ``text`` describes once a correction in it is applied, each part read by ``parse``."""
    taken_back, said = split_correction(withdrawn_opening(text))
    entity = parse(said)
    if taken_back and not entity.phrase and set(entity.words) <= {"one", "ones"} and not entity.other:
        # "the cup on the right... no wait, the left one": the correction keeps the kind it did not repeat
        kind = parse(taken_back).phrase
        entity = replace(entity, phrase=kind, generic=entity.generic and not kind)
    for rel in entity.relations:
        if entity.excluded and rel.landmark.anaphor and not rel.landmark.phrase:
            rel.landmark = Entity(phrase=entity.excluded)  # "not the fork, the spoon left of it": the fork
    return entity


RULES = (Rule(20, _negation), Rule(145, _excluded_kind))
