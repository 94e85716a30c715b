"""WordNet 3.0 nouns, read straight from the database files: synonyms, hypernyms, hyponyms, base forms.

WordNet knows that a tumbler is a glass, that "remote" and "remote control" are one thing and that "mugs"
is the plural of "mug", which sentence embeddings only guess at (MiniLM puts tumbler and glass at 0.46).
The data comes from Debian's ``wordnet-base`` package (``/usr/share/wordnet``) or the folder named by
``SEEASK_WORDNET``. Only nouns are read: lemmas in ``index.noun``,
synsets by seeking to their byte offset in ``data.noun``; both lazily, the index by binary search over its
sorted lines, as WordNet's own tools do, so nothing is parsed up front.
"""

from __future__ import annotations

import mmap
import os
from dataclasses import dataclass
from functools import cache, cached_property, lru_cache
from pathlib import Path

from seeask.errors import ModelNotFoundError

DEFAULT_DIR = Path("/usr/share/wordnet")

# Lexicographer files of things one can put on a table: artifacts, communication (books, notepads),
# food, natural objects, plants, substances. Senses elsewhere ("can" as a toilet, "bin" as a person's
# bottom) would make strange synonyms, so they are not read.
TABLE_LEXNAMES = frozenset({6, 10, 13, 17, 20, 27})
MAX_SENSES = 3

# The regular plural endings of English nouns and what replaces them (WordNet's morphy rules).
_PLURAL_RULES = (("s", ""), ("ses", "s"), ("xes", "x"), ("zes", "z"), ("ches", "ch"), ("shes", "sh"))
_PLURAL_RULES += (("men", "man"), ("ies", "y"), ("ves", "f"), ("ves", "fe"))


@dataclass(frozen=True)
class Synset:
    offset: int
    lexname: int
    lemmas: tuple[str, ...]
    hypernyms: tuple[int, ...]
    hyponyms: tuple[int, ...] = ()


