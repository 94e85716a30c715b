"""The one interface between perception and everything after it.

A scorer belongs to one scene and answers, for texts and attribute values, how well they fit each of
the scene's objects. Grounding, concepts and the planner talk only to this interface and cannot tell
whether the numbers come from CLIP on pixels or from the simulated scorer on annotations.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Scorer(Protocol):
    """How well texts and attribute values fit each object of one scene (arrays indexed like objects)."""

    def match(self, texts: Sequence[str]) -> np.ndarray:
        """(T, N) probability that text t describes object n ("mug", "something to drink from").

        Absolute, not normalised over objects: a text that fits nothing in the scene scores low on
        every object, which is how grounding tells "the stapler" on a table of cups from "the cup".
        """
        ...

    def attribute_distribution(self, attribute: str, values: Sequence[str]) -> np.ndarray:
        """(N, V) categorical P(value | object) for one attribute; rows sum to 1 ("what colour?")."""
        ...

    def attribute_yes(self, attribute: str, values: Sequence[str]) -> np.ndarray:
        """(N, V) P(a person says yes to "is it <value>?" | object), each entry in (0, 1)."""
        ...
