"""Slips of the keyboard: when a written word is a misspelling of a word SeeAsk knows.

Object names (``nouns``: "scisors" is scissors, "cuo" a cup) take any slip: at most one edit away (two
from eight letters on; optimal string alignment, so a swap of two neighbouring letters is one edit), both
having at least three letters. The closed word classes of the parser (``expression``: "gren" is green,
"rigth" right) take only a dropped letter or a swap, so that a changed letter in a name ("eray" for
tray) is not read as a colour.

A word that is itself English is a slip only as a swap of neighbouring letters ("cpu" for cup, "bleu"
for blue): substituting a letter turns "tray" into "gray" and "tight" into "right", which people mean as
written. Whether a word is English comes from the spaCy pipeline's own word lists (the lemmatizer's
noun, verb, adjective and adverb index and exceptions, and its stop words), so "gren" and "rigth" are
unknown while "tight" and "greet" are words.
"""

from __future__ import annotations

from functools import lru_cache

from rapidfuzz.distance import OSA

from seeask.language.nlp import load_nlp
from seeask.language.wordnet import default_wordnet

MIN_LETTERS = 3  # "cuo" is a cup; two letters ("cp") are too few to tell a slip from another word


def edits_allowed(word: str) -> int:
    """How many edits a word of this length may carry and still be recognised."""
    return 0 if len(word) < MIN_LETTERS else 1 if len(word) < 8 else 2


def is_slip(word: str, spelling: str) -> bool:
    """True when ``word`` (not English) is within its allowed edits of ``spelling``, which differs."""
    if word == spelling or len(spelling) < MIN_LETTERS:
        return False
    allowed = edits_allowed(word)
    return OSA.distance(word, spelling, score_cutoff=allowed + 1) <= allowed


def is_swap(word: str, spelling: str) -> bool:
    """True when ``word`` is ``spelling`` with two neighbouring letters swapped ("cpu", "bleu")."""
    if len(word) != len(spelling) or len(word) < MIN_LETTERS or word == spelling:
        return False
    diff = [i for i, (a, b) in enumerate(zip(word, spelling, strict=True)) if a != b]
    if len(diff) != 2 or diff[1] != diff[0] + 1:
        return False
    i, j = diff
    return word[i] == spelling[j] and word[j] == spelling[i]


def is_dropped_or_swapped(word: str, spelling: str) -> bool:
    """True when ``word`` is ``spelling`` with one letter left out ("gren") or two neighbours swapped."""
    if len(word) == len(spelling) - 1:
        return any(spelling[:i] + spelling[i + 1 :] == word for i in range(len(spelling)))
    return is_swap(word, spelling)


CHANGED_MIN_LETTERS = (
    5  # "grean", "greem": a changed letter; in shorter words it makes slips of names ("rey")
)


def is_changed_colour(word: str, colour: str) -> bool:
    """True when ``word`` is the colour word ``colour`` (of 5 letters or more) with one letter changed."""
    return (
        len(word) == len(colour) >= CHANGED_MIN_LETTERS
        and sum(a != b for a, b in zip(word, colour, strict=True)) == 1
    )


@lru_cache(maxsize=65536)
def is_english(word: str) -> bool:
    """True when ``word`` is an English word: a stop word, or a noun, verb, adjective or adverb (or an
    inflection of one) in the spaCy lemmatizer's tables; WordNet's nouns where the pipeline has none."""
    nlp = load_nlp()
    if word in nlp.Defaults.stop_words:
        return True
    tables = _lemma_tables()
    if tables is None:
        return default_wordnet().knows(word)
    index, exceptions, rules = tables
    for pos in index:
        if word in index[pos] or word in exceptions.get(pos, {}):
            return True
        for ending, replacement in rules.get(pos, []):
            if word.endswith(ending) and word[: len(word) - len(ending)] + replacement in index[pos]:
                return True
    return False


@lru_cache(maxsize=1)
def _lemma_tables() -> tuple | None:
    """The rule lemmatizer's word index, exceptions and suffix rules; None for a pipeline without them."""
    try:
        lookups = load_nlp().get_pipe("lemmatizer").lookups
        return tuple(lookups.get_table(t) for t in ("lemma_index", "lemma_exc", "lemma_rules"))
    except (KeyError, AttributeError):
        return None
