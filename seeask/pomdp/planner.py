"""Depth-limited expectimax over questions, then a grasp (paper, Section IV-C).

The state is the target object and the belief b is a vector over objects. Grasping x ends the episode
with +10 if x is the target, -10 otherwise, so its value is 20 b(x) - 10; asking costs the question's
price and leads, for each answer o with probability P(o | b), to the posterior b_o. With d questions of
look-ahead left:

    V_0(b) = max_x R_grasp(x, b)
    V_d(b) = max( V_0(b), max_a [ -cost(a) + sum_o P(o | b, a) V_{d-1}(b_o) ] )

and no question is asked twice on a path. How the search is kept fast (measured in docs/planner.md):

* vectorisation: the observation models of all questions are stacked into one (M, N) matrix, so one
  broadcast multiplies a batch of beliefs by every answer of every question, and the last level, where
  V_0 has a closed form, is a max and a segment sum over that product;
* exact pruning: a question whose answers are equally likely whatever the target (e.g. "is it purple?"
  when nothing is purple) can never beat not asking it, and is dropped;
* beam (optional, on by default): the first two levels expand only the questions with the best one-step
  value, and answers rarer than ``min_outcome_probability`` are not searched; objects the belief has all
  but excluded (below ``support_floor``) leave the problem. ``beam=None`` makes the search exact.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from seeask.pomdp.questions import Question

CHUNK_ELEMENTS = 2_000_000  # beliefs x answers x objects per broadcast, to bound memory
TIE = 1e-9  # values within this of the best are ties, broken towards grasping, then question order


@dataclass(frozen=True)
class Plan:
    """The planner's decision for one belief."""

    question: int | None  # index of the question to ask (in the list given to the planner); None: grasp
    grasp: int  # object to grasp now (the most likely one)
    value: float  # expected return of the decision
    grasp_value: float
    question_values: np.ndarray  # (Q,) value of asking each question first; -inf where not searched


class Planner:
    """Plans over a fixed list of questions for one scene."""

    def __init__(
        self,
        questions: Sequence[Question],
        *,
        reward_correct: float = 10.0,
        reward_wrong: float = -10.0,
        depth: int = 3,
        beam: tuple[int, ...] | None = (8, 4),
        min_outcome_probability: float = 1e-3,
        support_floor: float = 1e-4,
        prune_uninformative: bool = True,
    ):
        self.questions = list(questions)
        self.reward_correct = reward_correct
        self.reward_wrong = reward_wrong
        self.depth = depth
        self.beam = beam
        self.min_outcome_probability = min_outcome_probability if beam is not None else 0.0
        self.support_floor = support_floor if beam is not None else 0.0
        self.prune_uninformative = prune_uninformative  # exact either way; off only to measure its effect
        if self.questions:
            self.likelihood = np.concatenate([q.likelihood for q in self.questions])  # (M, N)
            sizes = np.array([len(q.outcomes) for q in self.questions])
        else:
            self.likelihood = np.zeros((0, 0))
            sizes = np.zeros(0, dtype=int)
        self.starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(int)
        self.sizes = sizes
        self.cost = np.array([q.cost for q in self.questions])

    # -- public ---------------------------------------------------------------------------------------

    def plan(
        self,
        belief: np.ndarray,
        asked: Iterable[int] = (),
        depth: int | None = None,
        excluded: Iterable[int] = (),
    ) -> Plan:
        """Best first action for ``belief`` with the questions ``asked`` already used.

        ``excluded`` questions would be odd to ask now (``seeask.pomdp.natural``); like asked ones, they
        are left out of the whole look-ahead.
        """
        belief = np.asarray(belief, dtype=float)
        depth = self.depth if depth is None else depth
        grasp = int(np.argmax(belief))
        grasp_value = self._grasp_values(belief[None])[0]
        values = np.full(len(self.questions), -np.inf)
        if depth <= 0 or not self.questions:
            return Plan(None, grasp, float(grasp_value), float(grasp_value), values)

        support = np.flatnonzero(belief >= self.support_floor)
        b = belief[support] / belief[support].sum()
        allowed = np.ones(len(self.questions), dtype=bool)
        allowed[[*asked, *excluded]] = False
        if self.prune_uninformative:
            allowed &= self._informative(support)
        active = np.flatnonzero(allowed)
        if len(active) == 0:
            return Plan(None, grasp, float(grasp_value), float(grasp_value), values)

        problem = _Problem(self, active, support)
        _, q = problem.values(b[None], np.ones((1, len(active)), dtype=bool), depth, level=0)
        values[active] = q[0]
        best = float(q[0].max())
        if best <= grasp_value + TIE:
            return Plan(None, grasp, float(grasp_value), float(grasp_value), values)
        first = self._tie_break(active[np.flatnonzero(q[0] >= best - TIE)], belief)
        return Plan(first, grasp, best, float(grasp_value), values)

    # -- helpers --------------------------------------------------------------------------------------

    def _tie_break(self, tied: np.ndarray, belief: np.ndarray) -> int:
        """The first of equally good questions; when it is about one object (pointing, "do you mean"),
        the one of its kind about the likeliest object, as a person confirms their best guess first (with
        two candidates, pointing at either splits them alike)."""
        first = self.questions[int(tied[0])]
        if first.target is None:
            return int(tied[0])
        alike = [int(i) for i in tied if self.questions[i].kind == first.kind]
        return max(alike, key=lambda i: belief[self.questions[i].target])

    def _grasp_values(self, beliefs: np.ndarray) -> np.ndarray:
        return (self.reward_correct - self.reward_wrong) * beliefs.max(axis=1) + self.reward_wrong

    def _informative(self, support: np.ndarray) -> np.ndarray:
        """(Q,) whether a question's answer distribution depends on which supported object is meant."""
        rows = self.likelihood[:, support]
        varies = np.ptp(rows, axis=1) > 1e-12
        return np.logical_or.reduceat(varies, self.starts) if len(varies) else np.zeros(0, dtype=bool)


