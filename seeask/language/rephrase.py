"""A question said again, when the user asks "what?" or "which one?".

The original words come first, so a listener who half heard them recognises the question, then what makes
it easier to answer: the object's colour and place for "Do you mean ...?" and pointing, the likeliest
colours for "What colour is it?", the options for the "where" questions, "yes or no" for the others.
"""

from __future__ import annotations

import numpy as np

from seeask.perception.concepts import SceneConcepts
from seeask.pomdp.questions import Question
from seeask.pomdp.referring import ReferringExpressionGenerator
from seeask.scene import Scene
from seeask.vocabulary import CELL_REGIONS, COLORS, REGIONS

SAY_COLOUR = 0.6  # an object's colour is said only when perception is this sure of it


def rephrase(
    question: Question,
    scene: Scene,
    concepts: SceneConcepts,
    referring: ReferringExpressionGenerator,
    belief: np.ndarray,
) -> str:
    """The words of ``question`` once more, with help for answering it."""
    asked = question.text.rstrip("?")
    if question.target is not None:
        x = question.target
        color = COLORS[int(np.argmax(concepts.color[x]))] if concepts.color[x].max() >= SAY_COLOUR else ""
        place = REGIONS[CELL_REGIONS[int(np.argmax(concepts.regions[x, : len(CELL_REGIONS)]))]][0]
        if question.kind == "point":
            text = f"{asked}, the {color} {scene.objects[x].name} {place}?"
        else:
            text = f"{asked}, the {'' if color in asked else color} one {place}? Yes or no?"
        return " ".join(text.split())
    if question.kind == "what_color":
        likely = [COLORS[k] for k in np.argsort(-(belief @ concepts.color))[:3]]
        return f"{asked}: {', '.join(likely[:-1])} or {likely[-1]}, or another colour?"
    if question.kind == "where":
        return f"{asked}: left, right, at the back, at the front, or in the middle?"
    if question.kind == "where_relative":
        landmark = referring.landmarks[question.reference][0]
        return f"{asked}: to its left, to its right, in front of it, behind it, or is it {landmark} itself?"
    return f"{question.text} Yes or no?"
