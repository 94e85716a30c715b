"""Grounding (paper, Section IV-B, Eq. 1-6): P(x | expression) over the objects of a scene.

P(x | e) is proportional to P(x) P(e_self | x) P(e_loc | x) P(e_rel | x): the self-referential part is the
scorer's match of the phrase ("blue cup" -> "cup" and colour blue), the location part where x lies, and
the relation part sums the landmark out, P(e_rel | x) = sum_y P(y | e_landmark) Rel(x, y). Superlatives
and ordinals rank the objects that fit the rest of the description; negation takes 1 - P of its factor;
"the black or the red one" takes the best-fitting reading.

Locations are relative, as people mean them: "the left cup" is the leftmost of the cups and "the upper
knife" the further up of the knives (ReCLIP's heuristics, ranking among the candidates of the head noun),
blended with the 3x3 grid over the workspace. Without a head noun ("the one on the right" in an answer)
the candidates are the objects under discussion, the ``context`` the agent passes.

All evidence beyond the head noun (colour, location, relation, rank) is soft, and softened in one place
(``_soften``): it is scaled so that the object of the named kind that fits it best keeps full weight,
and floored, so no term zeroes an object whose noun fits and no object of another kind can overtake the
best one of the kind the user named. Every factor is in [0, 1], so the unnormalised product is also the
likelihood of a description given the target, which is how answers' descriptions update the belief.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from seeask.errors import InstructionError
from seeask.language.expression import (
    ColorTerm,
    Entity,
    LocationTerm,
    RelationTerm,
    Superlative,
    parse_expression,
)
from seeask.language.nouns import default_matcher
from seeask.language.replies import word_forms
from seeask.perception.concepts import SceneConcepts, Viewpoint, between, extract_concepts
from seeask.perception.scorer import Scorer
from seeask.perception.simulated import SimulatedScorer
from seeask.perception.unnamed import unnamed_fit
from seeask.probability import normalize
from seeask.scene import Scene
from seeask.vocabulary import COLORS, RELATIONS, SHADE_SHIFT

NOTHING_MATCHES = 0.1  # best match below which a phrase names nothing in the scene
RANK_SOFTNESS = 0.03  # superlative comparisons soften over this fraction of the scene's extent
RANK_WEIGHT = 0.6  # a location word: this much ranking among the candidates, the rest the workspace grid
EVIDENCE_FLOOR = 0.02  # the least weight any term beyond the head noun leaves an object
NAMED_KIND = 0.5  # objects whose noun fit is at least this share of the best are of the kind named


class NothingMatchesError(InstructionError):
    """A phrase of the expression fits no object in the scene ("the stapler" on a table of cups)."""

    def __init__(self, message: str, phrase: str):
        super().__init__(message)
        self.phrase = phrase


class Grounder:
    """Grounds expressions in one scene through one scorer; concepts are computed once."""

    def __init__(
        self,
        scene: Scene,
        scorer: Scorer | None = None,
        viewpoint: Viewpoint = "robot",
        use_location: bool = True,
    ):
        self.scene = scene
        self.scorer = scorer if scorer is not None else SimulatedScorer(scene)
        self.viewpoint = viewpoint
        self.use_location = use_location  # False: the location part is dropped, as ReCLIP has none
        self.taught: dict[str, frozenset[int]] = {}  # words taught in the dialogue -> the objects named

    @cached_property
    def concepts(self) -> SceneConcepts:
        return extract_concepts(self.scene, self.scorer, self.viewpoint)

    def ground(self, text: str, context: np.ndarray | None = None) -> np.ndarray:
        """P(x | text) as a vector over objects."""
        return self.posterior(parse_expression(text), context=context)

    def posterior(
        self, entity: Entity, antecedent: int | None = None, context: np.ndarray | None = None
    ) -> np.ndarray:
        return normalize(self.scene.prior * self.likelihood(entity, antecedent, context))

    def likelihood(
        self, entity: Entity, antecedent: int | None = None, context: np.ndarray | None = None
    ) -> np.ndarray:
        """(N,) P(entity's description | x is meant).

        ``antecedent`` (an object index) resolves "it" and "the other one"; ``context`` (a vector over
        objects, e.g. the current belief) says which objects are under discussion, the candidates that
        "the one on the right" is ranked among.
        """
        kinds, evidences, missing = [], [], None
        for reading in (entity, *entity.alternatives):
            try:
                kind, evidence = self._reading(reading, antecedent, context)
            except NothingMatchesError as exc:  # "the mug or the stapler": the mug still counts
                missing = missing or exc
                continue
            kinds.append(kind)
            evidences.append(evidence)
        if not kinds:
            raise missing
        return np.max(_soften(np.array(evidences), np.array(kinds)), axis=0)

    def _reading(
        self, entity: Entity, antecedent: int | None, context: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(kind fit, evidence of the rest) of one reading, before softening."""
        c = self.concepts
        kind = self._kind_fit(entity, antecedent)
        evidence = np.ones(c.n)
        for term in entity.colors:
            evidence *= _maybe_not(self._color_fit(term), term.negated)
        if entity.excluded is not None:
            evidence *= 1.0 - self.scorer.match([entity.excluded])[0]
        if entity.phrase is None and not (entity.anaphor or entity.other) and context is not None:
            pool = np.asarray(context, dtype=float) / max(float(np.max(context)), 1e-12)
        else:
            pool = kind  # locations and ranks are among the objects of the kind named, or under discussion
        candidates = np.clip(pool * evidence, 0.0, 1.0)
        for term in entity.locations if self.use_location else ():
            evidence *= _maybe_not(self._location_fit(term, candidates), term.negated)
        for rel in entity.relations:
            evidence *= _maybe_not(self._relation_fit(rel, antecedent), rel.negated)
        for sup in entity.superlatives:
            evidence *= _maybe_not(
                self._rank_fit(sup, np.clip(pool * evidence, 0, 1), antecedent), sup.negated
            )
        return kind, evidence

    def _color_fit(self, term: ColorTerm) -> np.ndarray:
        """P(x has the colour): the hue, and for "light blue" or "navy" how far x leans to white or
        black beyond its hue (vocabulary.shaded): a light blue object fits "light blue" fully, a plain
        blue one half, a navy one hardly."""
        c = self.concepts
        fit = c.color_yes[:, COLORS.index(term.color)]
        if term.shade == 0 or term.color in ("white", "black", "gray"):
            return fit
        tone, opposite = ("white", "black") if term.shade > 0 else ("black", "white")
        lean = np.clip(c.color[:, [COLORS.index(tone), COLORS.index(opposite)]] / SHADE_SHIFT, 0.0, 1.0)
        return fit * (1.0 + lean[:, 0] - lean[:, 1]) / 2.0

    def _kind_fit(self, entity: Entity, antecedent: int | None) -> np.ndarray:
        """How well each object is of the kind the entity names (ones when it names none).

        "the other one" is another object of the antecedent's kind. "The other mug" with no object
        under discussion has nothing to contrast with, so it reads as "a mug" and the robot asks.
        """
        n = self.concepts.n
        phrase = entity.phrase
        if phrase is None and entity.other and antecedent is not None:
            phrase = self.scene.objects[antecedent].name
        fit = self._phrase_fit(phrase) if phrase is not None else np.ones(n)
        if (
            entity.anaphor or (entity.other and phrase is None and not entity.excluded)
        ) and antecedent is None:
            raise InstructionError("'it' or 'the other one' needs an object already under discussion")
        if antecedent is not None and (entity.anaphor or entity.other):
            is_it = np.arange(n) == antecedent
            fit = fit * (is_it if entity.anaphor else ~is_it)
        return fit

    def _phrase_fit(self, phrase: str) -> np.ndarray:
        """How well each object is what the phrase names: a word taught in the dialogue names its
        objects; a noun no label names may name an object of a kind no label names (unnamed_fit)."""
        fit = self.scorer.match([phrase])[0]
        taught = self.taught_fit(phrase)
        if taught is not None:
            return np.maximum(fit, taught)
        if fit.max() < NOTHING_MATCHES:
            unnamed = self.unnamed_fit(phrase)
            if unnamed is not None:
                return unnamed
            names = ", ".join(sorted({obj.name for obj in self.scene.objects}))
            raise NothingMatchesError(
                f"nothing in the scene looks like {phrase!r}; I can see: {names}", phrase
            )
        return fit

    def taught_fit(self, phrase: str) -> np.ndarray | None:
        """Ones on the objects a taught word of the phrase names ("the pencil", "pencils"); None when
        the phrase holds no taught word."""
        for word in word_forms(phrase):
            if word in self.taught:
                return np.isin(np.arange(len(self.scene)), list(self.taught[word])).astype(float)
        return None

    def unnamed_fit(self, phrase: str) -> np.ndarray | None:
        """The likelihood that an object no label names is the phrase's thing, when the phrase fits no
        label and some object may be such a thing; else None."""
        if self.taught_fit(phrase) is not None or self.scorer.match([phrase])[0].max() >= NOTHING_MATCHES:
            return None
        unnamed = unnamed_fit(self.scene, phrase, default_matcher())
        return unnamed if unnamed.max() >= NOTHING_MATCHES else None

    # -- location: rank among the candidates, blended with the workspace grid -----------------------

    def _location_fit(self, term: LocationTerm, candidates: np.ndarray) -> np.ndarray:
        rows, cols = term.rows, term.cols
        if self._mirrored(term.frame):
            rows = None if rows is None else frozenset(2 - r for r in rows)
            cols = None if cols is None else frozenset(2 - k for k in cols)
        if term.middle:  # "the middle one": the middle along the line the candidates are spread on
            along_x = self._spread_axis(candidates) == 0
            rows, cols = (None, frozenset([1])) if along_x else (frozenset([1]), None)
        mask = np.ones((3, 3))
        if rows is not None:
            mask *= np.isin(np.arange(3), list(rows))[:, None]
        if cols is not None:
            mask *= np.isin(np.arange(3), list(cols))[None, :]
        grid = np.einsum("nij,ij->n", self.concepts.cells, mask)
        rank = self._rank_among(rows, cols, candidates)
        return grid if rank is None else RANK_WEIGHT * rank + (1 - RANK_WEIGHT) * grid

    def _spread_axis(self, candidates: np.ndarray) -> int:
        """0 when the candidates spread more from left to right than from front to back, else 1."""
        x, y = self.concepts.planar[:, 0], self.concepts.planar[:, 1]
        return 0 if _spread(x, candidates) >= _spread(y, candidates) else 1

    def _rank_among(
        self, rows: frozenset[int] | None, cols: frozenset[int] | None, candidates: np.ndarray
    ) -> np.ndarray | None:
        """Where x stands among the candidates: the leftmost for "left", the centred one for "middle".

        None when the words rank nothing ("the corner"). Two extremes ("bottom-left") rank along the
        diagonal between them.
        """
        x, y = self.concepts.planar[:, 0], self.concepts.planar[:, 1]
        x_side = {frozenset([0]): -1, frozenset([2]): +1}.get(cols)
        y_side = {frozenset([0]): +1, frozenset([2]): -1}.get(rows)  # row 0 is the back: y grows away
        if x_side is not None and y_side is not None:
            diagonal = x_side * x / max(float(np.ptp(x)), 1e-9) + y_side * y / max(float(np.ptp(y)), 1e-9)
            return _extreme(diagonal, candidates)
        scores = []
        if x_side is not None:
            scores.append(_extreme(x_side * x, candidates))
        elif cols == frozenset([1]):
            scores.append(_centred(x, candidates))
        if y_side is not None:
            scores.append(_extreme(y_side * y, candidates))
        elif rows == frozenset([1]):
            scores.append(_centred(y, candidates))
        return np.prod(scores, axis=0) if scores else None

    def _mirrored(self, frame: str | None) -> bool:
        """True when a word is said from the robot's side while the scene is read from the user's."""
        return self.viewpoint == "user" and frame == "listener"

    # -- relations ----------------------------------------------------------------------------------

    def _relation_fit(self, rel: RelationTerm, antecedent: int | None) -> np.ndarray:
        """P(x stands in the relation to the landmark), the landmark summed out."""
        c = self.concepts
        try:
            landmark = self.posterior(rel.landmark, antecedent)
        except NothingMatchesError:
            if rel.kind in ("with", "has"):
                return np.ones(c.n)  # "the box with the handles": a part, not a group on the table
            if not rel.negated:
                raise
            return np.zeros(c.n)  # "the plate without a lid", no lid in sight: nothing is on any plate
        if rel.kind == "under" and rel.negated and rel.landmark.phrase is not None:
            # "the mug without a lid": no lid on it, and no lid as part of it (a lid its description has)
            carries = self.scorer.match([rel.landmark.phrase])[0]
            return 1.0 - (1.0 - self._on_top(rel, landmark)) * (1.0 - carries)
        if rel.kind == "beneath":
            return self._beneath(rel, landmark)
        if rel.kind == "between":
            second = landmark if rel.second is None else self.posterior(rel.second, antecedent)
            return between(c.planar, landmark, second)
        if rel.kind in ("near", "among", "with"):
            related = c.near
        elif rel.kind == "far":
            related = np.where(np.eye(c.n, dtype=bool), 0.0, 1.0 - c.near)
        elif rel.kind == "on":
            related = c.on
        elif rel.kind == "under":
            related = c.on.T
        elif rel.kind == "has":  # "the plate with the banana": the banana on it or beside it
            related = 1.0 - (1.0 - c.on.T) * (1.0 - c.near)
            member = landmark / max(float(landmark.max()), 1e-12)
            return 1.0 - np.prod(1.0 - related * member[None, :], axis=1)
        else:
            related = c.relation[:, :, RELATIONS.index(rel.kind)]
        if _names_anything(rel.landmark):  # "with something on it": any object will do, so noisy-or
            return 1.0 - np.prod(1.0 - related, axis=1)
        if rel.kind == "under":
            return self._on_top(rel, landmark)
        fit = related @ landmark
        if rel.landmark.other:  # "the mug right of the other mug": the landmark is not x itself
            fit = fit / np.maximum(1.0 - landmark, 1e-9)
        return np.clip(fit, 0.0, 1.0)

    def _beneath(self, rel: RelationTerm, landmark: np.ndarray) -> np.ndarray:
        """P(x is under the landmark): the landmark on x as far as the landmark rests on anything; as far
        as it rests on nothing ("the cup under the bowl" in a photo of a bowl behind a cup), below it in
        the image, as "below" reads."""
        c = self.concepts
        stacked = self._on_top(rel, landmark)
        rests = float(np.clip(landmark @ c.on.max(axis=1) / max(float(landmark.sum()), 1e-12), 0.0, 1.0))
        below = np.clip(c.relation[:, :, RELATIONS.index("front")] @ landmark, 0.0, 1.0)
        return stacked + (1.0 - rests) * (1.0 - stacked) * below

    def _on_top(self, rel: RelationTerm, landmark: np.ndarray) -> np.ndarray:
        """P(something the landmark names is on x): "with a banana on it" holds when any banana is."""
        related = self.concepts.on.T
        if _names_anything(rel.landmark):
            return 1.0 - np.prod(1.0 - related, axis=1)
        member = landmark / max(float(landmark.max()), 1e-12)
        return 1.0 - np.prod(1.0 - related * member[None, :], axis=1)

    # -- superlatives and ordinals ------------------------------------------------------------------

    def _rank_fit(self, sup: Superlative, candidates: np.ndarray, antecedent: int | None) -> np.ndarray:
        """P(x is the rank-th most extreme of the objects that fit the rest of the description)."""
        c = self.concepts
        sign = -sup.sign if self._mirrored(sup.frame) and sup.measure in ("x", "y") else sup.sign
        if sup.measure == "x":
            value = c.planar[:, 0]
        elif sup.measure == "y":
            value = c.planar[:, 1]
        elif sup.measure == "area":
            value = np.log(c.area)
        elif sup.measure == "height":
            value = np.log(self.scene.boxes[:, 3] - self.scene.boxes[:, 1])
        elif sup.measure == "light":  # how far x's colour leans to white rather than black
            value = c.color[:, COLORS.index("white")] - c.color[:, COLORS.index("black")]
        elif sup.measure == "edge":  # how far x is from the table's edge
            value = c.edge
        else:  # "near" a landmark: closeness to where the landmark probably is
            value = c.near @ self.posterior(sup.landmark, antecedent)
        return _extreme(sign * value, candidates, sup.rank)


def _names_anything(entity: Entity) -> bool:
    """ "something", "anything", "nothing": a landmark that is any object at all."""
    return (
        entity.generic
        and entity.phrase is None
        and not (
            entity.colors
            or entity.locations
            or entity.relations
            or entity.superlatives
            or entity.alternatives
        )
    )


def _maybe_not(p: np.ndarray, negated: bool) -> np.ndarray:
    return 1.0 - p if negated else p


def _soften(evidence: np.ndarray, kind: np.ndarray) -> np.ndarray:
    """The one place where evidence beyond the head noun is made soft: kind x softened evidence.

    ``kind`` and ``evidence`` are (R, N), one row per reading of a disjunction. The evidence is scaled so
    the best-fitting object of a named kind, over all readings, gets 1 (the description is taken to be
    true of one of them), clipped to 1, and floored at EVIDENCE_FLOOR. That object thus keeps its full
    noun fit, which no object of another kind (a fit under NAMED_KIND of the best) reaches.
    """
    named = kind >= NAMED_KIND * float(kind.max())
    best = float(evidence[named].max())
    relative = np.clip((evidence + 1e-9) / (best + 1e-9), 0.0, 1.0)  # the best of the kind gets exactly 1
    return kind * (EVIDENCE_FLOOR + (1.0 - EVIDENCE_FLOOR) * relative)


def _spread(value: np.ndarray, weights: np.ndarray) -> float:
    """Weighted standard deviation of ``value`` over the candidates."""
    w = np.clip(weights, 0.0, None) + 1e-12
    mean = float(np.average(value, weights=w))
    return float(np.sqrt(np.average((value - mean) ** 2, weights=w)))


def _beyond(value: np.ndarray) -> np.ndarray:
    """(x, y): soft P(y's value exceeds x's), over RANK_SOFTNESS of the spread; 0 on the diagonal."""
    spread = max(float(np.ptp(value)), 1e-9)
    beyond = 1.0 / (1.0 + np.exp(-(value[None, :] - value[:, None]) / (RANK_SOFTNESS * spread)))
    np.fill_diagonal(beyond, 0.0)
    return beyond


def _extreme(value: np.ndarray, candidates: np.ndarray, rank: int = 1) -> np.ndarray:
    """P(exactly rank - 1 of the candidates lie beyond x along ``value``): x is the rank-th most extreme."""
    return _poisson_binomial_at(_beyond(value) * np.clip(candidates, 0.0, 1.0)[None, :], rank - 1)


def _centred(value: np.ndarray, candidates: np.ndarray) -> np.ndarray:
    """1 when as many candidates lie on either side of x along ``value``, 0 at either end."""
    w = np.clip(candidates, 0.0, 1.0)
    beyond = _beyond(value)
    others = w.sum() - w
    share_beyond = np.where(others > 1e-9, beyond @ w / np.maximum(others, 1e-9), 0.5)
    return 1.0 - np.abs(2.0 * share_beyond - 1.0)


def _poisson_binomial_at(p: np.ndarray, k: int) -> np.ndarray:
    """For each row x: P(exactly k of the independent events p[x, :] happen)."""
    if k == 0:
        return np.prod(1.0 - p, axis=1)
    dist = np.zeros((p.shape[0], k + 1))
    dist[:, 0] = 1.0
    for y in range(p.shape[1]):
        q = p[:, y : y + 1]
        shifted = np.concatenate([np.zeros((p.shape[0], 1)), dist[:, :-1]], axis=1)
        dist = dist * (1 - q) + shifted * q
    return dist[:, k]


def ground(scene: Scene, text: str, scorer: Scorer | None = None, viewpoint: Viewpoint = "robot") -> dict:
    """P(object | text) for every object of ``scene``, as {object_id: probability} summing to 1."""
    probs = Grounder(scene, scorer, viewpoint).ground(text)
    return dict(zip(scene.ids, probs.tolist(), strict=True))
