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
from seeask.language.entity import names_anything, rank_order
from seeask.language.expression import (
    ColorTerm,
    Entity,
    LocationTerm,
    RelationTerm,
    Superlative,
    drop_landmarks,
    parse_expression,
)
from seeask.language.kin import kin_labels
from seeask.language.named import named_in, narrow, two_reading_nouns, unread_look, unread_relation
from seeask.language.nouns import default_matcher
from seeask.language.replies import word_forms
from seeask.perception.concepts import SceneConcepts, Viewpoint, between, extract_concepts
from seeask.perception.scorer import Scorer
from seeask.perception.simulated import SimulatedScorer
from seeask.perception.unnamed import UNKNOWN, unnamed_fit
from seeask.probability import normalize
from seeask.scene import Scene
from seeask.soft_rank import at_end, beyond, centred, extreme, poisson_binomial_at, spread
from seeask.vocabulary import COLORS, RELATIONS, SHADE_SHIFT, lightness, shaded

NOTHING_MATCHES = 0.1  # best match below which a phrase names nothing in the scene
RANK_WEIGHT = 0.6  # a location word: this much ranking among the candidates, the rest the workspace grid
EVIDENCE_FLOOR = 0.02  # the least weight any term beyond the head noun leaves an object
NAMED_KIND = 0.5  # objects whose noun fit is at least this share of the best are of the kind named
STACK_PLACES = frozenset(["top", "bottom", "upper", "lower"])  # said of a pile, the upper or lower of it
STACKED = 0.5  # how much the candidates must lie on one another for "the top one" to mean up the pile
GRAYS = ("black", "gray", "white")
ACHROMATIC = (*GRAYS, "silver")  # the colours a grey of some lightness may be seen as
# "dark" is darker than this, "light" lighter than that (vocabulary.COLOR_LIGHTNESS: black 0.10, dark grey
# 0.30, grey 0.50, light grey 0.72, white 0.94): a middle grey is neither
DARK, LIGHT = 0.4, 0.6
LIGHTNESS_SOFTNESS = 0.06  # they fade over this much lightness: "dark" black 1.0, dark grey 0.84, grey 0.16
LIGHTNESS_TOLERANCE = 0.1  # "dark grey" fades over this much: about half the step to black or to grey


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
        return self.understand(text, context)[1]

    def understand(self, text: str, context: np.ndarray | None = None) -> tuple[Entity, np.ndarray]:
        """The entity ``text`` describes as far as this scene grounds it, and P(x | text) (``read``,
        then ``settle``)."""
        return self.settle(self.read(text), text, context)

    def read(self, text: str) -> Entity:
        """The entity ``text`` describes, its words of two readings read as this scene's nouns; words
        that do not parse into an object at all are the object their first word naming a kind here
        names. InstructionError when no word does."""
        try:
            return parse_expression(text, nouns=self.nouns)
        except InstructionError:
            entity = named_in(text, self.labels)
            if entity is None:
                raise
            return entity

    def settle(
        self, entity: Entity, text: str | None = None, context: np.ndarray | None = None
    ) -> tuple[Entity, np.ndarray]:
        """The floor: ``entity`` as far as this scene grounds it, and P(x | entity).

        A part that names nothing gives no evidence instead of a refusal. A landmark nothing here looks
        like is dropped ("the pillow near the plant", no plant in view: the pillow), kept in
        ``Entity.unseen``; a target phrase that names nothing ("go kitchen bring mug") keeps the word of
        it that names a kind on the table, the rest in ``Entity.ignored``. Only when no word names a
        kind here (or its kin, ``language.kin``) is the text refused: NothingMatchesError lists what is
        seen.
        """
        unread_relation(entity, self.labels)
        tried = {entity.phrase}
        while True:
            try:
                return entity, self.posterior(entity, context=context)
            except InstructionError as exc:
                if isinstance(exc, NothingMatchesError) and drop_landmarks(entity, exc.phrase):
                    entity.unseen.append(exc.phrase)
                    continue
                if isinstance(exc, NothingMatchesError) and narrow(entity, exc.phrase, self.labels):
                    continue
                # "bring it here" with nothing under discussion, or words the parse put out of the
                # target ("wander off and snag me that mug"): the first word of the text naming a kind
                # (not a landmark's, beside which an absent target was said: "the elephant by the mug")
                absent = entity if isinstance(exc, NothingMatchesError) else None
                named = None if text is None else named_in(text, self.labels, absent)
                if named is None or named.phrase in tried:
                    raise
                tried.add(named.phrase)
                entity = named

    @cached_property
    def labels(self) -> tuple[str, ...]:
        """The scene's real labels, each once (never the reserved "unknown")."""
        objects = self.scene.objects
        return tuple(dict.fromkeys(k for obj in objects for k in obj.label_distribution if k != UNKNOWN))

    @cached_property
    def nouns(self) -> frozenset[str]:
        """Words of two readings that name an object here ("table" beside a table)."""
        return two_reading_nouns(self.labels)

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
                if not unread_look(reading, exc.phrase, self.labels):
                    missing = missing or exc
                    continue
                kind, evidence = self._reading(reading, antecedent, context)  # "the long black one"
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
        for tone in entity.lightness:
            evidence *= _maybe_not(self._lightness_fit(tone.side), tone.negated)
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
        for sup in rank_order(entity.superlatives):
            scale = len(entity.superlatives) > 1 and sup.scale is not None
            fit = self._rank_fit(sup, np.clip(pool * evidence, 0, 1), antecedent, scale)
            evidence *= _maybe_not(fit, sup.negated)
        return kind, evidence

    def _color_fit(self, term: ColorTerm) -> np.ndarray:
        """P(x has the colour): the hue, and for "light blue" or "navy" how far x leans to white or
        black beyond its hue (vocabulary.shaded): a light blue object fits "light blue" fully, a plain
        blue one half, a navy one hardly."""
        c = self.concepts
        fit = c.color_yes[:, COLORS.index(term.color)]
        if term.color == "gray":  # "dark grey", "grey", "light grey": points of the lightness scale
            achromatic = np.clip(c.color_yes[:, [COLORS.index(g) for g in ACHROMATIC]].sum(axis=1), 0.0, 1.0)
            target = lightness(shaded({"gray": 1.0}, term.shade))
            return achromatic * np.exp(-(((c.lightness - target) / LIGHTNESS_TOLERANCE) ** 2))
        if term.shade == 0 or term.color in GRAYS:
            return fit
        tone, opposite = ("white", "black") if term.shade > 0 else ("black", "white")
        lean = np.clip(c.color[:, [COLORS.index(tone), COLORS.index(opposite)]] / SHADE_SHIFT, 0.0, 1.0)
        return fit * (1.0 + lean[:, 0] - lean[:, 1]) / 2.0

    def _lightness_fit(self, side: int) -> np.ndarray:
        """P(x is dark (side -1) or light (+1)): how far its colour's lightness lies past a middle grey."""
        past = self.concepts.lightness - (LIGHT if side > 0 else DARK)
        return 1.0 / (1.0 + np.exp(-side * past / LIGHTNESS_SOFTNESS))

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
        objects; a noun no label names is its kin here ("the bear" and a toy: ``language.kin``) or else
        may name an object of a kind no label names (unnamed_fit)."""
        fit = self.scorer.match([phrase])[0]
        taught = self.taught_fit(phrase)
        if taught is not None:
            return np.maximum(fit, taught)
        if fit.max() < NOTHING_MATCHES:
            forms = word_forms(phrase)
            kin = kin_labels(forms[0], self.labels, default_matcher()) if forms else []
            if kin:  # the kind the table shows under another name
                return self.scorer.match([kin[0]])[0]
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
        if cols is None and rows in ({0}, {2}) and set(term.text.split()) <= STACK_PLACES:
            level = self._stack_level(candidates)
            if level is not None:  # "the top notebook" of a pile: the one on the others
                return extreme((1 if rows == {0} else -1) * level, candidates)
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

    def _stack_level(self, candidates: np.ndarray) -> np.ndarray | None:
        """(N,) how far up a pile of the candidates x lies (what it is on, less what is on it); None when
        the candidates lie on one another too little to be a pile."""
        w = np.clip(candidates, 0.0, 1.0)
        on = self.concepts.on
        return None if float(w @ on @ w) < STACKED else on @ w - on.T @ w

    def _spread_axis(self, candidates: np.ndarray) -> int:
        """0 when the candidates spread more from left to right than from front to back, else 1."""
        x, y = self.concepts.planar[:, 0], self.concepts.planar[:, 1]
        return 0 if spread(x, candidates) >= spread(y, candidates) else 1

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
            return extreme(diagonal, candidates)
        scores = []
        if x_side is not None:
            scores.append(extreme(x_side * x, candidates))
        elif cols == frozenset([1]):
            scores.append(centred(x, candidates))
        if y_side is not None:
            scores.append(extreme(y_side * y, candidates))
        elif rows == frozenset([1]):
            scores.append(centred(y, candidates))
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
        if names_anything(rel.landmark):  # "with something on it": any object will do, so noisy-or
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
        if names_anything(rel.landmark):
            return 1.0 - np.prod(1.0 - related, axis=1)
        member = landmark / max(float(landmark.max()), 1e-12)
        return 1.0 - np.prod(1.0 - related * member[None, :], axis=1)

    # -- superlatives and ordinals ------------------------------------------------------------------

    def _rank_fit(
        self, sup: Superlative, candidates: np.ndarray, antecedent: int | None, scale: bool = False
    ) -> np.ndarray:
        """P(x is the rank-th most extreme of the objects that fit the rest of the description); with
        ``scale``, P(x lies at the word's end of their range, as far as its ``scale`` says)."""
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
        elif sup.measure == "stack":  # how far up the candidates' pile x lies
            level = self._stack_level(candidates)
            value = np.zeros(c.n) if level is None else level
        else:  # "near" a landmark: closeness to where the landmark probably is
            value = c.near @ self.posterior(sup.landmark, antecedent)
        if sign == 0:  # "a medium one": as many candidates on either side
            return centred(value, candidates)
        if scale:  # "the darkest big dot": one of the big ones
            return at_end(sign * value, candidates, sup.scale)
        if sup.within:  # "of the two small mugs": one of the two smallest
            past = beyond(sign * value) * np.clip(candidates, 0.0, 1.0)[None, :]
            return sum(poisson_binomial_at(past, k) for k in range(sup.rank))
        return extreme(sign * value, candidates, sup.rank)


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


def ground(scene: Scene, text: str, scorer: Scorer | None = None, viewpoint: Viewpoint = "robot") -> dict:
    """P(object | text) for every object of ``scene``, as {object_id: probability} summing to 1."""
    probs = Grounder(scene, scorer, viewpoint).ground(text)
    return dict(zip(scene.ids, probs.tolist(), strict=True))
