"""The task around the object: which words of a request name the object to act on.

"go to the kitchen and bring me the mug on the right", "in the office on the second floor, grab the pen
next to the laptop", "turn off the lamp", "give the side table a wipe", "the dish soap, bring it over
here": rooms, floors and routes are context, the object is the object of the action verb, and a
conjunction of clauses keeps the last action's object ("it" there refers back to the object named
before it). spaCy's dependency parse gives these roles (the clause structure only: the words of the
object phrase are still read by the scanner, since the small parser attaches "on the left" to the verb).

``object_span`` returns the token indices of the doc that describe the object, with the words a
removal verb's source is said in respelled as the place the object is ("take the mug off the tray":
the mug on the tray); None when the text has no action with an object (a bare description or an answer).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from seeask.language.lexicon import RELATION_PHRASES
from seeask.language.task_words import (
    ACT_NOUNS,
    DESTINATION_WORDS,
    MOTION_VERBS,
    PART_NOUNS,
    PARTICLES,
    PLACEMENT_VERBS,
    REMOVAL_SOURCES,
    REMOVAL_VERBS,
    STATIVE_VERBS,
)
from seeask.vocabulary import HOUSEHOLD_OBJECTS

if TYPE_CHECKING:
    from spacy.tokens import Doc, Token

_SPINE = frozenset(["ROOT", "conj", "xcomp", "advcl", "ccomp", "parataxis"])
_UNLABELLED = "dep"  # the small parser's label for a clause it could not name ("go there, then pass me X")
_OBJECTS = frozenset(["dobj", "dative", "obj", "iobj"])
_PRONOUNS = frozenset(["it", "them", "this", "that", "those", "these"])
_SUBJECT_PRONOUNS = frozenset(["you", "i", "we", "u"])
_RECIPIENTS = frozenset(["me", "us", "him", "her", "you", "myself", "u"])
_MAX_RELATION = max(len(p) for p in RELATION_PHRASES)


@dataclass(frozen=True)
class ObjectSpan:
    """The tokens (doc indices, in order) that describe the object, and words to read differently."""

    indices: tuple[int, ...]
    respelled: dict[int, str] = field(default_factory=dict)


@dataclass(frozen=True)
class _Action:
    verb: Token
    obj: Token  # the first token of the object's head noun phrase ("the" of "the mug")
    head: Token  # the object's head noun


def object_span(doc: Doc) -> ObjectSpan | None:
    """The words of ``doc`` that name the object to act on, or None when no action has an object."""
    actions = [a for a in (_action(v) for v in doc if _is_action_verb(v)) if a is not None]
    if not actions:
        return None
    chosen = actions[-1]
    if chosen.head.text in _PRONOUNS:  # "... and bring it to me": the object named before it
        earlier = [a for a in actions[:-1] if a.head.text not in _PRONOUNS]
        topic = _topic(doc, chosen)
        if earlier:
            chosen = earlier[-1]
        elif topic is not None:
            return ObjectSpan(tuple(range(topic.left_edge.i, topic.right_edge.i + 1)))
        else:
            return None
    return _span(doc, chosen)


def _is_action_verb(tok: Token) -> bool:
    """A verb on the sentence's spine (not inside a noun phrase: "the plate holding the banana") that is
    not a motion or a stative verb, said to the robot (no subject other than a pronoun, or a subject
    split off by a comma: "the sponge, throw it away")."""
    if tok.pos_ != "VERB" or not _on_spine(tok) or (tok.i == 0 and tok.text in HOUSEHOLD_OBJECTS):
        return False  # "fork on top of the tray": a noun the parser took for a verb
    if tok.lemma_ in MOTION_VERBS or tok.lemma_ in STATIVE_VERBS or tok.text in STATIVE_VERBS:
        return False
    if any(c.pos_ == "SCONJ" and c.i < tok.i for c in tok.children):
        return False  # "when you get a chance", "if you can": a condition, not the task
    for child in tok.children:
        if child.dep_ == "nsubj" and child.text not in _SUBJECT_PRONOUNS:
            between = tok.doc[child.i + 1 : tok.i]
            if not any(t.is_punct for t in between):
                return False
    return True


def _on_spine(tok: Token) -> bool:
    """A clause of the sentence, also one joined by "then" that the parser left unlabelled ("head to the
    kitchen, then pass me the jar": "pass" is a ``dep`` of "head")."""
    if tok.dep_ in _SPINE:
        return True
    return (
        tok.dep_ == _UNLABELLED
        and tok.head is not tok
        and tok.head.dep_ in _SPINE
        and tok.head.pos_ == "VERB"
    )


def _action(verb: Token) -> _Action | None:
    """The verb's object: its direct object, the thing given an act ("give the table a wipe"), or the
    noun after a particle the parser took for a preposition ("switch on the lamp")."""
    objects = [c for c in verb.children if c.dep_ in _OBJECTS and c.i > verb.i and c.text not in _RECIPIENTS]
    things = [c for c in objects if c.lemma_ not in ACT_NOUNS]
    if not things and not objects:
        nxt = verb.doc[verb.i + 1] if verb.i + 1 < len(verb.doc) else None
        if nxt is not None and nxt.head == verb and nxt.text in PARTICLES and nxt.dep_ in ("prep", "prt"):
            things = [c for c in nxt.children if c.dep_ == "pobj"]
    if not things:
        return None
    head = min(things, key=lambda c: c.i)
    whole = _whole_of_part(head)
    if whole is not None:  # "clean the outside of the jar": the jar
        return _Action(verb, whole.left_edge, whole)
    # the object begins after the verb, its particle and the recipient, whatever the parser made of
    # the words there ("hand me that towel thingy")
    start = verb.i + 1
    while start < head.i and (
        verb.doc[start].text in _RECIPIENTS | PARTICLES
        or (verb.doc[start].head == verb and verb.doc[start].dep_ in ("prt", "advmod"))
    ):
        start += 1  # "hand me ...", "pick up ...", "put away ..."
    return _Action(verb, verb.doc[min(start, head.left_edge.i)], head)


def _whole_of_part(noun: Token) -> Token | None:
    """The noun of "of ..." after a part noun ("the outside of the jar", "the top of the box")."""
    if noun.lemma_ not in PART_NOUNS:
        return None
    for prep in noun.children:
        if prep.dep_ == "prep" and prep.text == "of":
            return next((c for c in prep.children if c.dep_ == "pobj"), None)
    return None


def _topic(doc: Doc, action: _Action) -> Token | None:
    """A noun phrase said before the action, split off by a comma ("the dish soap, bring it here")."""
    for tok in doc[: action.verb.i]:
        if tok.pos_ in ("NOUN", "PROPN") and tok.dep_ in ("nsubj", "ROOT", "dep", "npadvmod"):
            return tok
    return None


def _span(doc: Doc, action: _Action) -> ObjectSpan:
    """From the object to the end of its clause, less a destination ("to the sink", "back in the
    cupboard") and the act after it ("a quick wipe")."""
    start, end = action.obj.i, len(doc)
    destination = False
    for tok in doc[action.head.i + 1 :]:
        destination = _is_destination(tok, action)
        if destination or _starts_clause(tok, action.verb) or _is_act(tok, action.verb):
            end = tok.i
            break
    said = any(c.text in DESTINATION_WORDS and c.i < action.obj.i for c in action.verb.children)
    if action.verb.lemma_ in PLACEMENT_VERBS and not (destination or said):  # not "put away the cup"
        end = _placed_at(doc, action, end)
    while end > start and (
        doc[end - 1].is_punct or doc[end - 1].pos_ == "CCONJ" or doc[end - 1].head.i >= end
    ):
        end -= 1  # "bring me the cup, and then go ...": the "then" belongs to the next clause
    respelled: dict[int, str] = {}
    if action.verb.lemma_ in REMOVAL_VERBS:  # "take the mug off the tray": the mug on the tray
        for tok in doc[action.head.i + 1 : end]:
            phrase = (tok.text, doc[tok.i + 1].text if tok.i + 1 < len(doc) else "")
            where = REMOVAL_SOURCES.get(phrase) or REMOVAL_SOURCES.get((tok.text,))
            if where is not None and tok.head in (action.verb, action.head):
                respelled[tok.i] = where
                if (tok.text, phrase[1]) in REMOVAL_SOURCES:
                    respelled[tok.i + 1] = ""
                break
    indices = tuple(i for i in range(start, end) if respelled.get(i) != "")
    return ObjectSpan(indices, {i: w for i, w in respelled.items() if w})


def _starts_clause(tok: Token, verb: Token) -> bool:
    """True at the start of another clause: "and (then) put it away", ", I need it", "then wash it"."""
    if tok.pos_ == "CCONJ" and tok.head.pos_ in ("VERB", "AUX"):
        return any(t.pos_ in ("VERB", "AUX") and t.dep_ == "conj" for t in tok.head.children if t.i > tok.i)
    if tok.is_punct:
        nxt = tok.doc[tok.i + 1] if tok.i + 1 < len(tok.doc) else None
        return nxt is not None and (nxt.pos_ in ("VERB", "AUX", "PRON", "SCONJ", "CCONJ", "ADV"))
    return tok.pos_ == "VERB" and _on_spine(tok) and tok is not verb


def _is_destination(tok: Token, action: _Action) -> bool:
    """Where the object goes: "to the sink", "into the drawer", "back", "away", "over here", and for a
    verb of placing the last place said of the verb ("put the mug next to the kettle in the sink")."""
    if tok.head != action.verb or tok.dep_ not in ("prep", "advmod", "prt", "dative", "npadvmod"):
        return False
    if _opens_relation(tok):
        return False  # "to the left of the kettle": a description of the object
    return tok.text in DESTINATION_WORDS


def _placed_at(doc: Doc, action: _Action, end: int) -> int:
    """For a verb of placing, where the last place said begins ("put the mug next to the kettle in the
    sink": "in the sink"); ``end`` when there is none."""
    for tok in reversed(doc[action.head.i + 1 : end]):
        if tok.pos_ == "ADP" and tok.head.pos_ != "ADP":
            before = doc[tok.i - 1]
            return before.i if before.i > action.head.i and _opens_relation(before) else tok.i
    return end


def _opens_relation(tok: Token) -> bool:
    words = [t.text for t in tok.doc[tok.i : tok.i + _MAX_RELATION]]
    return any(tuple(words[:n]) in RELATION_PHRASES for n in range(2, len(words) + 1))


def _is_act(tok: Token, verb: Token) -> bool:
    """ "give the side table a (quick) wipe": the act's noun phrase ends the object's."""
    if tok.pos_ != "DET":
        return False
    head = tok.head
    return head.head == verb and head.dep_ in _OBJECTS and head.lemma_ in ACT_NOUNS
