"""Referring expressions: how the robot names an object in a question ("the red mug on the left").

Candidate descriptions are tried from the plainest up: the object's name, then one attributive (its
colour, its place on the table, where it stands among the objects of its kind - "the cup furthest to the
left", "the middle cup" -, a relation to a landmark of another kind, an ordinal), then two. Each is
checked the way a listener would take it: grounded by the grounder over the whole scene, and said only
when that grounding puts at least ``SINGLED_OUT`` on the object. So "the cup on the right" is never said
of two cups of a row: the middle one is "the middle cup". When nothing short singles the object out,
the candidate that comes closest is said. The expression keeps its likelihood over all objects (how well
each object fits the words), which is exactly the observation model of a "Do you mean ...?" question: a
listener whose target fits the words says yes.

Landmarks (the bowl of "Where is it relative to the bowl?") get the plainest name that singles them out
in the same way: the first of "the bowl", "the white bowl", "the bowl on the left", ... whose grounding
puts at least ``UNIQUE_LANDMARK`` of the belief on the object. An object no short name singles out is
never a landmark: a person could not tell which one was meant. A description never uses a landmark of
its own object's kind ("the spoon to the right of the spoon on the left"): it ranks among the kind
instead ("the second spoon from the left").
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from seeask.errors import InstructionError
from seeask.grounding import Grounder
from seeask.language.expression import Entity, parse_expression
from seeask.vocabulary import COLORS, REGIONS, RELATION_PHRASES, RELATIONS

MAX_ATTRIBUTIVES = 2  # words added to the name: "the red cup on the left", never a longer chain
MAX_TRIALS = 60  # candidate descriptions grounded per object before the closest is taken
SINGLED_OUT = 0.8  # share of the grounding of its words that must fall on the object described
CONFIDENT = 0.6  # a colour, region or direction is only said of an object when this probable
UNIQUE_LANDMARK = 0.8  # share of the grounding of its name that must fall on a landmark
SIDES_FIRST = ("left", "right", "back", "front")  # "on the left" is plainer than "at the back on the left"
# where an object stands among its kind: (words, axis of the table plane, sign of the extreme)
EXTREMES = (
    ("furthest to the left", 0, -1),
    ("furthest to the right", 0, +1),
    ("nearest the front", 1, -1),
    ("furthest back", 1, +1),
)
COUNTED_FROM = (("the left", 0, -1), ("the right", 0, +1), ("the front", 1, -1), ("the back", 1, +1))
ORDINAL_WORDS = {2: "second", 3: "third", 4: "fourth"}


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
    kind: str  # color | location | rank | relation
    words: str
    before: bool = False  # said before the name ("the red cup", "the middle cup"), else after it


class ReferringExpressionGenerator:
    """Names every object of a scene; each name is built once, on first use, and checked by grounding."""

    def __init__(self, grounder: Grounder, relations: bool = True):
        self.grounder = grounder
        self.scene = grounder.scene
        self.concepts = grounder.concepts
        self.relations = relations  # False: name objects by colour and place only
        self._names = [obj.name for obj in self.scene.objects]
        self.landmarks = self._landmark_names()
        self._described: dict[int, ReferringExpression] = {}

    def _landmark_names(self) -> dict[int, tuple[str, np.ndarray]]:
        """Objects a question can use as landmarks: index -> (name, the grounding of that name)."""
        out = {}
        for y in range(len(self.scene)):
            for text in self._short_names(y):
                grounded = self._grounding(text)
                if grounded is not None and grounded[1][y] >= UNIQUE_LANDMARK:
                    out[y] = (text, grounded[1])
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
        """The plainest candidate whose grounding singles ``target`` out, else the one closest to it."""
        best: tuple[float, ReferringExpression] | None = None
        for chosen in self._candidates(target):
            text = _render(self._names[target], chosen)
            grounded = self._grounding(text)
            if grounded is None:
                continue
            fit, posterior = grounded
            expression = ReferringExpression(target, text, fit, tuple(a.words for a in chosen))
            if posterior[target] >= SINGLED_OUT:
                return expression
            if best is None or posterior[target] > best[0]:
                best = (float(posterior[target]), expression)
        if best is None:  # the grounder reads none of them (its scorer finds nothing like the name)
            name = self._names[target]
            fit = np.clip(self.grounder.scorer.match([name])[0], 0.0, 1.0)
            return ReferringExpression(target, f"the {name}", fit)
        return best[1]

    def _grounding(self, text: str) -> tuple[np.ndarray, np.ndarray] | None:
        """(likelihood, posterior) of words over the scene, as the grounder reads them; None when it
        cannot read them."""
        try:
            fit = self.grounder.likelihood(_parsed(text))
        except InstructionError:
            return None
        posterior = self.scene.prior * fit
        return fit, posterior / posterior.sum()

    def _candidates(self, target: int):
        """Sets of attributives, the plainest first: none, one of each kind in turn, then pairs."""
        single = self._attributives(target)
        yield ()
        tried = 1
        for a in single:
            yield (a,)
            tried += 1
        for i, a in enumerate(single):
            for b in single[i + 1 :]:
                if tried >= MAX_TRIALS:
                    return
                if a.kind != b.kind and {a.kind, b.kind} != {"rank", "relation"}:
                    yield (a, b)
                    tried += 1

    def _attributives(self, target: int) -> list[_Attributive]:
        """What may be said of ``target``, the plainest kinds first: colour, place, place among its kind,
        a landmark of another kind, an ordinal."""
        c = self.concepts
        out = []
        color = int(np.argmax(c.color[target]))
        if c.color[target, color] >= CONFIDENT:
            out.append(_Attributive("color", COLORS[color], before=True))
        for r in sorted(range(len(REGIONS)), key=lambda r: list(REGIONS)[r] not in SIDES_FIRST):
            if c.regions[target, r] >= CONFIDENT:
                out.append(_Attributive("location", list(REGIONS.values())[r][0]))
        peers = self._peer_sets(target)
        ranks, ordinals = [], []
        for words, axis, sign in EXTREMES:
            if any(_place_among(target, peer, c.planar[:, axis] * sign) == 1 for peer in peers):
                ranks.append(_Attributive("rank", words))
        if any(len(peer) % 2 == 1 and len(peer) >= 3 and self._is_middle(target, peer) for peer in peers):
            ranks.append(_Attributive("rank", "middle", before=True))
        for side, axis, sign in COUNTED_FROM:
            for place in sorted({_place_among(target, peer, c.planar[:, axis] * sign) for peer in peers}):
                if place in ORDINAL_WORDS:
                    ordinals.append(_Attributive("rank", f"{ORDINAL_WORDS[place]} from {side}"))
        out += ranks
        if self.relations:
            out += self._relations(target)
        return out + ordinals

    def _peer_sets(self, target: int) -> list[list[int]]:
        """The objects ``target`` is told apart from: those of its name, and of its name and colour."""
        c = self.concepts
        same = [y for y, name in enumerate(self._names) if name == self._names[target]]
        color = np.argmax(c.color, axis=1)
        same_color = [y for y in same if color[y] == color[target]]
        return [p for p in (same, same_color) if len(p) > 1]

    def _is_middle(self, target: int, peer: list[int]) -> bool:
        planar = self.concepts.planar[peer]
        axis = int(np.argmax(np.ptp(planar, axis=0)))
        return _place_among(target, peer, self.concepts.planar[:, axis]) == (len(peer) + 1) // 2

    def _relations(self, target: int) -> list[_Attributive]:
        """Relations to landmarks of another kind: the nearest such landmark, then directions."""
        c = self.concepts
        near, directions = [], []
        same = [y for y, name in enumerate(self._names) if name == self._names[target]]
        for y, (name, _) in self.landmarks.items():
            if self._names[y] == self._names[target]:
                continue  # "the spoon right of the spoon on the left" is no help to a listener
            if (
                len(same) > 1
                and _place_among(target, same, -np.linalg.norm(c.planar - c.planar[y], axis=1)) == 1
            ):
                near.append(_Attributive("relation", f"nearest {name}"))
            d = int(np.argmax(c.relation[target, y, : len(RELATIONS)]))
            if c.relation[target, y, d] >= CONFIDENT:
                directions.append(_Attributive("relation", f"{RELATION_PHRASES[RELATIONS[d]]} {name}"))
        return near + directions


def _place_among(target: int, peer: list[int], value: np.ndarray) -> int:
    """1 when ``target`` has the largest value among ``peer``, 2 for the second largest, and so on."""
    return 1 + int(np.sum(value[peer] > value[target]))


@lru_cache(maxsize=4096)
def _parsed(text: str) -> Entity:
    """A landmark name, parsed once per process (names such as "the red cup" recur across scenes).

    The grounder only reads the entity, so sharing one parse is safe.
    """
    return parse_expression(text)


def _render(name: str, chosen: tuple[_Attributive, ...]) -> str:
    """ "the middle red cup", "the red cup on the left", "the second cup from the left"."""
    before, after = [], []
    for a in sorted(chosen, key=lambda a: a.kind != "rank"):
        if a.before:
            before.append(a.words)
        elif a.kind == "rank" and a.words.split()[0] in ORDINAL_WORDS.values():
            ordinal, counted_from = a.words.split(" ", 1)  # "second from the left"
            before.append(ordinal)
            after.append(counted_from)
        else:
            after.append(a.words)
    return " ".join(["the", *before, name, *after])
