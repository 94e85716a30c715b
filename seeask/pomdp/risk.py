"""A wrong-grasp rate the user sets (``AgentConfig.max_wrong_grasp = ε``): the belief at which to grasp.

The rule (``AgentConfig.stop_belief = t``): the robot grasps its most likely object at the first step (the
instruction, or an answer) where that object's belief reaches t, whatever the planner would ask next, and
never below t but on the user's yes to "shall I try it anyway?"; the planner chooses the questions until
then. t_ε is calibrated on whole calibration dialogues (``seeask bench risk`` writes them to
``data/stop_risk.json``): SeeAsk on the calibration worlds under the strictest rule, t = GRID[0], logging
after the instruction and after every answer its top belief, whether that top object is the target, and
the questions asked so far. Below its stop the rule changes only when the robot grasps, never which
question it asks, so each trajectory replays exactly what the robot would have done under any t <= GRID[0]:
it grasps at the first step whose top belief >= t (a wrong grasp when the top object is not the target),
or never reaches t and ends in the offer to try anyway, which is no grasp of the rule's.

Learn then Test (Angelopoulos et al., 2021) over the grid fixed before any data (GRID: 0.99 down to 0.50):
for each t, the null hypothesis "more than ε of the dialogues end in a wrong grasp of the rule" is tested
with the exact binomial p-value P(Binom(n, ε) <= k(t)), n being the calibration dialogues and k(t) those
the replay ends in a wrong grasp. Fixed-sequence testing, from the strictest t down, rejects while
p <= DELTA and stops at the first that it cannot; t_ε is the last rejected. With probability at least
1 - DELTA over the calibration draw, at most ε of the dialogues on worlds like the calibration ones end in
a wrong grasp that the rule allowed (the user's "yes, try it" is theirs, not the rule's). A dialogue whose
instruction grounds nothing counts, with no grasp: it is one of the dialogues the rate is a share of.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from seeask.config import AgentConfig
from seeask.errors import SeeAskError

DATA = Path(__file__).parent / "data" / "stop_risk.json"
GRID = np.round(np.arange(0.99, 0.495, -0.01), 2)  # thresholds tested, strictest first
DELTA = 0.05  # the chance that the calibration draw makes the guarantee fail

# one calibration dialogue: per step (the instruction, then each answer) its top belief, whether the top
# object is the target, and the questions asked so far
Step = tuple[float, bool, int]


class RiskError(SeeAskError, ValueError):
    """A wrong-grasp rate the calibration dialogues cannot certify, or no calibration dialogues."""


@dataclass(frozen=True)
class Replay:
    """What the rule "grasp at the first top belief >= t" does on each dialogue, per t (rows: ``ts``)."""

    ts: np.ndarray  # (T,)
    grasped: np.ndarray  # (T, E) bool: the rule grasped
    wrong: np.ndarray  # (T, E) bool: ... the wrong object
    questions: np.ndarray  # (T, E) int: questions asked before the grasp, or before the offer

    @property
    def wrong_counts(self) -> np.ndarray:
        return self.wrong.sum(axis=1)


def replay(trajectories: Sequence[Sequence[Step]], ts: Sequence[float] = GRID) -> Replay:
    """The rule replayed on every dialogue for every t of ``ts`` (all at most the run's own stop)."""
    n, longest = len(trajectories), max((len(s) for s in trajectories), default=0)
    belief = np.full((n, max(longest, 1)), -np.inf)
    right = np.zeros(belief.shape, bool)
    asked = np.zeros(belief.shape, int)
    for e, steps in enumerate(trajectories):
        if steps:
            b, r, q = (np.asarray(c) for c in zip(*steps, strict=True))
            belief[e, : len(b)], right[e, : len(b)] = b, r.astype(bool)
            asked[e, : len(q)], asked[e, len(q) :] = q, q[-1]  # after the last step: its questions
    ts = np.asarray(ts, float)
    reach = belief[None] >= ts[:, None, None]  # (T, E, S)
    grasped = reach.any(axis=2)
    first = np.where(grasped, reach.argmax(axis=2), asked.shape[1] - 1)
    rows = np.arange(n)[None]
    return Replay(ts, grasped, grasped & ~right[rows, first], asked[rows, first])


def binomial_p_value(wrong: int, n: int, eps: float) -> float:
    """P(Binom(n, eps) <= wrong): how likely so few wrong grasps are if the true rate were eps."""
    if n == 0:
        return 1.0
    ks = np.arange(wrong + 1)
    logs = [math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1) for k in ks]
    terms = np.exp(np.array(logs) + ks * math.log(eps) + (n - ks) * math.log1p(-eps))
    return float(min(1.0, terms.sum()))


