"""Which words of a text name a kind of object on the table: the floor of one-shot grounding.

A request the parser cannot place ("go kitchen bring mug", "the mug parallel to the bowl") is not
refused while one of its words names a label on the table (the very noun, a plural, a synonym) or its
kin (``language.kin``): that word is the object, and the rest is said back as not understood. Words of
two readings ("table", "lighter") name an object where the table has such a thing.
"""

from __future__ import annotations

from collections.abc import Sequence

from seeask.language.entity import Entity, walk
from seeask.language.kin import is_kin
from seeask.language.lexicon import GENERIC_NOUNS, TWO_READINGS
from seeask.language.nouns import EXACT, default_matcher
from seeask.language.tokens import tokens_of


def names_kind(word: str, labels: Sequence[str], kin: bool = True) -> bool:
    """True when ``word`` names the kind of one of ``labels``, or when ``kin``, a kind the table shows
    under another name."""
    matcher = default_matcher()
    return any(
        matcher.lexical(word, label) >= EXACT or (kin and is_kin(word, label, matcher)) for label in labels
    )


def two_reading_nouns(labels: Sequence[str]) -> frozenset[str]:
    """Words of two readings that name an object here: "table" beside a table, "lighter" beside a
    lighter (read as those objects' names, not as the workspace or a comparative)."""
    label_words = {w for label in labels for w in label.split()}
    return frozenset(w for w in TWO_READINGS if w in label_words or names_kind(w, labels, kin=False))


def narrow(entity: Entity, phrase: str, labels: Sequence[str]) -> bool:
    """Keep, of a target phrase that names nothing here, its first word naming a kind here, the rest
    ignored; else the first such word of the reading said after the phrase ("go grab me that mug": the
    phrase stopped at "me"). False when no word does, or the word is the whole phrase (a kin of a label
    that nothing on the table looks like: "cherry" of an apple only perception's runner-up label)."""
    for reading in (entity, *entity.alternatives):
        if reading.phrase != phrase:
            continue
        words = phrase.split()
        named = _first_naming(words, labels) or _first_naming(
            [w for w in reading.words if w not in words], labels
        )
        if named is None or named == phrase:
            return False
        reading.phrase = named
        reading.ignored.append(" ".join(w for w in words if w != named))
        return True
    return False


def unread_look(entity: Entity, phrase: str, labels: Sequence[str]) -> bool:
    """ "the long black one", when nothing here looks like "long": a word of shape or size said of "one"
    that the scene cannot score gives no evidence (it is left out, kept in ``ignored`` to be said back),
    and the colour still does. True when ``entity`` was such a reading; not for a kin of a label ("the
    cherry one" beside a runner-up apple label names a kind, and nothing looks like it)."""
    if not entity.generic or entity.phrase != phrase or entity.anaphor or entity.other:
        return False
    if any(names_kind(w, labels) for w in phrase.split()):
        return False
    entity.phrase = None
    entity.ignored.append(phrase)
    return True


# prepositions that, after an object's noun in words no construction read, lead to another object:
# "the fork parallel to the knife", "the cup flush against the box"
_LEADS_ON = frozenset(["to", "with", "from", "at", "against", "across", "along", "toward", "towards", "by"])


def unread_relation(entity: Entity, labels: Sequence[str]) -> None:
    """A phrase of a noun naming a kind here, words no construction read and a preposition before
    another noun ("fork parallel to knife") is the first noun: the head is the first noun phrase, and
    the relation it could not read gives no evidence and is said back ("parallel to")."""
    for reading in (entity, *entity.alternatives):
        words = reading.phrase.split() if reading.phrase else []
        named = [k for k, w in enumerate(words) if w not in GENERIC_NOUNS and names_kind(w, labels)]
        lead = next((k for k in range(1, len(words)) if words[k] in _LEADS_ON), None)
        before = [k for k in named if lead is not None and k < lead]
        if not before or not any(k > lead for k in named):
            continue
        end = before[-1] + 1
        reading.phrase = " ".join(words[:end])
        reading.ignored.append(" ".join(words[end : lead + 1]))


def named_in(text: str, labels: Sequence[str], absent: Entity | None = None) -> Entity | None:
    """The object the first word of ``text`` naming a kind here names, the rest ignored; None when no
    word does, or the word is a landmark's of ``absent``, a reading whose target names nothing here
    ("the elephant next to the mug": the mug is where the elephant would be, not the object meant)."""
    words = [t.text for t in tokens_of(text)]
    named = _first_naming(words, labels)
    if absent is not None and named in {e.phrase for e in walk(absent)} - {absent.phrase}:
        return None
    if named is None:
        return None
    return Entity(phrase=named, ignored=[" ".join(w for w in words if w != named)])


def _first_naming(words: list[str], labels: Sequence[str]) -> str | None:
    return next((w for w in words if w not in GENERIC_NOUNS and names_kind(w, labels)), None)