class _Problem:
    """The planner's arrays restricted to the active questions and the supported objects."""

    def __init__(self, planner: Planner, active: np.ndarray, support: np.ndarray):
        self.p = planner
        rows = np.concatenate(
            [np.arange(s, s + k) for s, k in zip(planner.starts[active], planner.sizes[active], strict=True)]
        )
        self.likelihood = planner.likelihood[np.ix_(rows, support)]  # (M', N')
        self.sizes = planner.sizes[active]
        self.starts = np.concatenate([[0], np.cumsum(self.sizes)[:-1]]).astype(int)
        self.owner = np.repeat(np.arange(len(active)), self.sizes)
        self.cost = planner.cost[active]
        self.gain = planner.reward_correct - planner.reward_wrong

    def one_step(self, beliefs: np.ndarray) -> np.ndarray:
        """(K, A) value of asking each question, then grasping the most likely object."""
        k, n = beliefs.shape
        m = self.likelihood.shape[0]
        out = np.empty((k, len(self.sizes)))
        chunk = max(1, CHUNK_ELEMENTS // max(1, m * n))
        for lo in range(0, k, chunk):
            joint = beliefs[lo : lo + chunk, None, :] * self.likelihood[None, :, :]
            best = joint.max(axis=2)  # (k, M'): P(o) * max_x P(x | o)
            out[lo : lo + chunk] = self.gain * np.add.reduceat(best, self.starts, axis=1)
        return out + self.p.reward_wrong - self.cost

    def values(self, beliefs: np.ndarray, allowed: np.ndarray, depth: int, level: int):
        """V_depth for a batch of beliefs (K, N') with per-belief allowed questions (K, A)."""
        grasp = self.p._grasp_values(beliefs)
        q = np.where(allowed, self.one_step(beliefs), -np.inf)
        if depth > 1:
            q = self._expand(beliefs, allowed, q, depth, level)
        return np.maximum(grasp, q.max(axis=1)), q

    def _expand(self, beliefs, allowed, q1, depth, level):
        """Replace one-step values by depth-step values for the questions worth expanding."""
        beam = self.p.beam
        if beam is not None and level < len(beam):
            width = min(beam[level], q1.shape[1])
            top = np.argpartition(-q1, width - 1, axis=1)[:, :width]
            pick = np.zeros_like(allowed)
            np.put_along_axis(pick, top, True, axis=1)
            pick &= allowed
        else:
            pick = allowed.copy()
        pair_belief, pair_question = np.nonzero(pick)
        q = np.full(q1.shape, -np.inf)
        if len(pair_belief) == 0:
            return q

        sizes = self.sizes[pair_question]
        pair_of_row = np.repeat(np.arange(len(pair_question)), sizes)
        offsets = np.arange(len(pair_of_row)) - np.repeat(np.cumsum(sizes) - sizes, sizes)
        rows = self.starts[pair_question][pair_of_row] + offsets
        joint = beliefs[pair_belief[pair_of_row]] * self.likelihood[rows]  # (R, N')
        p_outcome = joint.sum(axis=1)
        keep = p_outcome > self.p.min_outcome_probability
        child_allowed = allowed[pair_belief[pair_of_row[keep]]].copy()
        child_allowed[np.arange(keep.sum()), pair_question[pair_of_row[keep]]] = False
        children = joint[keep] / p_outcome[keep, None]
        child_values, _ = self.values(children, child_allowed, depth - 1, level + 1)

        expected = np.zeros(len(pair_question))
        np.add.at(expected, pair_of_row[keep], p_outcome[keep] * child_values)
        q[pair_belief, pair_question] = expected - self.cost[pair_question]
        return q
