"""Soft ranks over a soft set of candidates: where an object lies along a measure among the objects
that fit the rest of a description, each candidate weighted by how well it fits (grounding's
superlatives, ordinals and sizes on their scale: "the second biggest", "a medium one", "the darkest big
dot").
"""

from __future__ import annotations

import numpy as np

RANK_SOFTNESS = 0.03  # superlative comparisons soften over this fraction of the values' extent
SCALE_SOFTNESS = 0.1  # "big" beside another rank fades over this share of the candidates' range


def spread(value: np.ndarray, weights: np.ndarray) -> float:
    """Weighted standard deviation of ``value`` over the candidates."""
    w = np.clip(weights, 0.0, None) + 1e-12
    mean = float(np.average(value, weights=w))
    return float(np.sqrt(np.average((value - mean) ** 2, weights=w)))


def beyond(value: np.ndarray) -> np.ndarray:
    """(x, y): soft P(y's value exceeds x's), over RANK_SOFTNESS of the values' extent; 0 on the diagonal."""
    extent = max(float(np.ptp(value)), 1e-9)
    past = 1.0 / (1.0 + np.exp(-(value[None, :] - value[:, None]) / (RANK_SOFTNESS * extent)))
    np.fill_diagonal(past, 0.0)
    return past


def extreme(value: np.ndarray, candidates: np.ndarray, rank: int = 1) -> np.ndarray:
    """P(exactly rank - 1 of the candidates lie beyond x along ``value``): x is the rank-th most extreme."""
    return poisson_binomial_at(beyond(value) * np.clip(candidates, 0.0, 1.0)[None, :], rank - 1)


def at_end(value: np.ndarray, candidates: np.ndarray, share: float) -> np.ndarray:
    """P(x lies within ``share`` of the candidates' range from its top end along ``value``)."""
    strong = candidates >= 0.5 * float(candidates.max())
    lo, hi = float(value[strong].min()), float(value[strong].max())
    from_top = (hi - value) / max(hi - lo, 1e-9)
    return 0.5 * (1.0 + np.tanh((share - from_top) / (2 * SCALE_SOFTNESS)))  # the logistic, without overflow


def centred(value: np.ndarray, candidates: np.ndarray) -> np.ndarray:
    """1 when as many candidates lie on either side of x along ``value``, 0 at either end."""
    w = np.clip(candidates, 0.0, 1.0)
    past = beyond(value)
    others = w.sum() - w
    share_beyond = np.where(others > 1e-9, past @ w / np.maximum(others, 1e-9), 0.5)
    return 1.0 - np.abs(2.0 * share_beyond - 1.0)


def poisson_binomial_at(p: np.ndarray, k: int) -> np.ndarray:
    """For each row x: P(exactly k of the independent events p[x, :] happen)."""
    if k == 0:
        return np.prod(1.0 - p, axis=1)
    dist = np.zeros((p.shape[0], k + 1))
    dist[:, 0] = 1.0
    for y in range(p.shape[1]):
        q = p[:, y : y + 1]
        shifted = np.concatenate([np.zeros((p.shape[0], 1)), dist[:, :-1]], axis=1)
        dist = dist * (1 - q) + shifted * q
    return dist[:, k]
