"""Paired comparisons of SeeAsk against every other method: one primary, the rest Holm-corrected.

A comparison is the per-episode difference between two methods on the same episodes. The bootstrap
that resamples worlds (``metrics.bootstrap_means``) gives its 95% interval and a two-sided p-value,
twice the smaller share of bootstrap means on either side of zero (each share counted as (k + 1) /
(B + 1)), so that p < 0.05 where the 95% percentile interval excludes zero.

* The primary comparison, named before any run: SeeAsk against the best baseline (the method that is
  not one of SeeAsk's ablations with the highest success), on success. It is claimed by its interval.
* Every other comparison belongs to one family, and Holm's step-down correction over the family's
  p-values keeps the chance of any wrong "beats" among them under ALPHA: sorted p_(1) <= ... <= p_(m),
  the adjusted p_(i) is the largest (m - j + 1) p_(j) for j <= i, capped at 1. "Beats" is claimed only
  where the adjusted p is under ALPHA.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from seeask.sim.bench.episode import EpisodeResult
from seeask.sim.bench.metrics import EPISODE_METRICS, NAN, Estimate, bootstrap_means

ALPHA = 0.05
PAIRED_BOOTSTRAP = 10_000  # draws: the smallest p it can give, about 2e-4, is under any Holm threshold here
PRIMARY_METRIC = "success"
HIGHER_IS_BETTER = {"success": True, "questions": False, "reward": True}
UNITS = {"success": ("{:+.1f}", 100.0), "questions": ("{:+.2f}", 1.0), "reward": ("{:+.2f}", 1.0)}


@dataclass(frozen=True)
class Comparison:
    method: str
    baseline: str
    metric: str
    difference: Estimate  # mean of method minus baseline, per episode
    p_value: float = float("nan")  # two-sided, from the world-clustered bootstrap
    adjusted_p: float | None = None  # Holm-adjusted; None where the interval alone decides (the primary)
    primary: bool = False

    @property
    def decided(self) -> bool:
        """Whether the numbers allow a "beats": the interval excludes zero, and for a comparison of the
        corrected family the Holm-adjusted p is under ALPHA too."""
        d = self.difference
        clear = bool(d.low > 0 or d.high < 0)
        return clear and (self.adjusted_p is None or self.adjusted_p < ALPHA)

    def to_dict(self) -> dict:
        return {
            "method": self.method,
            "baseline": self.baseline,
            "metric": self.metric,
            "difference": self.difference.to_dict(),
            "p_value": self.p_value,
            "holm_adjusted_p": self.adjusted_p,
            "primary": self.primary,
            "claim": claim(self),
        }


def paired_difference(
    results: Sequence[EpisodeResult], baseline: Sequence[EpisodeResult], metric: str
) -> tuple[Estimate, float]:
    """Mean per-episode difference (results minus baseline) on the episodes both ran, world-clustered,
    and its two-sided bootstrap p-value."""
    value = EPISODE_METRICS[metric]
    theirs = {(r.seed, r.index): r for r in baseline}
    pairs = [(r, theirs[(r.seed, r.index)]) for r in results if (r.seed, r.index) in theirs]
    if not pairs:
        return NAN, float("nan")
    if any(a.world_seed != b.world_seed or a.target != b.target for a, b in pairs):
        raise ValueError("paired results must come from the same episodes")
    differences = [value(a) - value(b) for a, b in pairs]
    mean, means = bootstrap_means(differences, [a.world_seed for a, _ in pairs], draws=PAIRED_BOOTSTRAP)
    below, above = (np.sum(means <= 0) + 1) / (len(means) + 1), (np.sum(means >= 0) + 1) / (len(means) + 1)
    estimate = Estimate(mean, float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5)))
    return estimate, float(min(1.0, 2 * min(below, above)))


def holm(p_values: Sequence[float]) -> list[float]:
    """Holm-adjusted p-values, in the order given."""
    p = np.asarray(p_values, dtype=float)
    order = np.argsort(p, kind="stable")
    steps = (len(p) - np.arange(len(p))) * p[order]
    adjusted = np.empty(len(p))
    adjusted[order] = np.minimum(1.0, np.maximum.accumulate(steps))
    return [float(a) for a in adjusted]


def best_baseline(success: dict[str, float], ablations: Sequence[str], reference: str) -> str | None:
    """The method with the highest success that is neither ``reference`` nor one of its ablations."""
    candidates = {m: s for m, s in success.items() if m != reference and m not in ablations}
    return max(candidates, key=candidates.get) if candidates else None


def compare(
    results: dict[str, Sequence[EpisodeResult]], method: str, baselines: Sequence[str], primary: str | None
) -> list[Comparison]:
    """``method`` against each baseline on success, questions and reward: the primary comparison
    (``primary`` on success) by its interval, all the others Holm-corrected as one family."""
    raw = [
        (b, metric, *paired_difference(results[method], results[b], metric))
        for b in baselines
        for metric in EPISODE_METRICS
    ]
    is_primary = [b == primary and metric == PRIMARY_METRIC for b, metric, _, _ in raw]
    family = [p for (_, _, _, p), first in zip(raw, is_primary, strict=True) if not first and np.isfinite(p)]
    adjusted = iter(holm(family))
    out = []
    for (b, metric, estimate, p), first in zip(raw, is_primary, strict=True):
        corrected = None if first or not np.isfinite(p) else next(adjusted)
        out.append(Comparison(method, b, metric, estimate, p, corrected, first))
    return out


def difference_text(comparison: Comparison) -> str:
    """'+12.5 [+4.0, +21.0]' (success in percentage points)."""
    fmt, scale = UNITS[comparison.metric]
    d = comparison.difference
    return f"{fmt.format(d.mean * scale)} [{fmt.format(d.low * scale)}, {fmt.format(d.high * scale)}]"


def p_text(p: float) -> str:
    return "p < 0.001" if p < 0.001 else f"p = {p:.3f}"


def claim(comparison: Comparison) -> str:
    """The sentence the numbers allow: a "beats" only where ``decided``."""
    d = comparison.difference
    unit = " points" if comparison.metric == "success" else ""
    numbers = f"{comparison.method} - {comparison.baseline} = {difference_text(comparison)}{unit}"
    if comparison.adjusted_p is not None:
        numbers += f", Holm-adjusted {p_text(comparison.adjusted_p)}"
    elif comparison.primary:
        numbers += ", the primary comparison"
    a, b, metric = comparison.method, comparison.baseline, comparison.metric
    if np.isnan(d.mean):
        return f"{a} and {b} share no episodes to compare on {metric}"
    if comparison.decided:
        winner, loser = (a, b) if (d.low > 0) == HIGHER_IS_BETTER[metric] else (b, a)
        return f"{winner} beats {loser} on {metric} ({numbers})"
    why = "the interval includes zero" if d.low <= 0 <= d.high else "not after the Holm correction"
    return f"no clear difference between {a} and {b} on {metric} ({numbers}: {why})"
