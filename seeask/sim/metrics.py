"""Per-method metrics over episodes, with 95% bootstrap confidence intervals.

success rate, mean number of questions, mean cumulative reward (+10 / -10 for the grasp, -1 per
question or pointing gesture, as in the paper), mean information gain per question in bits (the drop in
the entropy of the agent's belief an answer caused), and the median time of one decision (parsing,
grounding and planning of one instruct or answer call).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from seeask.sim.episode import EpisodeResult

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


@dataclass(frozen=True)
class MethodSummary:
    method: str
    episodes: int
    success: Estimate
    questions: Estimate
    reward: Estimate
    info_gain_bits: Estimate
    decision_ms: float

    def to_dict(self) -> dict:
        return {
            "method": self.method,
            "episodes": self.episodes,
            "success": self.success.to_dict(),
            "questions": self.questions.to_dict(),
            "reward": self.reward.to_dict(),
            "info_gain_bits": self.info_gain_bits.to_dict(),
            "median_decision_ms": self.decision_ms,
        }


def bootstrap(values: Sequence[float], seed: int = 0) -> Estimate:
    """Mean and 95% percentile-bootstrap interval over episodes (NaN entries are left out)."""
    x = np.asarray(values, dtype=float)
    x = x[~np.isnan(x)]
    if len(x) == 0:
        return Estimate(float("nan"), float("nan"), float("nan"))
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, len(x), size=(BOOTSTRAP, len(x)))].mean(axis=1)
    return Estimate(float(x.mean()), float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5)))


def summarise(method: str, results: Sequence[EpisodeResult]) -> MethodSummary:
    gains = [g for r in results for g in r.info_gain_bits]
    times = [t for r in results for t in r.decision_ms]
    return MethodSummary(
        method=method,
        episodes=len(results),
        success=bootstrap([float(r.success) for r in results]),
        questions=bootstrap([float(r.questions) for r in results]),
        reward=bootstrap([r.reward for r in results]),
        info_gain_bits=bootstrap(gains),
        decision_ms=float(np.median(times)) if times else float("nan"),
    )