class WordNet:
    """Noun lookups over one WordNet folder; every answer is cached."""

    def __init__(self, folder: str | Path | None = None):
        folder = Path(folder or os.environ.get("SEEASK_WORDNET") or DEFAULT_DIR)
        if not (folder / "index.noun").is_file() or not (folder / "data.noun").is_file():
            raise ModelNotFoundError(
                f"WordNet is not installed in {folder}: run `apt-get install wordnet-base` (Debian/Ubuntu) "
                "or set SEEASK_WORDNET to a folder holding WordNet 3.0's index.noun and data.noun"
            )
        self.folder = folder
        self._index = _map(folder / "index.noun")
        self._data = _map(folder / "data.noun")
        self._exceptions = _read_exceptions(folder / "noun.exc")

    @lru_cache(maxsize=65536)  # noqa: B019 - one WordNet per process (see default_wordnet)
    def offsets(self, lemma: str) -> tuple[int, ...]:
        """Synset offsets of an exact lemma ("remote_control"); () when WordNet lacks it.

        An index line is: lemma pos n_synsets n_pointers [pointers] n_senses n_tagged offsets...
        """
        key = lemma.encode("utf-8") + b" "
        lo, hi = 0, len(self._index)
        while lo < hi:  # find the first line >= key; a line starts after a newline
            mid = (lo + hi) // 2
            start = self._index.rfind(b"\n", 0, mid) + 1
            end = self._index.find(b"\n", mid)
            if self._index[start:end] < key:
                lo = end + 1
            else:
                hi = start
        end = self._index.find(b"\n", lo)
        line = self._index[lo : end if end >= 0 else len(self._index)]
        if not line.startswith(key):
            return ()
        fields = line.split()
        return tuple(int(o) for o in fields[-int(fields[2]) :])

    @lru_cache(maxsize=65536)  # noqa: B019 - one WordNet per process (see default_wordnet)
    def base_forms(self, word: str) -> tuple[str, ...]:
        """The noun lemmas ``word`` can be an inflection of ("mugs" -> mug, "knives" -> knife)."""
        key = _key(word)
        spellings = (key, key.replace("_", "-", 1))  # "felt tip pen" is WordNet's "felt-tip_pen"
        forms = [k for k in dict.fromkeys(spellings) if self.offsets(k)]
        forms += [f for f in self._exceptions.get(key, ()) if self.offsets(f)]
        for ending, replacement in _PLURAL_RULES:
            if key.endswith(ending) and len(key) > len(ending) + 1:
                stem = key[: -len(ending)] + replacement
                if self.offsets(stem):
                    forms.append(stem)
        return tuple(dict.fromkeys(forms))

    @cached_property
    def _compounds(self) -> dict[str, tuple[str, ...]]:
        """Every multiword lemma by its last word ("teddy_bear" under "bear"), read once from the index."""
        heads: dict[str, list[str]] = {}
        for line in self._index[:].split(b"\n"):
            lemma = line.split(b" ", 1)[0].decode("utf-8")
            if "_" in lemma and not line.startswith(b" "):
                heads.setdefault(lemma.rsplit("_", 1)[1], []).append(lemma)
        return {head: tuple(lemmas) for head, lemmas in heads.items()}

    def compounds(self, word: str) -> tuple[str, ...]:
        """The multiword nouns whose head is ``word`` ("teddy_bear", "polar_bear" for "bear")."""
        return self._compounds.get(_key(word), ())

    def is_plural_noun(self, word: str) -> bool:
        """True when the plural ``word`` is a table-top noun of its own in WordNet ("scissors", "pliers",
        "tongs", "glasses"): a thing English names only in the plural, or one its singular does not
        name, so it keeps its form ("scissor" is no noun, "plier" is a person, "glass" a cup)."""
        key = _key(word)
        return key.endswith("s") and any(self.synset(o).lexname in TABLE_LEXNAMES for o in self.offsets(key))

    def knows(self, word: str) -> bool:
        """True when ``word`` (or its singular) is an English noun: not a typo."""
        return bool(self.base_forms(word))

    @lru_cache(maxsize=65536)  # noqa: B019 - one WordNet per process (see default_wordnet)
    def synsets(self, word: str) -> tuple[Synset, ...]:
        """The MAX_SENSES commonest table-top senses of ``word`` and of each of its base forms.

        WordNet lists senses commonest first; the rare ones ("bowl" as a bowling ball) make false kin.
        """
        found: dict[int, Synset] = {}
        for form in self.base_forms(word):
            senses = [self.synset(o) for o in self.offsets(form)]
            found.update(
                (s.offset, s) for s in [s for s in senses if s.lexname in TABLE_LEXNAMES][:MAX_SENSES]
            )
        return tuple(found.values())

    @lru_cache(maxsize=65536)  # noqa: B019 - one WordNet per process (see default_wordnet)
    def synset(self, offset: int) -> Synset:
        end = self._data.find(b"\n", offset)
        fields = self._data[offset:end].decode("utf-8").split(" | ")[0].split()
        n_words = int(fields[3], 16)
        lemmas = tuple(fields[4 + 2 * i].lower() for i in range(n_words))
        at = 4 + 2 * n_words
        n_pointers = int(fields[at])
        pointers = [fields[at + 1 + 4 * i : at + 5 + 4 * i] for i in range(n_pointers)]
        hypernyms = tuple(int(p[1]) for p in pointers if p[0] in ("@", "@i") and p[2] == "n")
        hyponyms = tuple(int(p[1]) for p in pointers if p[0] in ("~", "~i") and p[2] == "n")
        return Synset(offset, int(fields[1]), lemmas, hypernyms, hyponyms)

    @lru_cache(maxsize=65536)  # noqa: B019 - one WordNet per process (see default_wordnet)
    def ancestors(self, synset: Synset, depth: int) -> dict[int, int]:
        """{offset: steps} of the hypernyms of ``synset`` up to ``depth`` steps above it (itself at 0)."""
        steps = {synset.offset: 0}
        frontier = [synset]
        for step in range(1, depth + 1):
            frontier = [self.synset(h) for s in frontier for h in s.hypernyms if h not in steps]
            for s in frontier:
                steps.setdefault(s.offset, step)
        return steps


def _key(word: str) -> str:
    return "_".join(word.lower().replace("-", " ").split())


def _map(path: Path) -> mmap.mmap:
    with open(path, "rb") as f:
        return mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)


def _read_exceptions(path: Path) -> dict[str, tuple[str, ...]]:
    """Irregular plurals: 'knives knife'."""
    if not path.is_file():
        return {}
    with open(path, encoding="utf-8") as f:
        return {w[0]: tuple(w[1:]) for w in (line.split() for line in f) if len(w) > 1}


@cache
def default_wordnet() -> WordNet:
    """The process-wide WordNet: the files are mapped once and read where a lookup lands."""
    return WordNet()