def calibrated_threshold(
    trajectories: Sequence[Sequence[Step]], eps: float, delta: float = DELTA
) -> float | None:
    """t_ε by fixed-sequence testing over GRID; None when even the strictest t cannot be certified."""
    if not 0.0 < eps < 1.0:
        raise RiskError(f"max_wrong_grasp must lie in (0, 1), got {eps}")
    return _certified(replay(trajectories).wrong_counts, len(trajectories), eps, delta)


def _certified(wrong_counts: np.ndarray, n: int, eps: float, delta: float = DELTA) -> float | None:
    chosen = None
    for t, wrong in zip(GRID, wrong_counts, strict=True):
        if binomial_p_value(int(wrong), n, eps) > delta:
            break
        chosen = float(t)
    return chosen


def smallest_certified_rate(trajectories: Sequence[Sequence[Step]]) -> float | None:
    """The smallest rate, in steps of 0.01, that these dialogues certify; None when not even 0.99."""
    wrong, n = replay(trajectories).wrong_counts, len(trajectories)
    rates = np.round(np.arange(0.01, 1.0, 0.01), 2)
    return next((float(e) for e in rates if _certified(wrong, n, e) is not None), None)


@lru_cache(maxsize=1)
def _calibration() -> tuple[tuple[Step, ...], ...]:
    if not DATA.is_file():
        raise RiskError(
            f"the calibration dialogues are missing ({DATA}): run `seeask bench risk --out {DATA}`"
        )
    data = json.loads(DATA.read_text(encoding="utf-8"))
    if data["stop_belief"] < GRID[0]:
        raise RiskError(f"{DATA} stopped at {data['stop_belief']}: it cannot replay t = {GRID[0]}")
    return tuple(tuple((float(b), bool(r), int(q)) for b, r, q in steps) for steps in data["trajectories"])


@lru_cache(maxsize=32)
def grasp_threshold(eps: float) -> float:
    """The belief at which to grasp for ``max_wrong_grasp = eps``, from the committed calibration."""
    trajectories = _calibration()
    t = calibrated_threshold(trajectories, eps)
    if t is None:
        least = smallest_certified_rate(trajectories)
        smallest = "none below 1" if least is None else f"the smallest rate they certify is {least:g}"
        raise RiskError(
            f"a wrong-grasp rate of {eps:g} (max_wrong_grasp, --risk) is stricter than the "
            f"{len(trajectories)} calibration dialogues can certify with {1 - DELTA:.0%} confidence "
            f"({smallest}; `seeask bench risk`)"
        )
    return t


def check_rate(eps: float | None) -> None:
    """RiskError now, before a dialogue or a photo's perception, when ``eps`` cannot be certified."""
    if eps is not None:
        grasp_threshold(eps)


def stop_belief(config: AgentConfig) -> float | None:
    """The belief at which the robot grasps: ``stop_belief`` as set, or calibrated for ``max_wrong_grasp``;
    None when neither is set (the planner alone decides when to grasp)."""
    if config.max_wrong_grasp is not None:
        return grasp_threshold(config.max_wrong_grasp)
    return config.stop_belief
