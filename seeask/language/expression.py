"""Decomposition of a referring expression into the parts grounding multiplies (paper, Section IV-B).

"the blue cup on the left in front of the red bowl" becomes an Entity whose self-referential part is
"cup" with colour blue, whose location part is "on the left", and whose relation part is "in front of"
another Entity (the red bowl). Relations nest ("the cup left of the bowl behind the bottle": the bottle
is the bowl's landmark). Beyond the paper: stacking ("the fork on the tray", "the book with the cup on
top"), proximity and sets ("far from", "between the X and the Y", "among the bowls"), superlatives
("the leftmost cup", "the one closest to the plate"), ordinals ("the second mug from the right"), the
speaker's frame ("nearest to me", "on your left"), "the other X", disjunctions ("the black or the red
one"), negation ("the cup that is not red"), and anaphora for answers ("it", "the one next to it").

The spaCy pipeline tokenises, tags and lemmatises; the structure comes from a left-to-right scan
(``seeask.language.scanner``) that matches the phrase tables of ``seeask.language.lexicon`` (longest
phrase first) rather than from the dependency tree, because the small English parser attaches "on the
left" and "in front of" to the verb instead of the noun (measured, see docs/design.md).

This module is the driver: it gathers the rules of the construction modules below into one Grammar and
finishes the structure once every token is read. A new phrasing is a row of the lexicon or a Rule in the
module of its construction, not a change here.
"""

from __future__ import annotations

from seeask.errors import InstructionError
from seeask.language import alternatives, colors, locations, negation, phrase, ranking, relations, stacking
from seeask.language.alternatives import first_reading, share_head
from seeask.language.entity import (
    ColorTerm,
    Entity,
    LocationTerm,
    RelationTerm,
    Superlative,
    drop_landmarks,
    walk,
)
from seeask.language.frame import frame_landmarks_to_locations
from seeask.language.lexicon import ROW_WORDS
from seeask.language.negation import parse_corrected
from seeask.language.phrase import finish_phrase
from seeask.language.relations import other_landmarks_take_the_kind
from seeask.language.scanner import Grammar
from seeask.language.tokens import CLOSED_WORDS, respelled, strip_request, tokens_of

__all__ = [
    "CLOSED_WORDS",
    "GRAMMAR",
    "ROW_WORDS",
    "ColorTerm",
    "Entity",
    "LocationTerm",
    "RelationTerm",
    "Superlative",
    "drop_landmarks",
    "parse_description",
    "parse_expression",
    "respelled",
    "walk",
]


def _finish(root: Entity, workspace: frozenset[str]) -> Entity:
    """The passes over the whole structure: phrases from the words left, places for table and viewer
    landmarks, then the words readings and landmarks share."""
    for entity in list(walk(root)):
        finish_phrase(entity, workspace)
        frame_landmarks_to_locations(entity, workspace)
    for entity in list(walk(root)):
        if entity.alternatives:
            share_head(entity)
        other_landmarks_take_the_kind(entity)
    return first_reading(root)


# every construction's rules; each rule's order, not its module's place here, decides when it is tried
GRAMMAR = Grammar(
    rules=(
        *phrase.RULES,
        *negation.RULES,
        *alternatives.RULES,
        *relations.RULES,
        *stacking.RULES,
        *ranking.RULES,
        *locations.RULES,
        *colors.RULES,
    ),
    finish=_finish,
)


def parse_expression(
    text: str, *, allow_anaphora: bool = False, nouns: frozenset[str] = frozenset()
) -> Entity:
    """Decompose ``text`` into an Entity; InstructionError when it describes no object at all.

    ``nouns`` are words with a second reading that name an object in the scene at hand ("table" when a
    table is among the objects, "lighter" beside a lighter): they are read as that object's name.
    """
    if not isinstance(text, str) or not text.strip():
        raise InstructionError("the instruction is empty: say which object you mean, e.g. 'give me the cup'")
    entity = parse_corrected(text, lambda said: GRAMMAR.parse(strip_request(tokens_of(said)), nouns))
    if entity.is_empty or (entity.anaphor and not allow_anaphora and not entity.phrase):
        raise InstructionError(
            f"{text.strip()!r} does not describe an object: name it, give its colour or say where it is"
        )
    return entity


def parse_description(text: str | None) -> Entity | None:
    """Words of an answer that describe an object, parsed ("it" allowed); None when there are none or
    they describe nothing."""
    if not text:
        return None
    try:
        return parse_expression(text, allow_anaphora=True)
    except InstructionError:
        return None
