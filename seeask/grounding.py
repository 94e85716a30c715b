"""Grounding (paper, Section IV-B, Eq. 1-6): P(x | expression) over the objects of a scene.

P(x | e) is proportional to P(x) P(e_self | x) P(e_loc | x) P(e_rel | x): the self-referential part is the
scorer's match of the phrase ("blue cup" -> "cup" and colour blue), the location part the object's soft
grid cells, and the relation part sums the landmark out, P(e_rel | x) = sum_y P(y | e_landmark) Rel(x, y).
Every factor is an absolute probability in [0, 1], so the unnormalised product is also the likelihood of a
description given the target, which is how answers' descriptions update the belief. Superlatives and
ordinals rank the objects that fit the rest of the description; negation takes 1 - P of its factor.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from seeask.errors import InstructionError
from seeask.language.expression import Entity, LocationTerm, Superlative, parse_expression
from seeask.perception.concepts import SceneConcepts, Viewpoint, extract_concepts
from seeask.perception.scorer import Scorer
from seeask.perception.simulated import SimulatedScorer
from seeask.probability import normalize
from seeask.scene import Scene
from seeask.vocabulary import COLORS, RELATIONS

NOTHING_MATCHES = 0.1  # best match below which a phrase names nothing in the scene
RANK_SOFTNESS = 0.03  # superlative comparisons soften over this fraction of the scene's extent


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

    @cached_property
    def concepts(self) -> SceneConcepts:
        return extract_concepts(self.scene, self.scorer, self.viewpoint)

    def ground(self, text: str) -> np.ndarray:
        """P(x | text) as a vector over objects."""
        return self.posterior(parse_expression(text))

    def posterior(self, entity: Entity, antecedent: int | None = None) -> np.ndarray:
        return normalize(self.scene.prior * self.likelihood(entity, antecedent))

    def likelihood(self, entity: Entity, antecedent: int | None = None) -> np.ndarray:
        """(N,) P(entity's description | x is meant); ``antecedent`` resolves "it" and "the other one"."""
        c = self.concepts
        n = c.n
        fit = np.ones(n)
        phrase = entity.phrase
        if phrase is None and entity.other and antecedent is not None:
            phrase = self.scene.objects[antecedent].name  # "the other one": another of the same kind
        if phrase is not None:
            fit *= self._phrase_fit(phrase)
        if entity.anaphor or entity.other:
            if antecedent is None:
                raise InstructionError("'it' or 'the other one' needs an object already under discussion")
            is_it = np.arange(n) == antecedent
            fit *= is_it if entity.anaphor else ~is_it
        for term in entity.colors:
            fit *= _maybe_not(c.color_yes[:, COLORS.index(term.color)], term.negated)
        for term in entity.locations if self.use_location else ():
            fit *= _maybe_not(_location_fit(c, term), term.negated)
        for rel in entity.relations:
            landmark = self.posterior(rel.landmark, antecedent)
            if rel.kind == "near":
                related = c.near @ landmark
            else:
                related = c.relation[:, :, RELATIONS.index(rel.kind)] @ landmark
            fit *= _maybe_not(related, rel.negated)
        for sup in entity.superlatives:
            fit = fit * _maybe_not(self._rank_fit(sup, fit, antecedent), sup.negated)
        return fit

    def _phrase_fit(self, phrase: str) -> np.ndarray:
        fit = self.scorer.match([phrase])[0]
        if fit.max() < NOTHING_MATCHES:
            names = ", ".join(sorted({obj.name for obj in self.scene.objects}))
            raise NothingMatchesError(
                f"nothing in the scene looks like {phrase!r}; I can see: {names}", phrase
            )
        return fit

    def _rank_fit(self, sup: Superlative, candidates: np.ndarray, antecedent: int | None) -> np.ndarray:
        """P(x is the rank-th most extreme of the objects that fit the rest of the description)."""
        c = self.concepts
        if sup.measure == "x":
            value = c.planar[:, 0]
        elif sup.measure == "y":
            value = c.planar[:, 1]
        elif sup.measure == "area":
            value = np.log(c.area)
        elif sup.measure == "height":
            value = np.log(self.scene.boxes[:, 3] - self.scene.boxes[:, 1])
        else:  # "near" a landmark: closeness to where the landmark probably is
            value = c.near @ self.posterior(sup.landmark, antecedent)
        value = sup.sign * value
        spread = max(float(np.ptp(value)), 1e-9)
        beyond = 1.0 / (1.0 + np.exp(-(value[None, :] - value[:, None]) / (RANK_SOFTNESS * spread)))
        np.fill_diagonal(beyond, 0.0)
        p_beyond = beyond * np.clip(candidates, 0.0, 1.0)[None, :]  # (x, y): y is a candidate beyond x
        return _poisson_binomial_at(p_beyond, sup.rank - 1)


def _maybe_not(p: np.ndarray, negated: bool) -> np.ndarray:
    return 1.0 - p if negated else p


def _location_fit(c: SceneConcepts, term: LocationTerm) -> np.ndarray:
    mask = np.ones((3, 3))
    if term.rows is not None:
        mask *= np.isin(np.arange(3), list(term.rows))[:, None]
    if term.cols is not None:
        mask *= np.isin(np.arange(3), list(term.cols))[None, :]
    return np.einsum("nij,ij->n", c.cells, mask)


def _poisson_binomial_at(p: np.ndarray, k: int) -> np.ndarray:
    """For each row x: P(exactly k of the independent events p[x, :] happen)."""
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
