"""The heuristic asking policy of the Greedy Asking and INGRESS baselines.

Ask "Do you mean <the most likely object>?" until the user says yes, then grasp that object; grasp the
most likely object unasked when the belief on it reaches ``confidence`` or the questions run out. No
look-ahead: it never weighs what a question is worth, which is what the POMDP adds.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from seeask.pomdp.questions import Question

CONFIRMING = ("do_you_mean", "point")


def greedy_question(
    belief: np.ndarray,
    questions: Sequence[Question],
    asked: Sequence[int],
    confirmed: int | None,
    confidence: float,
) -> int | None:
    """Index of the next confirming question to ask, or None to grasp now."""
    if confirmed is not None or belief.max() >= confidence:
        return None
    used = set(asked)
    by_target = {q.target: i for i, q in enumerate(questions) if q.kind in CONFIRMING and i not in used}
    for target in np.argsort(-belief, kind="stable"):
        if int(target) in by_target:
            return by_target[int(target)]
    return None
