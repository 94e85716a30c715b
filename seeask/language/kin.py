"""Kin: a kind the table shows under another name ("the bear", and a toy: a teddy bear is a toy).

A noun that names no label on the table but has kin there is neither refused nor silently grounded on
the kin: the robot asks, "I don't see a bear. Do you mean the toy?". Kin is one of

* a WordNet hypernym of a multiword hyponym whose head is the noun: a "teddy bear" is a toy, so a toy is
  kin of "bear" (WordNet has no table-top sense of "bear" itself);
* a sibling container: both nouns name containers within ``CONTAINER_DEPTH`` steps that hold the same
  things (a bottle and a can: WordNet has beer and soda bottles and cans);
* a near synonym or stand-in, as ``NounMatcher.kin`` already reads them: a curated pair, or a WordNet
  sibling that MiniLM also puts close (a glass and a cup).

A noun "names a kind on the table" when some label is the same kind for the scorer (``SAME_KIND``, the
simulated scorer's cosine on the matcher's scale: a mug and a cup), so common synonyms never ask.
"""

from __future__ import annotations

from collections.abc import Sequence

from seeask.language.nouns import SIBLING, NounMatcher, tokens
from seeask.language.wordnet import Synset

SAME_KIND = 0.6  # the scorer's same-kind similarity (seeask.perception.simulated.SAME_KIND)
CONTAINER_DEPTH = 2  # WordNet steps from a noun up to "container" that still make it one (bottle, vessel)
SHARED_CONTENTS = 2  # kinds of thing two containers must both hold (beer and soda: a bottle and a can)
HYPONYM_DEPTH = 2  # steps down from a label to the compounds it files (toy, plaything -> teddy bear)


def names_kind(noun: str, labels: Sequence[str], matcher: NounMatcher) -> bool:
    """True when some label is the noun's kind for the scorer ("notepad" and a notebook, "cpu" and a
    cup); never a label WordNet files beside the noun as another kind of one thing, however close MiniLM
    puts them (a laptop and a notebook, both portable computers: kin, asked about)."""
    if not labels:
        return False
    close = matcher.similarity([noun], list(labels))[0] >= SAME_KIND
    return any(c and matcher.lexical(noun, label) != SIBLING for c, label in zip(close, labels, strict=True))


def kin_labels(noun: str, labels: Sequence[str], matcher: NounMatcher) -> list[str]:
    """The labels that are kin of a noun that names none of them, best first; [] when it names one or
    has no kin among them."""
    unique = list(dict.fromkeys(labels))
    if not unique or names_kind(noun, unique, matcher):
        return []
    found = [label for label in unique if is_kin(noun, label, matcher)]
    if not found:
        return []
    closeness = matcher.similarity([noun], found)[0]
    return [label for _, label in sorted(zip(-closeness, found, strict=True))]


def is_kin(noun: str, label: str, matcher: NounMatcher) -> bool:
    """True when ``label`` is kin of ``noun`` by one of the three rules of this module."""
    return (
        matcher.kin(noun, label)
        or _files_compound_of(noun, label, matcher)
        or _sibling_containers(noun, label, matcher)
    )


def _files_compound_of(noun: str, label: str, matcher: NounMatcher) -> bool:
    """True when a kind of ``label`` is a multiword name whose head is the noun (teddy bear: a toy)."""
    words = tokens(noun)
    if not words:
        return False
    wn = matcher.wordnet
    heads = {words[-1], *wn.base_forms(words[-1])}
    frontier = list(wn.synsets(label))
    for _ in range(HYPONYM_DEPTH):
        frontier = [wn.synset(h) for s in frontier for h in s.hyponyms]
        for synset in frontier:
            if any("_" in lemma and lemma.rsplit("_", 1)[1] in heads for lemma in synset.lemmas):
                return True
    return False


def _sibling_containers(noun: str, label: str, matcher: NounMatcher) -> bool:
    """True when both nouns name containers near the top of WordNet's containers (every kind each is a
    kind of is a container: a can, a bottle, a jar; not a spoon, also cutlery, nor a bowl, also
    crockery) that hold the same things, more than one of them ("beer bottle" and "beer can", "soda bottle"
    and "soda can"; a ladle and a bowl share only soup)."""
    words = " ".join(tokens(noun))
    return bool(words) and (
        _is_container(matcher.wordnet.synsets(words), matcher)
        and _is_container(matcher.wordnet.synsets(label), matcher)
        and len(matcher.contents(words) & matcher.contents(label)) >= SHARED_CONTENTS
    )


def _is_container(senses: Sequence[Synset], matcher: NounMatcher) -> bool:
    wn = matcher.wordnet
    container = {s.offset for s in wn.synsets("container")}
    return any(
        s.hypernyms
        and all(container & set(wn.ancestors(wn.synset(h), CONTAINER_DEPTH - 1)) for h in s.hypernyms)
        for s in senses
    )
