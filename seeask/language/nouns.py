"""How well a person's noun names an object's label: embeddings, WordNet and spelling, combined by max.

Sentence embeddings (MiniLM) know relatedness but blur kinds: wrench/screwdriver 0.64 but book/notebook
0.42, and a typo ("botle"/bottle 0.30) breaks them. Lexical evidence fixes each of those, and is put on
the same cosine scale so the scorer's one calibration applies:

* EXACT (1.0): the same noun after plurals are folded ("the mugs"), a WordNet synonym ("remote" and
  "remote control"), or the head of a compound ("coffee mug" is a mug; its modifier is judged apart);
* KIND_OF (0.8): one is a kind of the other within three WordNet steps (a tumbler is a glass, a notebook a
  book), or the query is what a known household container holds ("soda" -> "soda can" -> can);
* TYPO (0.8): a word WordNet does not know, one or two edits from a name's word ("scisors", "bananna",
  "cuo"), or a word it knows with two neighbouring letters of a name's swapped ("cpu");
* SIBLING (0.5): both are kinds of one thing (a pineapple and a banana are fruit): not the same kind, and
  too weak to stand in for a household object named outright, but a lead for a noun the household list
  lacks;
* NEAR_SYNONYM (0.8): the curated pairs of vocabulary.NOUN_SYNONYMS that WordNet lacks ("bin"/basket);
* STAND_IN (0.55): the curated pairs of vocabulary.NOUN_STAND_INS, kinds people take for one another on
  a table that WordNet puts further apart than siblings ("tumbler"/cup, "bin"/bowl; WordNet's three-step
  cousins would also make a wallet a can, both being containers).

A stand-in, or a sibling that MiniLM also puts close, is ``kin``: a named thing that is absent ("the
glass" on a table of cups, "the bin" beside a bowl) is then not refused but grounded on its kin, with the
confidence kept low.

The numbers that chose this combination are in docs/text-matching.md (scripts/text_matching_bench.py).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from seeask.language.embeddings import TextEmbedder, default_embedder
from seeask.language.spelling import is_slip, is_swap
from seeask.language.wordnet import Synset, WordNet, default_wordnet
from seeask.vocabulary import HOUSEHOLD_OBJECTS, NOUN_STAND_INS, NOUN_SYNONYMS, appearance

EXACT = 1.0
KIND_OF = 0.8
TYPO = 0.8
NEAR_SYNONYM = 0.8
SIBLING = 0.5
STAND_IN = 0.55  # above a sibling: a person judged these pairs, WordNet only files siblings together
NATURAL_LEXNAMES = frozenset([13, 20])  # WordNet's lexicographer files noun.food and noun.plant
KIN_COSINE = 0.45  # MiniLM cosine at which a WordNet sibling is also close enough to stand in
KNOWN_APART = 0.82  # scale of the cosine of two nouns WordNet knows as different kinds
CONTENT_LEXNAMES = frozenset([13, 27])  # WordNet's noun.food and noun.substance: what a container holds
MIN_PART = 3  # letters of the shorter noun a closed compound is read as ("nightstand": night stand)
KIND_DEPTH = (
    3  # WordNet steps within which a noun still names a kind of another: orange, citrus, edible fruit, fruit
)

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
_FUNCTION_WORDS = _POST_MODIFIERS | _DETERMINERS | {"to", "at", "is", "it", "thing", "stuff"}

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

    def __init__(
        self,
        embedder: TextEmbedder | None = None,
        wordnet: WordNet | None = None,
        synonyms: dict[str, tuple[str, ...]] = NOUN_SYNONYMS,
    ):
        self.embedder = embedder or default_embedder()
        self.wordnet = wordnet or default_wordnet()
        self.synonyms = synonyms

    def similarity(self, queries: Sequence[str], names: Sequence[str]) -> np.ndarray:
        """(Q, K) max of the embedding cosine and the lexical evidence.

        Where WordNet knows both nouns and finds them different kinds, the cosine is scaled by
        KNOWN_APART: MiniLM's wrench/screwdriver 0.64 is relatedness, not a name for the same thing; the
        order among related kinds (cup before bottle for "mug") is kept.
        """
        names = tuple(names)
        if not queries:
            return np.zeros((0, len(names)))
        return np.stack([self._row(q, names) for q in queries])

    @lru_cache(maxsize=8192)  # noqa: B019 - matchers live as long as the process (see default_matcher)
    def _row(self, query: str, names: tuple[str, ...]) -> np.ndarray:
        """One query against the names, kept: grounding asks the same few nouns of the same label lists
        (a scene's, the household names) thousands of times while the robot checks its own wordings."""
        cos = self.embedder.similarity([query], list(names))[0]
        lexical = np.array([self.lexical(query, n) for n in names], dtype=float)
        apart = np.array([self._both_known(query, n) for n in names], dtype=bool)
        row = np.maximum(np.where(apart, cos * KNOWN_APART, cos), lexical)
        row.flags.writeable = False
        return row

    @lru_cache(maxsize=65536)  # noqa: B019 - matchers live as long as the process (see default_matcher)
    def _both_known(self, query: str, name: str) -> bool:
        q, n = (self._head_of_compound(tokens(t)) for t in (query, name))
        return bool(q and n and self.wordnet.synsets(" ".join(q)) and self.wordnet.synsets(" ".join(n)))

    def _head_of_compound(self, words: list[str]) -> list[str]:
        """The words, or of a closed compound WordNet lacks its head noun ("stand" of "nightstand")."""
        opened = self._open_compound(words)
        return opened[-1:] if opened != words else words

    @lru_cache(maxsize=65536)  # noqa: B019 - matchers live as long as the process (see default_matcher)
    def lexical(self, query: str, name: str, spelling: bool = True) -> float:
        """The strongest lexical relation between the query's noun and the name's (0 when none).

        A relation through the head of a compound counts fully when the head is the other noun or a kind
        of it ("coffee mug" is a mug, a vessel), but only as SIBLING when the other noun is a kind of
        the head ("tennis ball" and "baseball" are both balls). ``spelling=False`` leaves typos out, to
        measure WordNet alone. A closed compound WordNet lacks is read as its two nouns only where the
        word as said relates to nothing ("remtoe" is a slip of "remote" before it is a toe).
        """
        q, n = tokens(query), tokens(name)
        best = self._lexical_words(q, n, spelling)
        opened = self._open_compound(q), self._open_compound(n)
        if best == 0.0 and opened != (q, n):
            best = self._lexical_words(*opened, spelling)
        return best

    def _lexical_words(self, q: list[str], n: list[str], spelling: bool) -> float:
        if not q or not n:
            return 0.0
        if "".join(q) == "".join(n):
            return EXACT  # also "tea cup" / "teacup"
        # a modifier that is no noun says what the thing is like, not what kind ("the wooden block" is a
        # block); the scorer weighs such words apart
        q = [w for w in q[:-1] if self.wordnet.knows(w)] + q[-1:]
        best = 0.0
        for q_form, q_head in _forms(q):
            for n_form, n_head in _forms(n):
                score, direction = self._relation(q_form, n_form, spelling)
                through_head = q_head or n_head
                if q_head and n_head and score == EXACT:
                    score = SIBLING  # "water bottle" / "wine bottle": two kinds of bottle
                elif (q_head and direction == "general") or (n_head and direction == "specific"):
                    score = SIBLING
                elif through_head and direction in ("sibling", "stand-in"):
                    score = 0.0
                best = max(best, score)
                if best == EXACT:
                    return best
        return best

    def _relation(self, query: str, name: str, spelling: bool) -> tuple[float, str | None]:
        """(score, direction): direction "general" when the name is a kind of the query, "specific"
        when the query is a kind of the name, else "exact", "sibling", "content", "typo" or None."""
        wn = self.wordnet
        q_lemmas, n_lemmas = set(wn.base_forms(query)), set(wn.base_forms(name))
        if query == name or q_lemmas & n_lemmas:
            return EXACT, "exact"
        q_senses, n_senses = wn.synsets(query), wn.synsets(name)
        if {s.offset for s in q_senses} & {s.offset for s in n_senses}:
            return EXACT, "exact"
        if _key(query) in _lemmas_of(n_senses) or _key(name) in _lemmas_of(q_senses):
            return EXACT, "exact"  # "tin": a rarer sense of it is the commonest of "can" (can, tin, tin can)
        if self._holds(query, q_lemmas, name):
            return KIND_OF, "content"
        if any(name in self.synonyms.get(form, ()) for form in (query, *q_lemmas)):
            return NEAR_SYNONYM, "exact"
        sibling = False
        leading = {s.lexname: s.offset for s in reversed(q_senses)}  # each file's commonest sense
        for qs in q_senses:
            if any("_" in lemma and lemma.rsplit("_", 1)[1] in n_lemmas for lemma in qs.lemmas):
                return KIND_OF, "specific"  # a felt-tip pen is also called a "magic marker": a marker
            q_up = wn.ancestors(qs, KIND_DEPTH)
            for ns in n_senses:
                if qs.offset in wn.ancestors(ns, KIND_DEPTH):
                    return KIND_OF, "general"
                if ns.offset in q_up:
                    return KIND_OF, "specific"
                # a rarer sense of the same file makes false siblings (the third "light", a lighter:
                # not a remote's sibling); the commonest one is what a person means (a light, a lamp's)
                sibling = sibling or (
                    leading[qs.lexname] == qs.offset and bool(set(qs.hypernyms) & set(ns.hypernyms))
                )
        if sibling:
            return SIBLING, "sibling"
        if any(name in NOUN_STAND_INS.get(form, ()) for form in (query, *q_lemmas)):
            return STAND_IN, "stand-in"
        if spelling and " " not in query and self._typo(query, name, known=bool(q_senses)):
            return TYPO, "typo"
        return 0.0, None

    def _open_compound(self, words: list[str]) -> list[str]:
        """A closed compound WordNet lacks, read as its two nouns ("nightstand": a night stand, a kind
        of stand, which WordNet files as a small table); other words as they are."""
        wn = self.wordnet
        if len(words) != 1 or wn.knows(words[0]):
            return words
        word = words[0]
        for cut in range(MIN_PART, len(word) - MIN_PART + 1):
            if wn.knows(word[:cut]) and wn.knows(word[cut:]):
                return [word[:cut], word[cut:]]
        return words

    @lru_cache(maxsize=4096)  # noqa: B019 - matchers live as long as the process (see default_matcher)
    def contents(self, noun: str) -> frozenset[str]:
        """What WordNet's compounds of a container say it holds: {"beer", "soda", ...} for "can"."""
        wn = self.wordnet
        held = (compound.rsplit("_", 1)[0] for compound in wn.compounds(noun))
        return frozenset(
            stuff for stuff in held if any(s.lexname in CONTENT_LEXNAMES for s in wn.synsets(stuff))
        )

    def names_a_thing(self, query: str) -> bool:
        """True when the query, determiners aside, is a noun WordNet knows as a table-top thing ("guitar",
        "lawn mower", "shelf"): something that is either on the table or not, never a vague description
        ("something to drink from") to be matched by relatedness."""
        words = tokens(query)
        if not words or not all(self.wordnet.knows(w) for w in words):
            return False  # "something to drink", "the towel thingy": a description
        return bool(self.wordnet.synsets(" ".join(words)) or self.wordnet.synsets(words[-1]))

    def kin(self, query: str, name: str) -> bool:
        """True when ``name`` can stand in for the query's noun: the same kind, a kind of it, a curated
        synonym or stand-in ("the bin" and a bowl), a typo, or a WordNet sibling that MiniLM also puts
        close ("the glass" and a cup, 0.50; not a saw and a hammer, 0.40, both hand tools)."""
        lexical = self.lexical(query, name)
        if lexical == SIBLING:
            if self._natural_siblings(query, name):
                return False  # "the pear" on a table of apples: foods are named by kind, not by use
            return float(self.embedder.similarity([query], [name])[0, 0]) >= KIN_COSINE
        return lexical >= STAND_IN

    def _natural_siblings(self, query: str, name: str) -> bool:
        """True when the nouns are siblings only as foods or plants (WordNet's noun.food, noun.plant):
        a pear and an apple are both edible fruit, but one is no stand-in for the other, as a glass is
        for a cup."""
        wn = self.wordnet
        pairs = [
            (q, n) for q in wn.synsets(query) for n in wn.synsets(name) if set(q.hypernyms) & set(n.hypernyms)
        ]
        return bool(pairs) and all(
            q.lexname in NATURAL_LEXNAMES and n.lexname in NATURAL_LEXNAMES for q, n in pairs
        )

    def _holds(self, query: str, q_lemmas: set[str], name: str) -> bool:
        """True when ``name`` is a container of the query's stuff: "soda" -> can (a household "soda
        can"), and so "coke", a curated synonym of soda."""
        stuff = {query, *q_lemmas}
        stuff.update(w for form in list(stuff) for w in self.synonyms.get(form, ()))
        if any(name in CONTENTS.get(k, ()) for k in stuff):
            return True
        return bool(stuff & self.contents(name))  # "the beer": WordNet has beer cans

    @staticmethod
    def _typo(word: str, name: str, known: bool) -> bool:
        """True when ``word`` is a slip of a name's spelling ("bok", "lemmon", "cuo"); a word with a
        table-top sense of its own only as a swap of neighbouring letters ("cpu" for cup), see
        seeask.language.spelling."""
        spellings = {name, name.removesuffix("s")}  # the parser may have singularised "scisors" to "scisor"
        slip = is_swap if known else is_slip
        return any(slip(word, s) for s in spellings)

    def words(self, text: str) -> frozenset[str]:
        """Base forms of every word of ``text``, and the appearances its word pairs name: what an
        object's names say about it ("water", "honey", "clear")."""
        tokens_ = _TOKEN.findall(text.lower().replace("-", " "))
        out = set()
        for i, w in enumerate(tokens_):
            out.add(w)
            out.update(self.wordnet.base_forms(w))
            for phrase in (w, " ".join(tokens_[i : i + 2])):
                look = appearance(phrase)
                if look:
                    out.add(look)
        return frozenset(out)


def _key(word: str) -> str:
    return "_".join(word.split())


def _lemmas_of(senses: tuple[Synset, ...]) -> set[str]:
    return {lemma for sense in senses for lemma in sense.lemmas}


def _forms(words: list[str]) -> list[tuple[str, bool]]:
    """(form, is-the-head-alone): the phrase as one noun ("teddy bear"), then its head ("bear")."""
    whole = " ".join(words)
    return [(whole, False), (words[-1], True)] if len(words) > 1 else [(whole, False)]


def head(query: str) -> str | None:
    """The head noun of a phrase ("mug" of "the mug with the lid"), None when it has no word."""
    words = tokens(query)
    return words[-1] if words else None


def modifiers(query: str) -> list[str]:
    """The content words beside the head noun, appearance pairs joined: "water" of "the water bottle",
    "lid" of "the mug with the lid", "see through" of "the see-through bottle"."""
    words = [w for w in _TOKEN.findall(query.lower().replace("-", " ")) if w not in _FUNCTION_WORDS]
    h = head(query)
    if h in words:
        words.remove(h)
    out: list[str] = []
    i = 0
    while i < len(words):
        pair = " ".join(words[i : i + 2])
        if i + 1 < len(words) and appearance(pair):
            out.append(pair)
            i += 2
        else:
            out.append(words[i])
            i += 1
    return out


def describes_only_appearance(query: str) -> bool:
    """True for "multi-coloured" or "see-through" alone: a look, with no noun to match a label."""
    words = [w for w in _TOKEN.findall(query.lower().replace("-", " ")) if w not in _FUNCTION_WORDS]
    return bool(words) and appearance(" ".join(words)) is not None


@lru_cache(maxsize=1)
def default_matcher() -> NounMatcher:
    """The process-wide matcher, sharing the default embedder and WordNet."""
    return NounMatcher()
