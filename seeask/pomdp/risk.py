"""A wrong-grasp rate the user sets (``AgentConfig.max_wrong_grasp = ε``): the belief a grasp needs.

The rule: the robot may grasp object x only when b(x) >= t_ε; the planner still chooses the questions.
t_ε is calibrated on the calibration grasps (``seeask bench risk`` writes them to ``data/grasp_risk.json``:
the belief each grasp of SeeAsk on the calibration worlds was made at, and whether it was right), by
Learn then Test (Angelopoulos et al., 2021). For each threshold t of a grid fixed before any data
(GRID: 0.99 down to 0.50), the null hypothesis "more than ε of the grasps made at b >= t are wrong" is
tested with the exact binomial p-value P(Binom(n(t), ε) <= k(t)), n(t) being the calibration grasps at
b >= t and k(t) the wrong ones among them. Fixed-sequence testing, from the strictest t down, rejects
while p <= DELTA and stops at the first that it cannot; t_ε is the last rejected. With probability at
least 1 - DELTA over the calibration draw, the grasps the rule allows on worlds like the calibration
ones are wrong at most ε of the time. This is the finite-sample correction: the point estimate
k(t) / n(t) <= ε would not hold at the small n(t) of a strict t, where the binomial p-value demands,
e.g., about 59 grasps all right before t may be used for ε = 0.05. It assumes the belief at grasp means
the same whatever question led to it (the calibration grasps come from SeeAsk without the rule).
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path

import numpy as np

from seeask.errors import SeeAskError

DATA = Path(__file__).parent / "data" / "grasp_risk.json"
GRID = np.round(np.arange(0.99, 0.495, -0.01), 2)  # thresholds tested, strictest first
DELTA = 0.05  # the chance that the calibration draw makes the guarantee fail


class RiskError(SeeAskError, ValueError):
    """A wrong-grasp rate the calibration grasps cannot certify, or no calibration grasps."""


def binomial_p_value(wrong: int, n: int, eps: float) -> float:
    """P(Binom(n, eps) <= wrong): how likely so few wrong grasps are if the true rate were eps."""
    if n == 0:
        return 1.0
    ks = np.arange(wrong + 1)
    logs = [math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1) for k in ks]
    terms = np.exp(np.array(logs) + ks * math.log(eps) + (n - ks) * math.log1p(-eps))
    return float(min(1.0, terms.sum()))


def calibrated_threshold(
    beliefs: Sequence[float], right: Sequence[bool], eps: float, delta: float = DELTA
) -> float | None:
    """t_ε by fixed-sequence testing over GRID; None when even the strictest t cannot be certified."""
    if not 0.0 < eps < 1.0:
        raise RiskError(f"max_wrong_grasp must lie in (0, 1), got {eps}")
    b, wrong = np.asarray(beliefs, float), ~np.asarray(right, bool)
    chosen = None
    for t in GRID:
        allowed = b >= t
        if binomial_p_value(int((wrong & allowed).sum()), int(allowed.sum()), eps) > delta:
            break
        chosen = float(t)
    return chosen


@lru_cache(maxsize=1)
def _calibration() -> tuple[np.ndarray, np.ndarray]:
    if not DATA.is_file():
        raise RiskError(f"the calibration grasps are missing ({DATA}): run `seeask bench risk --out {DATA}`")
    data = json.loads(DATA.read_text(encoding="utf-8"))
    return np.asarray(data["beliefs"], float), np.asarray(data["right"], bool)


def smallest_certified_rate(beliefs: Sequence[float], right: Sequence[bool]) -> float | None:
    """The smallest rate, in steps of 0.01, that these grasps certify; None when not even 0.99."""
    rates = np.round(np.arange(0.01, 1.0, 0.01), 2)
    return next((float(e) for e in rates if calibrated_threshold(beliefs, right, e) is not None), None)


@lru_cache(maxsize=32)
def grasp_threshold(eps: float) -> float:
    """The belief a grasp needs for ``max_wrong_grasp = eps``, from the committed calibration grasps."""
    beliefs, right = _calibration()
    t = calibrated_threshold(beliefs, right, eps)
    if t is None:
        least = smallest_certified_rate(beliefs, right)
        smallest = "none below 1" if least is None else f"the smallest rate they certify is {least:g}"
        raise RiskError(
            f"a wrong-grasp rate of {eps:g} (max_wrong_grasp, --risk) is stricter than the {len(beliefs)} "
            f"calibration grasps can certify with {1 - DELTA:.0%} confidence "
            f"({smallest}; `seeask bench risk`)"
        )
    return t


def check_rate(eps: float | None) -> None:
    """RiskError now, before a dialogue or a photo's perception, when ``eps`` cannot be certified."""
    if eps is not None:
        grasp_threshold(eps)


def allows(belief: float, eps: float | None) -> bool:
    """True when no wrong-grasp rate is set, or ``belief`` reaches the threshold calibrated for it."""
    return eps is None or bool(belief >= grasp_threshold(eps))
