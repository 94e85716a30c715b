"""The one place where probability vectors over objects are normalised.

A belief or a grounding result is a distribution over the scene's objects. Evidence can be wrong (a
user's mistaken "no", a misread colour), so no object is ever driven to exactly zero: after
normalising, every entry is at least FLOOR and the vector is renormalised. This keeps a wrong answer
recoverable and every later Bayes update well defined.
"""

from __future__ import annotations

import numpy as np

FLOOR = 1e-6


def normalize(weights: np.ndarray, floor: float = FLOOR) -> np.ndarray:
    """``weights`` (non-negative, any scale) as a distribution whose entries are all >= ``floor``.

    All-zero or non-finite weights carry no information and give the uniform distribution.
    """
    w = np.nan_to_num(np.asarray(weights, dtype=float), nan=0.0, posinf=0.0, neginf=0.0)
    w = np.clip(w, 0.0, None)
    total = w.sum()
    p = w / total if total > 0 else np.full(len(w), 1.0 / len(w))
    p = np.maximum(p, floor)
    return p / p.sum()


def percent(p: float) -> str:
    """A probability as a person reads it: whole percent, floored, so an unsure belief never rounds up
    to look surer than it is (0.996 is "99%", 0.495 "49%"); a little above zero is "<1%"."""
    whole = int(np.floor(p * 100 + 1e-9))
    return "<1%" if whole == 0 and p > 0 else f"{whole}%"
