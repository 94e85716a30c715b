"""Referring expressions: how the robot names an object in a question ("the red mug on the left").

Start from the object's name and add at most three attributives (its colour, its location on the table, a
relation to a landmark), one at a time, each time the one that most raises the share of the listener's
belief that falls on the object. Stop once the object is singled out or nothing helps. The expression
keeps its likelihood over all objects (how well each object fits it), which is exactly the observation
model of a "Do you mean ...?" question: a listener whose target fits the words says yes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from seeask.perception.concepts import SceneConcepts
from seeask.perception.scorer import Scorer
from seeask.scene import Scene
from seeask.vocabulary import COLORS, REGIONS, RELATION_PHRASES, RELATIONS

MAX_ATTRIBUTIVES = 3
SINGLED_OUT = 0.95  # share of belief on the object at which no more words are needed
MIN_GAIN = 0.01  # an attributive must raise the share at least this much to be said
CONFIDENT = 0.6  # a colour, region or direction is only said of an object when this probable
NAMEABLE = 0.6  # a landmark must be this singled out by its own short name


@dataclass(frozen=True)
class ReferringExpression:
    target: int
    text: str  # "the red mug on the left"
    fit: np.ndarray  # (N,) how well each object fits the words, each in [0, 1]
    attributives: tuple[str, ...] = ()  # the words added to the name: ("red", "on the left")

    @property
    def share(self) -> float:
        """Fraction of a uniform listener's belief the words put on the target."""
        return float(self.fit[self.target] / self.fit.sum())


@dataclass(frozen=True)
class _Attributive:
    kind: str  # color | location | relation
    words: str
    fit: np.ndarray


class ReferringExpressionGenerator:
    """Names every object of a scene; computed once per scene from its concepts and scorer."""

    def __init__(self, scene: Scene, concepts: SceneConcepts, scorer: Scorer, relations: bool = True):
        self.scene = scene
        self.concepts = concepts
        self.relations = relations  # False: name objects by colour and place only
        names = [obj.name for obj in scene.objects]
        unique_names = list(dict.fromkeys(names))
        name_fit = scorer.match(unique_names)
        self._name_fit = np.stack([name_fit[unique_names.index(name)] for name in names])  # (N, N)
        self._names = names
        self.landmarks = self._short_names()
        self._described: dict[int, ReferringExpression] = {}

    def _short_names(self) -> dict[int, tuple[str, np.ndarray]]:
        """Objects a question can use as landmarks: index -> (short name, fit), e.g. "the bowl"."""
        c = self.concepts
        out = {}
        for y in range(len(self.scene)):
            fit = self._name_fit[y]
            text = f"the {self._names[y]}"
            if fit[y] / fit.sum() < NAMEABLE:
                color = int(np.argmax(c.color[y]))
                if c.color[y, color] >= CONFIDENT:
                    fit = fit * c.color_yes[:, color]
                    text = f"the {COLORS[color]} {self._names[y]}"
            if fit[y] / fit.sum() >= NAMEABLE:
                out[y] = (text, fit)
        return out

    def describe(self, target: int) -> ReferringExpression:
        """The referring expression of object ``target``, built once (questions and the grasp share it)."""
        if target not in self._described:
            self._described[target] = self._build(target)
        return self._described[target]

    def _build(self, target: int) -> ReferringExpression:
        fit = self._name_fit[target].copy()
        chosen: list[_Attributive] = []
        candidates = self._attributives(target)
        for _ in range(MAX_ATTRIBUTIVES):
            share = fit[target] / fit.sum()
            if share >= SINGLED_OUT or not candidates:
                break
            trial = fit[None, :] * np.stack([a.fit for a in candidates])
            shares = trial[:, target] / trial.sum(axis=1)
            enough = np.flatnonzero(shares >= SINGLED_OUT)
            # when several words would single it out, say the plainest (colour, then place, then relation)
            best = int(enough[0]) if len(enough) else int(np.argmax(shares))
            if shares[best] < share + MIN_GAIN:
                break
            fit = trial[best]
            picked = candidates[best]
            chosen.append(picked)
            candidates = [a for a in candidates if a.kind != picked.kind]
        return ReferringExpression(
            target, _render(self._names[target], chosen), fit, tuple(a.words for a in chosen)
        )

    def _attributives(self, target: int) -> list[_Attributive]:
        c = self.concepts
        out = []
        color = int(np.argmax(c.color[target]))
        if c.color[target, color] >= CONFIDENT:
            out.append(_Attributive("color", COLORS[color], c.color_yes[:, color]))
        for r, (phrase, _) in enumerate(REGIONS.values()):
            if c.regions[target, r] >= CONFIDENT:
                out.append(_Attributive("location", phrase, c.regions[:, r]))
        if not self.relations:
            return out
        for y, (name, landmark_fit) in self.landmarks.items():
            if y == target:
                continue
            d = int(np.argmax(c.relation[target, y, : len(RELATIONS)]))
            if c.relation[target, y, d] >= CONFIDENT:
                landmark = landmark_fit / landmark_fit.sum()
                out.append(
                    _Attributive(
                        "relation", f"{RELATION_PHRASES[RELATIONS[d]]} {name}", c.relation[:, :, d] @ landmark
                    )
                )
        return out


def _render(name: str, chosen: list[_Attributive]) -> str:
    by_kind = {a.kind: a.words for a in chosen}
    words = ["the"]
    if "color" in by_kind:
        words.append(by_kind["color"])
    words.append(name)
    if "location" in by_kind:
        words.append(by_kind["location"])
    if "relation" in by_kind:
        words.append(by_kind["relation"])
    return " ".join(words)
