"""Per-method metrics over episodes, with 95% intervals from a bootstrap that resamples worlds.

Episodes of one world share its layout, so their outcomes are correlated; resampling episodes as if
independent gives intervals that are too narrow. Every interval here resamples whole worlds (clusters)
and takes the mean over the episodes they hold.

Metrics: success rate; mean number of questions; mean reward (+10 / -10 for the grasp, -1 per question
or pointing gesture, as in the paper); per answer, the entropy drop of the agent's own belief and the
drop of its cross-entropy on the true target (bits; an overconfident wrong update counts negative);
the entropy of the belief after the instruction alone (how ambiguous the instruction left the scene);
the median time of one decision. Across seeds: the range (min - max) of the per-seed means.
Paired comparisons between methods are in ``comparisons``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from seeask.sim.bench.episode import EpisodeResult

BOOTSTRAP = 2000


@dataclass(frozen=True)
class Estimate:
    mean: float
    low: float
    high: float

    def text(self, fmt: str = "{:.2f}", scale: float = 1.0) -> str:
        """'92.0 [88.5, 95.5]'; '-' when there was nothing to average."""
        if np.isnan(self.mean):
            return "-"
        mean, low, high = (fmt.format(v * scale) for v in (self.mean, self.low, self.high))
        return f"{mean} [{low}, {high}]"

    def to_dict(self) -> dict[str, float]:
        return {"mean": self.mean, "low": self.low, "high": self.high}


NAN = Estimate(float("nan"), float("nan"), float("nan"))


def bootstrap_means(
    values: Sequence[float], clusters: Sequence, seed: int = 0, draws: int = BOOTSTRAP
) -> tuple[float, np.ndarray]:
    """The mean and ``draws`` bootstrap means, resampling clusters (worlds) with replacement.

    NaN values are left out; a cluster left with no values drops out. (NaN, empty) when none is left."""
    x = np.asarray(values, dtype=float)
    c = np.asarray(clusters)
    if len(x) != len(c):
        raise ValueError(f"{len(x)} values but {len(c)} cluster labels")
    keep = ~np.isnan(x)
    x, c = x[keep], c[keep]
    if len(x) == 0:
        return float("nan"), np.zeros(0)
    _, inverse = np.unique(c, return_inverse=True)
    sums = np.bincount(inverse, weights=x)
    counts = np.bincount(inverse).astype(float)
    rng = np.random.default_rng(seed)
    draw = rng.integers(0, len(sums), size=(draws, len(sums)))
    return float(x.mean()), sums[draw].sum(axis=1) / counts[draw].sum(axis=1)


def cluster_bootstrap(values: Sequence[float], clusters: Sequence, seed: int = 0) -> Estimate:
    """Mean and 95% percentile interval, resampling clusters (worlds) with replacement."""
    mean, means = bootstrap_means(values, clusters, seed)
    if len(means) == 0:
        return NAN
    return Estimate(mean, float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5)))


@dataclass(frozen=True)
class Spread:
    """Range of the per-seed means of one metric."""

    low: float
    high: float

    def text(self, fmt: str = "{:.2f}", scale: float = 1.0) -> str:
        return f"{fmt.format(self.low * scale)} - {fmt.format(self.high * scale)}"


@dataclass(frozen=True)
class MethodSummary:
    method: str
    episodes: int
    worlds: int
    seeds: int
    success: Estimate
    questions: Estimate
    reward: Estimate
    entropy_drop_bits: Estimate
    truth_gain_bits: Estimate
    first_entropy_bits: Estimate
    decision_ms: float
    spread: dict[str, Spread]  # per-seed range of success, questions, reward

    def to_dict(self) -> dict:
        return {
            "method": self.method,
            "episodes": self.episodes,
            "worlds": self.worlds,
            "seeds": self.seeds,
            **{
                key: getattr(self, key).to_dict()
                for key in (
                    "success",
                    "questions",
                    "reward",
                    "entropy_drop_bits",
                    "truth_gain_bits",
                    "first_entropy_bits",
                )
            },
            "median_decision_ms": self.decision_ms,
            "seed_spread": {k: {"min": s.low, "max": s.high} for k, s in self.spread.items()},
        }


EPISODE_METRICS: dict[str, Callable[[EpisodeResult], float]] = {
    "success": lambda r: float(r.success),
    "questions": lambda r: float(r.questions),
    "reward": lambda r: r.reward,
}


def summarise(method: str, results: Sequence[EpisodeResult]) -> MethodSummary:
    worlds = [r.world_seed for r in results]
    per_answer_worlds = [r.world_seed for r in results for _ in r.entropy_drop_bits]
    times = [t for r in results for t in r.decision_ms]
    seeds = sorted({r.seed for r in results})
    spread = {}
    for key, value in EPISODE_METRICS.items():
        per_seed = [np.mean([value(r) for r in results if r.seed == s]) for s in seeds]
        spread[key] = Spread(float(min(per_seed)), float(max(per_seed)))
    return MethodSummary(
        method=method,
        episodes=len(results),
        worlds=len(set(worlds)),
        seeds=len(seeds),
        **{
            key: cluster_bootstrap([value(r) for r in results], worlds)
            for key, value in EPISODE_METRICS.items()
        },
        entropy_drop_bits=cluster_bootstrap(
            [g for r in results for g in r.entropy_drop_bits], per_answer_worlds
        ),
        truth_gain_bits=cluster_bootstrap([g for r in results for g in r.truth_gain_bits], per_answer_worlds),
        first_entropy_bits=cluster_bootstrap([r.first_entropy_bits for r in results], worlds),
        decision_ms=float(np.median(times)) if times else float("nan"),
        spread=spread,
    )
