"""Repairs of the dialogue: questions it calls for before any planning, and replies that are not answers.

* **Questions called for.** After "the bear" read as its kin, the first question asks about the kin
  ("Do you mean the toy?"); while a word is being learned, the robot points at the likeliest objects not
  pointed at yet ("Is it this one?"). ``called_for`` picks them; the planner decides everything else.
* **A detection that is not there.** "I don't see that" to "Where is it relative to the purple bottle?":
  the bottle was a false detection. It is lowered as the target (``lowered``) and no later question
  leans on it (``leaning_on``): none relative to it, none about it, and no "Do you mean ...?" whose words
  place an object by it.
* **A colour nothing has.** "purple" when no candidate looks purple: the robot says so
  (``unseen_colours``) and goes on.
* **Words not followed.** "I didn't get 'long'.": words of an instruction or an answer that gave no
  evidence (``not_followed``), said back so the person knows what counted.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

import numpy as np

from seeask.language.expression import Entity
from seeask.pomdp.questions import Question
from seeask.pomdp.referring import ReferringExpressionGenerator
from seeask.vocabulary import COLORS

LOOKS_LIKE = 0.2  # P(yes) to "is it <colour>?" from which an object looks that colour to the robot
LEARNING_FLOOR = 0.01  # while learning a word, the robot points at objects at least this likely


def called_for(
    questions: Sequence[Question],
    asked: Collection[int],
    belief: np.ndarray,
    kin: int | None,
    learning: bool,
) -> int | None:
    """The index of the question the dialogue calls for now (the module says which), else None."""
    if kin is not None and not asked:
        return _about(questions, asked, kin, ("do_you_mean", "point"))
    if not learning:
        return None
    for x in np.argsort(-belief, kind="stable"):
        if belief[x] < LEARNING_FLOOR:
            break
        index = _about(questions, asked, int(x), ("point", "do_you_mean"))
        if index is not None:
            return index
    return None


def lowered(n: int, detections: Collection[int], user_error: float) -> np.ndarray:
    """(N,) the likelihood that lowers detections said not to be there: ``user_error`` on each."""
    return np.where(np.isin(np.arange(n), list(detections)), user_error, 1.0)


def leaning_on(
    questions: Sequence[Question], referring: ReferringExpressionGenerator, detections: Collection[int]
) -> set[int]:
    """Indices of the questions that name one of ``detections``, as landmark or as the object asked
    about, or that place the object asked about by one ("Do you mean the cup left of the bottle?")."""
    names = [referring.landmarks[y][0] for y in detections if y in referring.landmarks]
    out = set()
    for i, q in enumerate(questions):
        if q.reference in detections or q.target in detections:
            out.add(i)
        elif q.kind == "do_you_mean" and q.target is not None:
            words = referring.describe(q.target).attributives
            if any(w.endswith(f" {name}") for w in words for name in names):
                out.add(i)
    return out


def unseen_colours(
    said: Sequence[str], color_yes: np.ndarray, belief: np.ndarray, candidate: float
) -> list[str]:
    """ "None of them looks purple to me." for each colour said that no candidate looks: the
    candidates are the objects at least ``candidate`` likely (the likeliest one at least)."""
    candidates = belief >= min(candidate, float(belief.max()))
    return [
        f"None of them looks {c} to me."
        for c in dict.fromkeys(said)
        if float(color_yes[candidates, COLORS.index(c)].max()) < LOOKS_LIKE
    ]


def _about(
    questions: Sequence[Question], asked: Collection[int], x: int, kinds: tuple[str, ...]
) -> int | None:
    """The first question not asked yet of the given kinds, in order, that names object ``x``."""
    for kind in kinds:
        for i, q in enumerate(questions):
            if q.kind == kind and q.target == x and i not in asked:
                return i
    return None


def not_followed(entity: Entity | None) -> list[str]:
    """ "I didn't get 'parallel to'." for each part of ``entity`` that the grounding left out."""
    ignored = entity.ignored if entity is not None else []
    return [f"I didn't get {' '.join(p.split())!r}." for p in dict.fromkeys(ignored) if p.strip()]
