"""The share of a detection that no class explains, as the reserved label ``"unknown"``.

A closed-vocabulary detector has a guess for everything: COCO's CenterNet calls the desk photo's pencil
scissors 0.25, knife 0.20, toothbrush 0.16, the best it can do for a kind it was never shown, and a kiwi
an apple. A scene that wrote the guess as the label would make the robot refuse "the pencil" and hand
over "the scissors". So a detection's label distribution keeps its classes' guesses, in proportion to
their scores, but only with the share its best class score earns: all of it at ``NAMED`` or above (the
coffee cup's 0.58, the pot's 0.59), less below, and the rest goes to ``"unknown"``, the chance that the
thing is of a kind no label names. ``score`` stays the detection's objectness. Grounding reads the
unknown share as how likely the object is to be the thing of a noun no label matches;
``"unknown"`` is never said or matched as a word (docs/scene-format.md).

Classes scoring under ``ALTERNATIVE`` (half) of the best are not among the guesses: eighty independent
sigmoids leave a little everywhere, and that little, summed, is no kind at all.
"""

from __future__ import annotations

import numpy as np

from seeask.scene import UNKNOWN

__all__ = ["UNKNOWN", "toward_unknown"]
NAMED = 0.5  # a best class score at which the class is trusted whole
ALTERNATIVE = 0.5  # classes scoring at least this fraction of the best are alternatives


def toward_unknown(class_scores: np.ndarray) -> np.ndarray:
    """(K, C) class scores in [0, 1] -> (K, C + 1) label distributions, the last column ``UNKNOWN``."""
    scores = np.asarray(class_scores, float)
    best = scores.max(axis=1, keepdims=True, initial=0.0)
    guesses = np.where(scores >= ALTERNATIVE * best, scores, 0.0)
    shares = guesses / guesses.sum(axis=1, keepdims=True).clip(1e-12)
    named = np.clip(best / NAMED, 0.0, 1.0)
    return np.hstack([shares * named, 1.0 - named])
