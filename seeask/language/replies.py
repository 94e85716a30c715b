"""Replies that do not answer the question asked: the person cannot see what the robot named, rejects a
grasp, or says what something is called.

* ``denies_seeing``: "I don't see that", "there is no purple bottle", "what purple bottle?", "I see no
  bottle", "there's nothing there": the object the robot named is not there (a false detection).
* ``rejection``: after a grasp, "no wait, the other one", "not that one", "wrong one", "that's the wrong
  one", "the other cup": the grasped object is not the one meant; what else the words say is returned.
* ``naming``: "that's a stapler", "this one is a stapler", "it's called a stapler", "the pencil is the
  long black one", "the long black one is the pencil", "yes, that's the pencil": a word for an object,
  and the description that picks the object out when the words give one (else it is the object under
  discussion). Whether the word is new to the robot is for the agent to judge, against its scene.

None of these raises: text that is none of them gives None or False.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from seeask.errors import InstructionError
from seeask.language.answer import CLARIFY, LEAD_FILLER, NO_AT_START, YES_AT_START, parse_answer
from seeask.language.expression import parse_expression
from seeask.language.lexicon import ROW_WORDS
from seeask.language.nouns import head, tokens
from seeask.language.wordnet import default_wordnet
from seeask.vocabulary import canonical_color

_LEAD = r"^(?:(?:no|nope|sorry|um+|uh+|hmm+|well|but|hm+|er+)\b[\s,.!]*)*"
_SEE = r"(?:see|spot|find|notice)"
DENIAL = re.compile(
    _LEAD
    + r"(?:"
    + rf"i (?:don'?t|do not|can'?t|cannot|can not|didn'?t) (?:really )?{_SEE}\b.*|"
    + rf"i {_SEE} no\b.*|i {_SEE} nothing\b.*|"
    + r"there(?:'s| is| are)? no\b.*|there(?:'s| is) nothing\b.*|"
    + r"there (?:isn'?t|aren'?t|is not|are not) (?:a|an|any|one)\b.*|"
    + r"no such (?:thing|object|\w+)\b.*|"
    + r"(?:it|that|this)(?:'s| is) not there|(?:it|that|this) (?:isn'?t|is not) there|nothing there|"
    + r"what (?:\w+ ){0,3}\w+\s*\?|which (?:\w+ ){0,3}\w+\s*\?"
    + r")$"
)
WRONG_ONE = re.compile(
    r"^(?:(?:that'?s|that is|it'?s|it is|this is|you (?:took|got|grabbed|picked)) )?"
    r"(?:the |a )?wrong (?:one|object|thing|item)\b[\s,.!;:-]*"
)
_NOUN = r"(?P<word>[a-z][a-z'-]*(?: [a-z][a-z'-]*){0,2})"
_DETERMINER = r"(?:a|an|the|my|your|some|our)"
# "that's a stapler", "this one is a stapler", "it's called a stapler", "we call it a stapler"
NAMED_POINTER = re.compile(
    rf"^(?:(?:that|this|it)(?: one| thing)?(?:'s| is|s)(?: called)?|we call (?:it|that|this)(?: one)?|"
    rf"(?:it|that|this)(?: one)? is called) {_DETERMINER}? ?{_NOUN}$"
)
# "the pencil is the long black one", "the pencil is that one", "the pencil is on the left"
WORD_FIRST = re.compile(rf"^{_DETERMINER} {_NOUN} (?:is|would be|'s) (?P<description>.+)$")
# "the long black one is the pencil", "the one on the left is a stapler"
WORD_LAST = re.compile(rf"^(?P<description>.+?) (?:is|would be) {_DETERMINER} {_NOUN}$")
# words that cannot be a noun being taught: "that's the red one", "it's the cup on the left"
_NOT_A_NOUN = frozenset({
    "one", "ones", "it", "that", "this", "thing", "same", "other", "wrong", "right", "left", "middle", "on",
    "in", "at", "of", "by", "near", "next", "to", "with", "behind", "front", "back", "and", "or", "which",
    "what", "where", "there", "here", "not", "no", "yes", "top", "bottom", "side", "corner",
}) | frozenset(ROW_WORDS)  # fmt: skip


@dataclass(frozen=True)
class Naming:
    """ "that's a stapler": ``word`` names an object; ``description`` picks it out ("the long black
    one"), None when it is the object under discussion; ``response`` a yes or no said before it."""

    word: str
    description: str | None = None
    response: str | None = None


def denies_seeing(text: str) -> bool:
    """True when the reply says the object the robot named is not there ("I don't see that")."""
    cleaned = _cleaned(text)
    if not cleaned or CLARIFY.match(cleaned) or CLARIFY.match(LEAD_FILLER.sub("", cleaned)):
        return False
    return bool(DENIAL.match(cleaned + ("?" if text.rstrip().endswith("?") else "")))


def rejection(text: str) -> str | None:
    """What a reply to a grasp says once it rejects the grasped object: "" for "not that one", "the
    other one" for "no wait, the other one"; None when the words do not reject it ("the banana")."""
    cleaned = _cleaned(text)
    wrong = WRONG_ONE.match(cleaned)
    if wrong:
        return _rest(cleaned[wrong.end() :])
    answer = parse_answer(text)
    if answer.response == "no":
        return answer.description or ""
    if answer.response is None and answer.description is not None:
        try:
            entity = parse_expression(answer.description, allow_anaphora=True)
        except InstructionError:
            return None
        if entity.other:  # "the other one", "the other cup": another than the one just grasped
            return answer.description
    return None


def naming(text: str) -> Naming | None:
    """The word a reply gives an object, as the module says; None when it gives none."""
    cleaned = _cleaned(text)
    response = None
    for word, pattern in (("yes", YES_AT_START), ("no", NO_AT_START)):
        m = pattern.match(cleaned)
        if m and cleaned[m.end() :]:
            response, cleaned = word, cleaned[m.end() :]
            break
    cleaned = LEAD_FILLER.sub("", cleaned)
    m = NAMED_POINTER.match(cleaned)
    if m and _is_noun(m.group("word")):
        return Naming(m.group("word"), None, response)
    for pattern in (WORD_FIRST, WORD_LAST):
        m = pattern.match(cleaned)
        if m and _is_noun(m.group("word")) and _describes(m.group("description")):
            description = m.group("description")
            pointing = re.fullmatch(r"(?:that|this|it)(?: one)?", description)
            return Naming(m.group("word"), None if pointing else description, response)
    return None


def word_forms(phrase: str) -> list[str]:
    """The forms a taught word is kept (the first) and looked up under: the phrase's words without
    determiners ("teddy bear"), then its head ("pencil" of "long pencil"), each as its dictionary form
    first ("pencil" of "pencils")."""
    forms = []
    for word in dict.fromkeys(w for w in (" ".join(tokens(phrase)), head(phrase)) if w):
        forms += [f.replace("_", " ") for f in default_wordnet().base_forms(word)]
        forms.append(word)
    return list(dict.fromkeys(forms))


def _is_noun(words: str) -> bool:
    parts = words.split()
    return not any(w in _NOT_A_NOUN or canonical_color(w) for w in parts)


def _describes(description: str) -> bool:
    """True when the words say which object ("the long black one", "that one", "on the left")."""
    if re.fullmatch(r"(?:that|this|it)(?: one)?", description):
        return True
    try:
        return not parse_expression(description, allow_anaphora=True).is_empty
    except InstructionError:
        return False


def _cleaned(text: str) -> str:
    raw = text if isinstance(text, str) else ""
    return " ".join(raw.lower().replace("’", "'").split()).strip(" .!?,;:-")


def _rest(words: str) -> str:
    return words.strip(" ,.;:!?-")
