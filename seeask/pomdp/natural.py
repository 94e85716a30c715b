"""Natural questions: the ones a person would not find odd to be asked now.

Two rules narrow the questions before every decision; the planner then searches only the rest, so it
stays exact over what it may ask.

* **Don't re-ask what the user said.** Everything the user has said about the target is kept as a
  ``Said``: the parts of the instruction and of every answer's description (colours, places, relations
  to landmarks), and every response to a question ("blue" to "What colour is it?", "no" to "Is it on the
  left?"). A question whose answer follows from what was said is ruled out: after "the blue one" no
  colour question; after "the cup left of the bowl" neither "Where is it relative to the bowl?" nor "Is it
  to the right of the bowl?"; after "the cup on the left" no "Where is it on the table?" unless the word
  left real doubt (a candidate straddles the edge of the place said), and no "Is it on the left?" or "Is
  it on the right?" (implied), while "Is it at the front?" still narrows "on the left" down.
* **A landmark is not a candidate.** "Where is it relative to the kettle?" is odd while the kettle may be
  the object meant; the robot then confirms it ("Do you mean the kettle?") or points. A relational
  question is ruled out while its landmark's belief is at least ``candidate_belief``. (Landmarks are
  also named so that the name singles them out: see ``referring``.)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from seeask.errors import InstructionError
from seeask.language.expression import Entity
from seeask.pomdp.questions import YES_NO, Question
from seeask.vocabulary import COLORS, REGIONS, RELATIONS

SAME_LANDMARK = 0.5  # a spoken landmark is taken to be object y when its grounding puts this much on y
DOUBT = (0.2, 0.8)  # a candidate that fits a said place between these leaves real doubt about it
OPPOSITE = {"left": "right", "right": "left", "front": "behind", "behind": "front"}
LOCATED_BY = frozenset({"x", "y"})  # superlative measures that say where the target is ("the leftmost")


def _region_mask(cells: Sequence[tuple[int, int]]) -> np.ndarray:
    mask = np.zeros((3, 3), dtype=bool)
    for row, col in cells:
        mask[row, col] = True
    return mask


REGION_MASKS: dict[str, np.ndarray] = {name: _region_mask(cells) for name, (_, cells) in REGIONS.items()}


@dataclass
class Said:
    """What the user has said about the target so far in this dialogue."""

    colors: set[str] = field(default_factory=set)  # "the blue one", "blue" to "What colour is it?"
    not_colors: set[str] = field(default_factory=set)  # "not the blue one", "no" to "Is it blue?"
    places: list[np.ndarray] = field(default_factory=list)  # (3, 3) masks of the cells said of it
    not_places: list[np.ndarray] = field(default_factory=list)
    located: bool = False  # some place was said: a region, or a ranking such as "the leftmost"
    relations: list[tuple[str, np.ndarray, bool]] = field(default_factory=list)  # kind, P(landmark), negated

    # -- hearing --------------------------------------------------------------------------------------

    def hear(self, entity: Entity, landmark: Callable[[Entity], np.ndarray]) -> None:
        """Record the parts of a description of the target; ``landmark`` grounds a landmark's entity.

        A disjunction ("the black or the red one") says only what all its readings say: a colour
        question still has something to settle there.
        """
        alternatives = entity.alternatives
        if not alternatives:
            self._hear_one(entity, landmark)
            return
        readings = []
        for reading in [entity, *alternatives]:
            said = Said()
            said._hear_one(reading, landmark)
            readings.append(said)
        self._keep_common(readings)

    def _hear_one(self, entity: Entity, landmark: Callable[[Entity], np.ndarray]) -> None:
        for term in entity.colors:
            (self.not_colors if term.negated else self.colors).add(term.color)
        for loc in entity.locations:
            mask = np.zeros((3, 3), dtype=bool)
            mask[np.ix_(_axis(loc.rows), _axis(loc.cols))] = True
            if loc.negated:
                self.not_places.append(mask)
            else:
                self.places.append(mask)
                self.located = True
        self.located |= any(s.measure in LOCATED_BY and not s.negated for s in entity.superlatives)
        for rel in entity.relations:
            for spoken in (rel.landmark, rel.second):  # "between the X and the Y"
                if spoken is None:
                    continue
                try:
                    where = landmark(spoken)
                except InstructionError:  # a landmark nothing fits tells nothing about the questions
                    continue
                self.relations.append((rel.kind, np.asarray(where, dtype=float), rel.negated))

    def _keep_common(self, readings: list[Said]) -> None:
        """Add what every one of ``readings`` says."""
        self.colors |= set.intersection(*(r.colors for r in readings))
        self.not_colors |= set.intersection(*(r.not_colors for r in readings))
        self.located |= all(r.located for r in readings)
        first, rest = readings[0], readings[1:]
        for name, key in (("places", _mask_key), ("not_places", _mask_key), ("relations", _relation_key)):
            keys_of_rest = [{key(item) for item in getattr(r, name)} for r in rest]
            common = [item for item in getattr(first, name) if all(key(item) in k for k in keys_of_rest)]
            getattr(self, name).extend(common)

    def hear_response(self, question: Question, response: str | None, n: int) -> None:
        """Record the response to ``question`` (an option, "yes" or "no"); ``n`` objects in the scene."""
        kind, yes = question.kind, response == YES_NO[0]
        if response is None or (question.outcomes == YES_NO and response not in YES_NO):
            return
        if kind == "what_color" and response in COLORS:
            self.colors.add(response)
        elif kind == "is_color":
            (self.colors if yes else self.not_colors).add(question.color)
        elif kind == "where" and response in REGION_MASKS:
            self.places.append(REGION_MASKS[response])
            self.located = True
        elif kind == "is_location":
            (self.places if yes else self.not_places).append(REGION_MASKS[question.region])
            self.located |= yes
        elif kind in ("where_relative", "is_relative"):
            landmark = np.eye(n)[question.reference]
            if kind == "where_relative" and response in RELATIONS:
                self.relations.append((response, landmark, False))
            elif kind == "is_relative":
                self.relations.append((question.relation, landmark, not yes))

    # -- what it rules out ----------------------------------------------------------------------------

    def answers(self, question: Question, belief: np.ndarray, cells: np.ndarray, candidate: float) -> bool:
        """Whether what was said already answers ``question`` (so asking it would re-ask the user)."""
        kind = question.kind
        if kind == "what_color":
            return bool(self.colors)
        if kind == "is_color":
            return bool(self.colors) or question.color in self.not_colors
        if kind == "where":
            return self.located and not self._doubt(belief, cells, candidate)
        if kind == "is_location":
            region = REGION_MASKS[question.region]
            implied = any(not (m & ~region).any() or not (m & region).any() for m in self.places)
            denied = any(not (region & ~m).any() for m in self.not_places)
            return implied or denied
        if kind in ("where_relative", "is_relative"):
            y = question.reference
            for rel_kind, landmark, negated in self.relations:
                if landmark[y] < SAME_LANDMARK:
                    continue
                if kind == "where_relative" and not negated:
                    return True
                opposite = not negated and OPPOSITE.get(rel_kind) == question.relation
                if kind == "is_relative" and (rel_kind == question.relation or opposite):
                    return True
        return False

    def _doubt(self, belief: np.ndarray, cells: np.ndarray, candidate: float) -> bool:
        """A place said fits some candidate only partly: it did not settle where the target is."""
        candidates = belief >= candidate
        for mask in self.places:
            fit = (cells[candidates] * mask).sum(axis=(1, 2))
            if np.any((fit > DOUBT[0]) & (fit < DOUBT[1])):
                return True
        return False


def _mask_key(mask: np.ndarray) -> bytes:
    return mask.tobytes()


def _relation_key(relation: tuple[str, np.ndarray, bool]) -> tuple[str, int, bool]:
    kind, landmark, negated = relation
    return kind, int(np.argmax(landmark)), negated


def _axis(indices: frozenset[int] | None) -> list[int]:
    return [0, 1, 2] if indices is None else sorted(indices)


def ruled_out(
    questions: Sequence[Question], belief: np.ndarray, said: Said, cells: np.ndarray, candidate: float
) -> list[int]:
    """Indices of the questions that would be odd to ask now (see the module docstring)."""
    out = []
    for i, q in enumerate(questions):
        landmark_is_candidate = q.reference is not None and belief[q.reference] >= candidate
        if landmark_is_candidate or said.answers(q, belief, cells, candidate):
            out.append(i)
    return out
