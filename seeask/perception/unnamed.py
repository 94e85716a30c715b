"""Where a noun that no label on the table names may point: at an object of a kind its detector has no
name for.

"give me the pencil" on a desk seen by the packaged COCO detector is not a request for nothing: COCO has
no pencil, so the pencil, if it is there, was given the name of something COCO knows. Per object, the
likelihood that it is the thing a word names although no label says so is

    fit(x) = unknown(x) + (1 - unknown(x)) * misnamed(x, word)

* ``unknown(x)``: the mass of the reserved label ``"unknown"`` (docs/scene-format.md): the share of the
  detection no class of the detector claims.
* ``misnamed(x, word)``, only for a closed-vocabulary detector (the scene's ``detector`` names it) and a
  word outside its vocabulary: every label on the table is one the word contradicts (none names it), so
  the detector called the thing by whichever of its classes it resembles most. A label counts by how
  near it comes, in MiniLM cosine, to the class nearest the word, exp((cos(word, l) - best) / width): a
  pencil is taken for a knife or scissors, not a clock. The label's own doubt (1 - its top probability)
  adds to it: a detector that hesitated was more likely wrong.

A word the detector could have named (a COCO class it did not report: "the elephant") has only the
unknown mass, and so does any word on an annotated or open-vocabulary scene; a word no dictionary knows
("the asdf") has nothing. When every object's fit is small the grounder refuses as before.
"""

from __future__ import annotations

import numpy as np

from seeask.language.nouns import NounMatcher, head, tokens
from seeask.scene import UNKNOWN, Scene
from seeask.vocabulary import HOUSEHOLD_OBJECTS

MISNAMING_WIDTH = 0.05  # cosine below the word's nearest class over which a label stops resembling it
CERTAIN_SHARE = 0.5  # share of the resemblance an object keeps when its detector was sure of the label


def closed_vocabulary(scene: Scene) -> tuple[str, ...] | None:
    """The classes of the closed-vocabulary detector that made this scene; None for any other scene."""
    from seeask.perception.centernet import COCO_CLASSES, NAME

    extra = scene.model_extra or {}
    return COCO_CLASSES if extra.get("detector") == NAME else None


def unknown_mass(scene: Scene) -> np.ndarray:
    """(N,) each object's ``"unknown"`` label mass (0 where its labels have none)."""
    return np.array([obj.label_distribution.get(UNKNOWN, 0.0) for obj in scene.objects])


def unnamed_fit(scene: Scene, phrase: str, matcher: NounMatcher) -> np.ndarray:
    """(N,) P(x is the thing ``phrase`` names | no label on the table names it), as the module says."""
    unknown = unknown_mass(scene)
    word = _noun(phrase, matcher)
    if word is None:
        return np.zeros(len(scene))
    vocabulary = closed_vocabulary(scene)
    if vocabulary is None or _in_vocabulary(word, vocabulary, matcher):
        return unknown
    return unknown + (1.0 - unknown) * _misnamed(scene, word, vocabulary, matcher)


def _misnamed(scene: Scene, word: str, vocabulary: tuple[str, ...], matcher: NounMatcher) -> np.ndarray:
    """(N,) how near each object's known labels come to what the detector would call a ``word``."""
    best = float(matcher.embedder.similarity([word], list(vocabulary)).max())
    out = np.zeros(len(scene))
    for n, obj in enumerate(scene.objects):
        labels = {k: p for k, p in obj.label_distribution.items() if k != UNKNOWN}
        total = sum(labels.values())
        if total <= 0:
            continue
        shares = np.array(list(labels.values())) / total
        cosine = matcher.embedder.similarity([word], list(labels))[0]
        resemblance = float(shares @ np.exp(np.minimum(cosine - best, 0.0) / MISNAMING_WIDTH))
        doubt = 1.0 - float(shares.max())
        out[n] = resemblance * (CERTAIN_SHARE + (1.0 - CERTAIN_SHARE) * doubt)
    return out


def _noun(phrase: str, matcher: NounMatcher) -> str | None:
    """The phrase's noun as a dictionary or the household list knows it ("pencil case", else the head
    "pencil" of "long pencil"); None when neither knows it: no one can mean a thing by it."""
    for word in (" ".join(tokens(phrase)), head(phrase)):
        if word and (matcher.wordnet.knows(word) or word in HOUSEHOLD_OBJECTS):
            return word
    return None


def _in_vocabulary(word: str, vocabulary: tuple[str, ...], matcher: NounMatcher) -> bool:
    """True when the detector has a class for the word: the class itself, a plural or a WordNet synonym
    of the whole class name (not of its head: a lighter is a "light", but COCO's "traffic light" is none)."""
    wn = matcher.wordnet
    forms, senses = set(wn.base_forms(word)) | {word}, {s.offset for s in wn.synsets(word)}
    return any(
        forms & ({name} | set(wn.base_forms(name))) or senses & {s.offset for s in wn.synsets(name)}
        for name in vocabulary
    )
