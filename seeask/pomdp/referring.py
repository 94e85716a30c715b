"""Referring expressions: how the robot names an object in a question ("the red mug on the left").

Start from the object's name and add at most three attributives (its colour, its location on the table, a
relation to a landmark), one at a time, each time the one that most raises the share of the listener's
belief that falls on the object. Stop once the object is singled out or nothing helps. The expression
keeps its likelihood over all objects (how well each object fits it), which is exactly the observation
model of a "Do you mean ...?" question: a listener whose target fits the words says yes.

Landmarks (the bowl of "Where is it relative to the bowl?") get the plainest name that singles them out
for a listener: each candidate name ("the bowl", "the white bowl", "the bowl on the left", ...) is
grounded by the grounder itself, and the first that puts at least ``UNIQUE_LANDMARK`` of the belief on
the object is used. An object no short name singles out is never a landmark: a person could not tell
which one was meant.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from seeask.errors import InstructionError
from seeask.grounding import Grounder
from seeask.language.expression import Entity, parse_expression
from seeask.vocabulary import COLORS, REGIONS, RELATION_PHRASES, RELATIONS

MAX_ATTRIBUTIVES = 3
SINGLED_OUT = 0.95  # share of belief on the object at which no more words are needed
MIN_GAIN = 0.01  # an attributive must raise the share at least this much to be said
CONFIDENT = 0.6  # a colour, region or direction is only said of an object when this probable
UNIQUE_LANDMARK = 0.8  # share of the grounding of its name that must fall on a landmark
SIDES_FIRST = ("left", "right", "back", "front")  # "on the left" is plainer than "at the back on the left"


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
    """Names every object of a scene; computed once per scene from the grounder's concepts and scorer."""

    def __init__(self, grounder: Grounder, relations: bool = True):
        self.grounder = grounder
        self.scene = grounder.scene
        self.concepts = grounder.concepts
        self.relations = relations  # False: name objects by colour and place only
        names = [obj.name for obj in self.scene.objects]
        unique_names = list(dict.fromkeys(names))
        name_fit = grounder.scorer.match(unique_names)
        self._name_fit = np.stack([name_fit[unique_names.index(name)] for name in names])  # (N, N)
        self._names = names
        self.landmarks = self._landmark_names()
        self._described: dict[int, ReferringExpression] = {}

    def _landmark_names(self) -> dict[int, tuple[str, np.ndarray]]:
        """Objects a question can use as landmarks: index -> (name, the grounding of that name)."""
        out = {}
        for y in range(len(self.scene)):
            for text in self._short_names(y):
                try:
                    grounded = self.grounder.posterior(_parsed(text))
                except InstructionError:  # a name the parser cannot read is no use to a listener
                    continue
                if grounded[y] >= UNIQUE_LANDMARK:
                    out[y] = (text, grounded)
                    break
        return out

    def _short_names(self, y: int) -> list[str]:
        """Names of object ``y`` from the plainest up: its kind, then with its colour and/or its place."""
        c = self.concepts
        name = self._names[y]
        color = int(np.argmax(c.color[y]))
        colored = [f"{COLORS[color]} {name}"] if c.color[y, color] >= CONFIDENT else []
        region_names = sorted(REGIONS, key=lambda r: r not in SIDES_FIRST)
        places = [REGIONS[r][0] for r in region_names if c.regions[y, list(REGIONS).index(r)] >= CONFIDENT][
            :1
        ]
        placed = [f"{name} {p}" for p in places] + [f"{k} {p}" for k in colored for p in places]
        texts = [name, *colored, *placed]
        return [f"the {t}" for t in texts]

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
        for y, (name, landmark) in self.landmarks.items():
            if y == target:
                continue
            d = int(np.argmax(c.relation[target, y, : len(RELATIONS)]))
            if c.relation[target, y, d] >= CONFIDENT:
                out.append(
                    _Attributive(
                        "relation", f"{RELATION_PHRASES[RELATIONS[d]]} {name}", c.relation[:, :, d] @ landmark
                    )
                )
        return out


@lru_cache(maxsize=4096)
def _parsed(text: str) -> Entity:
    """A landmark name, parsed once per process (names such as "the red cup" recur across scenes).

    The grounder only reads the entity, so sharing one parse is safe.
    """
    return parse_expression(text)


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
