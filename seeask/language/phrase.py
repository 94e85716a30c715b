"""The self-referential part: the words that name the object ("the cup", "something to drink from"),
generic nouns ("the thing"), anaphora ("it", "that one"), "the other one", and the filler around them.

Content words no other construction read are kept in order (``Entity.words``) and, once every token is
read, become the phrase the scorer matches (``finish_phrase``).
"""

from __future__ import annotations

from seeask.language.entity import Entity
from seeask.language.lexicon import (
    FILLER_WORDS,
    GENERIC_NOUNS,
    HEDGE_PHRASES,
    OTHER_WORDS,
    PLACE_NOUNS,
    POSSESSIVES,
    VIEWER_WORDS,
)
from seeask.language.scanner import Rule, Scanner
from seeask.vocabulary import canonical_color

_NOT_NOUNS_AFTER_ARTICLE = frozenset(
    [
        "it",
        "that",
        "this",
        "is",
        "are",
        "was",
        "of",
        "to",
        "on",
        "in",
        "at",
        "from",
        "by",
        "near",
        "with",
        "and",
    ]
)
# words after a workspace word that leave it the head ("the table one", "the counter to the left")
_NOT_HEADS = (
    GENERIC_NOUNS | VIEWER_WORDS | {"of", "to", "from", "with", "for", "up", "off", "and", "in", "on"}
)
_ADVERB_FILLER = frozenset(["please", "just", "very", "really", "also", "too", "then", "either"])


def _filler(s: Scanner) -> bool:
    if s.word() in FILLER_WORDS:
        s.i += 1
        return True
    for length in (3, 2):
        if s.phrase(0, length) in HEDGE_PHRASES:
            s.i += length
            return True
    return False


def _anaphor_or_other(s: Scanner) -> bool:
    w0 = s.word()
    if w0 in OTHER_WORDS:
        s.current.other = True
        s.i += 1
        return True
    if w0 == "it" or (w0 in ("that", "this", "same") and s.word(1) in ("one", "")):
        if s.word(1) in ("is", "'s", "was") and s.current is s.root and w0 == "it":
            s.i += 2  # "it's the red one": the subject of the answer, not a landmark
            return True
        if s.take_negation():  # "not that one": any object but the one under discussion
            s.current.other = True
        else:
            s.current.anaphor = True
        s.i += 2 if s.word(1) == "one" else 1
        return True
    return False


def _noun(s: Scanner) -> bool:
    tok = s.tokens[s.i]
    if tok.text in POSSESSIVES and s.word(1) not in PLACE_NOUNS:
        s.i += 1  # "my mobile": the mobile
        return True
    if tok.text in VIEWER_WORDS or tok.text in s.workspace:
        s.current.words.append(tok.text)
        s.i += 1
        return True
    if tok.text in GENERIC_NOUNS:
        s.current.generic = True
        s.current.words.append(tok.text)
        s.i += 1
        return True
    prev = s.tokens[s.i - 1] if s.i > 0 else None
    after_modifier = prev is not None and (
        prev.text in ("the", "a", "an") or prev.pos == "ADJ" or canonical_color(prev.text) is not None
    )
    after_article = (
        after_modifier
        and tok.pos in ("AUX", "VERB", "ADP", "PRON")
        and tok.text not in _NOT_NOUNS_AFTER_ARTICLE
    )
    if (
        after_article
        or tok.pos in ("NOUN", "PROPN", "ADJ", "VERB", "X", "NUM", "ADV")
        or (tok.pos in ("ADP", "PART") and s.current.words)
    ):
        if tok.pos == "ADV" and tok.text in _ADVERB_FILLER:
            s.i += 1
            return True
        s.current.words.append(tok.lemma if tok.pos == "NOUN" else tok.text)
        s.i += 1
        return True
    return False


def finish_phrase(entity: Entity, workspace: frozenset[str]) -> None:
    """Turn the leftover content words into the self-referential phrase (or None when only generic).

    "something to drink from" keeps its clause; "the cup of" loses the dangling preposition; "the cup
    you can see through" is the cup, a clause about the viewer following its noun. A word of the
    workspace names no object ("the table" where no table is among the objects), unless it is said of
    the noun after it ("the desk lamp", "the photo frame").
    """
    words = list(entity.words)
    viewer = next((k for k, w in enumerate(words) if w in VIEWER_WORDS), None)
    if viewer and any(w not in GENERIC_NOUNS for w in words[:viewer]):
        words = words[:viewer]
    modifies = [k + 1 < len(words) and words[k + 1] not in _NOT_HEADS | workspace for k in range(len(words))]
    if any(w in VIEWER_WORDS for w in words) or any(
        w in workspace and not modifies[k] for k, w in enumerate(words)
    ):
        entity.phrase = None
        return
    content = [w for w in words if w not in GENERIC_NOUNS]
    if not content:
        entity.phrase = None
        return
    has_clause = any(w in ("to", "for", "from", "with") for w in words)
    if not has_clause:
        while words and words[-1] in ("of", "to", "from", "with", "for", "up", "off", "and"):
            words.pop()
        words = [w for w in words if w not in GENERIC_NOUNS]
    entity.phrase = " ".join(words) or None


RULES = (Rule(10, _filler), Rule(140, _anaphor_or_other), Rule(150, _noun))
