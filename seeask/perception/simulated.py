"""The simulated scorer: the Scorer interface answered from annotations instead of pixels.

It plays CLIP's role for scenes that come from annotations or the simulator: an object is known by its
labels, its description and its attributes. Text matching is open-vocabulary on the language side: a
query is compared with the object's names by ``NounMatcher`` (MiniLM cosines, raised by WordNet and
spelling evidence), so "the mug" fits mugs and, when no mug is there, cups, but not bananas; "the
tumbler" fits a glass and "the botle" a bottle.

Calibration (similarities on MiniLM's cosine scale, measured: cup/mug 0.71, cup/bowl 0.44, cup/banana
0.35): a query matches a name with probability sigmoid((sim - c) / WIDTH), where c is SAME_KIND, slid down
to just under the best match in the scene when the query is vague ("some fruit" best fits an apple at
0.44). When some name is the query's very noun or a synonym, every other name must also clear DOMINANT:
a merely related name ("spoon" for "the ladle", "cup" for "the mug") then drops out. Modifiers of the
head noun ("water" of "the water bottle", "clear" of "the clear bottle") are evidence of their own:
where some objects carry the word (in a label, description or attribute) and others do not, those
without it score MODIFIER_MISS.
When the query names a household object that is not here but something close is ("the book" and a
notebook), the other objects are floored near the stand-in, so the belief stays open and the planner
confirms ("Do you mean the notebook?"). The result is scaled by how plausible it is that the named thing
is on the table at all: a query close to
nothing (sim < NONSENSE) or naming a household object the table lacks ("the stapler" fits "stapler" at
1.0 but nothing here above 0.41) scores low on every object, so grounding can say so instead of guessing.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import numpy as np

from seeask.language.embeddings import TextEmbedder
from seeask.language.nouns import (
    EXACT,
    NounMatcher,
    default_matcher,
    describes_only_appearance,
    head,
    modifiers,
)
from seeask.scene import Scene
from seeask.vocabulary import HOUSEHOLD_OBJECTS, color_weights

SAME_KIND = 0.6  # cosine at which a query and a name are taken to denote the same kind of thing
WIDTH = 0.04  # softness of that decision, in cosine
PRESENCE_WIDTH = 0.015  # the is-it-here-at-all decisions are sharper
DOMINANT = 0.95  # beside an exact or synonym name, another name must reach this similarity too
MODIFIER_MISS = 0.1  # fit of an object lacking a word of the query that other objects have
SLIDE = 0.12  # a vague query's best match still counts: the threshold slides to this below it
NONSENSE = 0.37  # best cosine below which a query describes nothing in the scene (measured: "asdf" 0.33)
NAMED = 0.8  # cosine above which a query names a known household object outright
ABSENT_GAP = 0.45  # ... and the scene's best must come within this of it, or that object is absent
STAND_IN_FLOOR = 0.5  # a stand-in for a named absent thing ("the book", a notebook here) is held this
# close to the other objects, at the full shortfall, so the robot confirms instead of grasping at once
COLOR_CONFIDENCE = 0.95  # annotated colours are trusted this much; the rest spreads over all colours


def _sigmoid(x: np.ndarray) -> np.ndarray:
    return 1.0 / (1.0 + np.exp(-x))


class SimulatedScorer:
    """Scores texts against one scene's labels, descriptions and attributes."""

    def __init__(
        self, scene: Scene, embedder: TextEmbedder | None = None, matcher: NounMatcher | None = None
    ):
        self.scene = scene
        self.matcher = matcher or (NounMatcher(embedder) if embedder is not None else default_matcher())
        self.embedder = self.matcher.embedder

    @cached_property
    def _names(self) -> tuple[list[str], np.ndarray, np.ndarray, np.ndarray]:
        """Every text an object is known by: the text, its object, its label probability, is-a-label.

        Labels are averaged by their probability; a description is combined with them by max (it can
        only add evidence).
        """
        texts, owner, weight, is_label = [], [], [], []
        for n, obj in enumerate(self.scene.objects):
            for label, p in obj.label_distribution.items():
                texts.append(label)
                owner.append(n)
                weight.append(p)
                is_label.append(True)
            if obj.description:
                texts.append(obj.description)
                owner.append(n)
                weight.append(1.0)
                is_label.append(False)
        return texts, np.array(owner), np.array(weight), np.array(is_label)

    def match(self, texts: Sequence[str]) -> np.ndarray:
        if not texts:
            return np.zeros((0, len(self.scene)))
        names, owner, weight, is_label = self._names
        sim = self.matcher.similarity(list(texts), names)  # (T, K)
        best = sim.max(axis=1, keepdims=True)
        fit = _sigmoid((sim - np.minimum(SAME_KIND, best - SLIDE)) / WIDTH)
        outranked = (best >= EXACT) & (sim < EXACT)  # a merely related name beside the very noun
        fit = np.where(outranked, fit * _sigmoid((sim - DOMINANT) / WIDTH), fit)

        n_objects = len(self.scene)
        label_fit = np.zeros((len(texts), n_objects))
        np.add.at(label_fit.T, owner[is_label], (fit[:, is_label] * weight[is_label]).T)
        desc_fit = np.zeros((len(texts), n_objects))
        np.maximum.at(desc_fit.T, owner[~is_label], fit[:, ~is_label].T)
        relative = np.maximum(label_fit, desc_fit)
        presence, stand_in = self._presence(list(texts), best[:, 0])
        looks = np.array([describes_only_appearance(t) for t in texts])
        relative[looks] = 1.0  # "the multi-coloured one": the look alone tells the objects apart
        presence[looks] = 1.0
        relative = relative * self._word_fit(texts, sim, is_label)
        floor = (STAND_IN_FLOOR * stand_in)[:, None] * relative.max(axis=1, keepdims=True)
        return (np.maximum(relative, floor)) * presence[:, None]

    @cached_property
    def _words(self) -> list[frozenset[str]]:
        """Every word each object is known by: labels, description, colours and other attribute values."""
        out = []
        for obj in self.scene.objects:
            texts = [*obj.label_distribution, obj.description or ""]
            for value in obj.attributes.values():
                texts += list(value) if isinstance(value, dict) else [value] if isinstance(value, str) else []
            out.append(self.matcher.words(" ".join(texts)))
        return out

    def _word_fit(self, texts: Sequence[str], sim: np.ndarray, is_label: np.ndarray) -> np.ndarray:
        """(T, N) evidence of the query's words that some objects carry and some lack: the modifiers
        ("water", "lid", "clear"), and the head itself when it names no label but a description may
        ("the honey" for "a jar of honey")."""
        out = np.ones((len(texts), len(self.scene)))
        labels = {label for obj in self.scene.objects for label in obj.label_distribution}
        for t, text in enumerate(texts):
            if describes_only_appearance(text):
                words = [text]
            else:
                # a word naming a label is a landmark ("the fork on the tray"), not a feature of the target
                words = [
                    w
                    for w in modifiers(text)
                    if not any(self.matcher.lexical(w, lb) >= EXACT for lb in labels)
                ]
                h = head(text)
                if h is not None and not (sim[t, is_label] >= EXACT).any():
                    words.append(h)
            for word in words:
                forms = self.matcher.words(word)
                has = np.array([bool(forms & carried) for carried in self._words])
                if has.any() and not has.all():
                    out[t] *= np.where(has, 1.0, MODIFIER_MISS)
        return out

    def _presence(self, texts: list[str], best_in_scene: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(T,) plausibility that the thing a text names is in this scene at all, and (T,) in [0, 1] how
        far the scene's best is from the household object the text names (0: that very thing is here).

        A named thing that is absent is still taken as meant when a WordNet relative of it is here ("the
        glass" on a table of cups, "the bin" beside a bowl): the relative stands in, held close to the
        rest by the stand-in floor, so the robot confirms before it grasps.
        """
        best_known = self.matcher.similarity(texts, list(HOUSEHOLD_OBJECTS)).max(axis=1)
        sensible = _sigmoid((best_in_scene - NONSENSE) / PRESENCE_WIDTH)
        # a noun WordNet knows as a table-top thing names that thing outright, household name or not ("the
        # guitar", "the shelf"), unless an object's words carry it ("the olive oil", a bottle "of olive
        # oil"); how close the scene comes to it is MiniLM's relatedness, not lowered for known nouns
        things = np.array([self._names_an_absent_thing(t) for t in texts], dtype=bool) & (best_known < NAMED)
        if things.any():
            raw = self.embedder.similarity(texts, self._names[0]).max(axis=1)
            best_in_scene = np.where(things, np.maximum(best_in_scene, raw), best_in_scene)
            best_known = np.where(things, EXACT, best_known)
        named_elsewhere = best_known >= NAMED
        labels = [label for obj in self.scene.objects for label in obj.label_distribution]
        kin_here = np.array([any(self.matcher.kin(t, label) for label in labels) for t in texts])
        close_enough = np.where(
            kin_here, 1.0, _sigmoid((best_in_scene - (best_known - ABSENT_GAP)) / PRESENCE_WIDTH)
        )
        presence = sensible * np.where(named_elsewhere, close_enough, 1.0)
        shortfall = np.clip((best_known - best_in_scene) / ABSENT_GAP, 0.0, 1.0)
        return presence, np.where(named_elsewhere, shortfall, 0.0)

    def _names_an_absent_thing(self, text: str) -> bool:
        """True when ``text`` is a WordNet noun (``NounMatcher.names_a_thing``) no object's words carry."""
        word = head(text)
        return self.matcher.names_a_thing(text) and not any(word in words for words in self._words)

    def attribute_distribution(self, attribute: str, values: Sequence[str]) -> np.ndarray:
        known = self._attribute_table(attribute, values)
        return known / known.sum(axis=1, keepdims=True)

    def attribute_yes(self, attribute: str, values: Sequence[str]) -> np.ndarray:
        # With annotations, "is it red?" is answered from the same belief about the colour.
        return self.attribute_distribution(attribute, values)

    def _attribute_table(self, attribute: str, values: Sequence[str]) -> np.ndarray:
        """(N, V) smoothed attribute probabilities: annotated, else read off the object's words."""
        table = np.full((len(self.scene), len(values)), 1.0 / len(values))
        index = {v: i for i, v in enumerate(values)}
        for n, obj in enumerate(self.scene.objects):
            given = obj.attributes.get(attribute)
            row = np.zeros(len(values))
            if isinstance(given, dict) and attribute == "color":
                for name, p in given.items():  # free colours ("dark blue", "clear") onto the 13
                    for color, w in color_weights(name).items():
                        if color in index:
                            row[index[color]] += p * w
            elif isinstance(given, dict):
                row = np.array([float(given.get(v, 0.0)) for v in values])
            elif attribute == "color":
                for word in _words_of(obj):
                    for color, w in color_weights(word).items():
                        if color in index:
                            row[index[color]] += w
            else:
                continue
            if row.sum() > 0:
                table[n] = COLOR_CONFIDENCE * row / row.sum() + (1 - COLOR_CONFIDENCE) / len(values)
        return table


def _words_of(obj) -> list[str]:
    text = " ".join([*obj.label_distribution, obj.description or ""])
    return [w.strip(".,;:!?()").lower() for w in text.replace("-", " ").split()]
