"""Belief updates: b'(x) proportional to b(x) Z(description | x) Z(response | x, question).

Both factors are likelihoods over objects. The response's comes from the question's observation model;
the description's is its grounding likelihood, mixed with the user-error rate so that a description that
fits nothing the robot believes in (a slip of the tongue, a misperceived colour) dents the belief
instead of erasing it. Normalisation and the floor that keeps every object possible live in
``seeask.probability``.
"""

from __future__ import annotations

import numpy as np

from seeask.probability import normalize


def description_likelihood(fit: np.ndarray, user_error: float) -> np.ndarray:
    """Z(d | x) from a grounding fit in [0, 1]: a user describes a non-target with rate ``user_error``."""
    return user_error + (1.0 - user_error) * np.clip(fit, 0.0, 1.0)


def update(belief: np.ndarray, *likelihoods: np.ndarray) -> np.ndarray:
    """Bayes' rule with any number of independent likelihood vectors."""
    posterior = np.asarray(belief, dtype=float).copy()
    for likelihood in likelihoods:
        posterior = posterior * likelihood
    return normalize(posterior)
