"""KnowNo's rule (Ren et al., "Robots That Ask For Help", CoRL 2023): ask while a conformal prediction
set holds more than one object.

Split conformal prediction: on calibration episodes, the nonconformity of an episode is 1 - b(target),
with b the belief after the instruction alone. With n such scores and a coverage 1 - ε, q̂ is the
⌈(n + 1)(1 - ε)⌉-th smallest score, and the prediction set of a new episode is {x : b(x) >= 1 - q̂}: it
holds the target with probability at least 1 - ε over episodes like the calibration ones. The robot asks
for help only while the set holds more than one object, and otherwise acts; KnowNo asks the person to
choose among the set's options, and here each question confirms the set's likeliest member (pointing at
it, or "Do you mean ...?" once it was pointed at). The threshold is kept after each answer, so the set
shrinks as the belief sharpens. ``seeask.sim.bench.knowno`` calibrates it on the calibration worlds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from seeask.pomdp.questions import Question

ASKING = ("point", "do_you_mean")  # in the order a set member is asked about


def conformal_quantile(scores: Sequence[float], coverage: float) -> float:
    """q̂: the ⌈(n + 1) coverage⌉-th smallest of the n calibration scores; 1.0 (every object in the set)
    when n is too small for that coverage."""
    if not 0.0 < coverage < 1.0:
        raise ValueError(f"coverage must lie in (0, 1), got {coverage}")
    ordered = np.sort(np.asarray(scores, dtype=float))
    if len(ordered) == 0:
        raise ValueError("conformal calibration needs at least one score")
    rank = math.ceil((len(ordered) + 1) * coverage)
    return 1.0 if rank > len(ordered) else float(ordered[rank - 1])


def prediction_set(belief: np.ndarray, threshold: float) -> np.ndarray:
    """Indices of the objects whose belief reaches ``threshold`` (= 1 - q̂), likeliest first."""
    members = np.flatnonzero(belief >= threshold)
    return members[np.argsort(-belief[members], kind="stable")]


def conformal_question(
    belief: np.ndarray, questions: Sequence[Question], asked: Sequence[int], threshold: float
) -> int | None:
    """The next question while the prediction set holds more than one object, else None (grasp the
    likeliest object)."""
    members = prediction_set(belief, threshold)
    if len(members) <= 1:
        return None
    used = set(asked)
    open_questions = {
        (q.kind, q.target): i for i, q in enumerate(questions) if q.kind in ASKING and i not in used
    }
    for member in members:
        for kind in ASKING:
            if (kind, int(member)) in open_questions:
                return open_questions[(kind, int(member))]
    return None
