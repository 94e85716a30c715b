"""How well a person's noun names an object's label: embeddings, WordNet and spelling, combined by max.

Sentence embeddings (MiniLM) know relatedness but blur kinds: wrench/screwdriver 0.64 but book/notebook
0.42, and a typo ("botle"/bottle 0.30) breaks them. Lexical evidence fixes each of those, and is put on
the same cosine scale so the scorer's one calibration applies:

* EXACT (1.0): the same noun after plurals are folded ("the mugs"), a WordNet synonym ("remote" and
  "remote control"), or the head of a compound ("coffee mug" is a mug; its modifier is judged apart);
* KIND_OF (0.8): one is a kind of the other within two WordNet steps (a tumbler is a glass, a notebook a
  book), or the query is what a known household container holds ("soda" -> "soda can" -> can);
* TYPO (0.8): a word WordNet does not know, one or two edits from a name's word ("scisors", "bananna");
* SIBLING (0.62): both are kinds of one thing (a bin and a basket are containers): a plausible stand-in,
  grounded with low confidence so the robot confirms instead of refusing.

The numbers that chose this combination are in docs/text-matching.md (scripts/text_matching_bench.py).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from functools import lru_cache

import numpy as np
from rapidfuzz.distance import OSA

from seeask.language.embeddings import TextEmbedder, default_embedder
from seeask.language.wordnet import WordNet, default_wordnet
from seeask.vocabulary import HOUSEHOLD_OBJECTS

EXACT = 1.0
KIND_OF = 0.8
TYPO = 0.8
SIBLING = 0.62
KIND_DEPTH = 2  # hypernym steps within which one noun still names a kind of the other

# Words that start a post-modifier: the head of "a mug with a chipped handle" is "mug".
_POST_MODIFIERS = frozenset(
    [
        "with",
        "of",
        "on",
        "in",
        "for",
        "from",
        "that",
        "which",
        "near",
        "beside",
        "by",
        "under",
        "behind",
        "next",
        "and",
        "or",
        "without",
    ]
)
_DETERMINERS = frozenset(
    ["a", "an", "the", "some", "this", "that", "these", "those", "one", "any", "my", "your", "its", "their"]
)
_TOKEN = re.compile(r"[a-z0-9']+")

# Containers named by what they hold: "soda can" -> {"soda": ("can",)}, from the household names.
CONTENTS: dict[str, tuple[str, ...]] = {}
for _name in HOUSEHOLD_OBJECTS:
    _words = _name.split()
    if len(_words) == 2:
        CONTENTS[_words[0]] = (*CONTENTS.get(_words[0], ()), _words[1])


def tokens(text: str) -> list[str]:
    """Lower-case words of a phrase without determiners or what follows a post-modifier."""
    words = _TOKEN.findall(text.lower().replace("-", " "))
    for i, w in enumerate(words):
        if w in _POST_MODIFIERS and i > 0:
            words = words[:i]
            break
    return [w for w in words if w not in _DETERMINERS]


class NounMatcher:
    """Similarity in [0, 1] between queries and object names, on MiniLM's cosine scale."""

    def __init__(self, embedder: TextEmbedder | None = None, wordnet: WordNet | None = None):
        self.embedder = embedder or default_embedder()
        self.wordnet = wordnet or default_wordnet()

    def similarity(self, queries: Sequence[str], names: Sequence[str]) -> np.ndarray:
        """(Q, K) max of the embedding cosine and the lexical evidence."""
        cos = self.embedder.similarity(list(queries), list(names))
        lexical = np.array([[self.lexical(q, n) for n in names] for q in queries]).reshape(cos.shape)
        return np.maximum(cos, lexical)

    @lru_cache(maxsize=65536)  # noqa: B019 - matchers live as long as the process (see default_matcher)
    def lexical(self, query: str, name: str) -> float:
        """The strongest lexical relation between the query's noun and the name's (0 when none)."""
        q, n = tokens(query), tokens(name)
        if not q or not n:
            return 0.0
        if q == n:
            return EXACT
        best = 0.0
        for q_form in _forms(q):
            for n_form in _forms(n):
                best = max(best, self._relation(q_form, n_form))
                if best == EXACT:
                    return best
        return best

    def _relation(self, query: str, name: str) -> float:
        wn = self.wordnet
        q_lemmas, n_lemmas = set(wn.base_forms(query)), set(wn.base_forms(name))
        if query == name or q_lemmas & n_lemmas:
            return EXACT
        q_senses, n_senses = wn.synsets(query), wn.synsets(name)
        if {s.offset for s in q_senses} & {s.offset for s in n_senses}:
            return EXACT
        best = 0.0
        if any(name in CONTENTS.get(form, ()) for form in (query, *q_lemmas)):
            best = KIND_OF
        q_up = [wn.ancestors(s, KIND_DEPTH) for s in q_senses]
        n_up = [wn.ancestors(s, KIND_DEPTH) for s in n_senses]
        for qs, qa in zip(q_senses, q_up, strict=True):
            for ns, na in zip(n_senses, n_up, strict=True):
                if qs.offset in na or ns.offset in qa:
                    return KIND_OF
                if set(qs.hypernyms) & set(ns.hypernyms):
                    best = max(best, SIBLING)
        if not q_lemmas and " " not in query:
            best = max(best, self._typo(query, name))
        return best

    @staticmethod
    def _typo(word: str, name: str) -> float:
        """TYPO when an unknown word is a slip of the name's spelling (3+ letters must agree)."""
        allowed = 0 if len(word) < 4 else 1 if len(word) < 8 else 2
        spellings = {name, name.removesuffix("s")}  # the parser may have singularised "scisors" to "scisor"
        distance = min(OSA.distance(word, s, score_cutoff=allowed + 1) for s in spellings)
        return TYPO if distance <= allowed and min(len(word), len(name)) >= 4 else 0.0

    def words(self, text: str) -> frozenset[str]:
        """Base forms of every word of ``text``: what an object's names say about it ("water", "clear")."""
        out = set()
        for w in _TOKEN.findall(text.lower().replace("-", " ")):
            out.add(w)
            out.update(self.wordnet.base_forms(w))
        return frozenset(out)


def _forms(words: list[str]) -> list[str]:
    """The phrase as one noun ("teddy bear") and its head alone ("bear"), most specific first."""
    whole = " ".join(words)
    return [whole, words[-1]] if len(words) > 1 else [whole]


def modifiers(query: str) -> list[str]:
    """The words before the head noun ("water" of "water bottle", "clear" of "the clear bottle")."""
    return tokens(query)[:-1]


@lru_cache(maxsize=1)
def default_matcher() -> NounMatcher:
    """The process-wide matcher, sharing the default embedder and WordNet."""
    return NounMatcher()
