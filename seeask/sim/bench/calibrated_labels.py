"""A calibrated detector's label distribution: right or wrong first, then a confidence that says which.

For one object, with the true label and a confusion row P(j | true, mistaken):

1. The top label is wrong with probability ``p_wrong``; a wrong top label is a look-alike drawn from
   the row.
2. The top label's probability c is drawn given that outcome from a calibrated model: c = FLOOR +
   (1 - FLOOR) u, with u ~ Beta(a, b) over all detections and a, b set so the mean confidence equals
   the accuracy. Given right, u's density is the prior times P(right | c) = c; given wrong, times
   1 - c. So among detections of confidence c, a share c is right (``tests/test_sim_perception.py``
   measures the expected calibration error), and a confident detection is right more often.
3. The rest, 1 - c, goes to two more labels, look-alikes from the row. When the top label is wrong,
   the truth is the runner-up in TRUE_RUNNER_UP of the errors and the third label in TRUE_THIRD, so it
   keeps some probability in most errors, as in a real softmax; in the rest it is not reported.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

FLOOR = 0.4  # a top label is never less likely than this (three labels: it stays the top one)
CONCENTRATION = 4.0  # a + b of the confidence's Beta: how widely confidences spread
TRUE_RUNNER_UP = 0.6  # P(the truth is the runner-up | top label wrong)
TRUE_THIRD = 0.25  # P(the truth is the third label | top label wrong); else it is not reported
RUNNER_UP_SHARE = (0.55, 0.85)  # the runner-up's share of what the top label leaves


def confidence_prior(accuracy: float) -> tuple[float, float]:
    """(a, b) of u's Beta, so that the mean confidence FLOOR + (1 - FLOOR) a / (a + b) is ``accuracy``."""
    if not FLOOR < accuracy < 1.0:
        raise ValueError(f"a calibrated detector's accuracy must lie in ({FLOOR}, 1), got {accuracy}")
    mean = (accuracy - FLOOR) / (1.0 - FLOOR)
    return CONCENTRATION * mean, CONCENTRATION * (1.0 - mean)


def calibrated_confidence(rng: np.random.Generator, right: bool, accuracy: float) -> float:
    """The top label's probability given whether it is right, so that P(right | c) = c.

    Given right, u's density is proportional to (FLOOR + (1 - FLOOR) u) Beta(a, b)(u), a mixture of
    Beta(a, b) and Beta(a + 1, b) (since u Beta(a, b) is proportional to Beta(a + 1, b)); given wrong,
    to (1 - u) Beta(a, b)(u), which is Beta(a, b + 1)."""
    a, b = confidence_prior(accuracy)
    mean = a / (a + b)
    plain = FLOOR / (FLOOR + (1.0 - FLOOR) * mean)  # the mixture's weight on Beta(a, b)
    if not right:
        u = rng.beta(a, b + 1.0)
    elif rng.random() < plain:
        u = rng.beta(a, b)
    else:
        u = rng.beta(a + 1.0, b)
    return FLOOR + (1.0 - FLOOR) * float(u)


def label_distribution(
    rng: np.random.Generator, truth: int, names: Sequence[str], confusion: np.ndarray, p_wrong: float
) -> dict[str, float]:
    """Three labels and their probabilities (module docstring); a label rounding to 0 is left out."""
    wrong = rng.random() < p_wrong
    place = rng.random()
    alike = rng.choice(len(names), size=3, replace=False, p=confusion[truth])
    share = rng.uniform(*RUNNER_UP_SHARE)
    top = float(np.round(calibrated_confidence(rng, not wrong, 1.0 - p_wrong), 3))
    if not wrong:
        ranked = [truth, alike[0], alike[1]]
    elif place < TRUE_RUNNER_UP:
        ranked = [alike[0], truth, alike[1]]
    elif place < TRUE_RUNNER_UP + TRUE_THIRD:
        ranked = [alike[0], alike[1], truth]
    else:
        ranked = list(alike)
    rest = 1.0 - top
    second = min(rest * share, top)
    probabilities = (top, second, rest - second)
    out: dict[str, float] = {}
    for k, p in zip(ranked, probabilities, strict=True):
        if round(p, 3) > 0:
            out[names[int(k)]] = round(p, 3)
    return out
