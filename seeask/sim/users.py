"""Simulated users: they know the world's ground truth and what the robot said, nothing else.

A user picks a target and gives an under-specified instruction of one of the paper's two kinds:
self-referential ("give me the cup", "the blue one") or relational ("the cup next to the bowl"). Then
they answer each Action from ground truth in free form: a response, a description, or both ("no, the one
behind it", "it's blue", "yes that one", "the left one"). A referring expression the robot says ("Do you
mean the red mug on the left?") is understood the way a person would: grounded in the true scene, and
answered "yes" when it fits the user's target, which is how an ambiguous expression misleads.

Users never read the agent's belief, questions or concepts; their own understanding of language is
SeeAsk's parser and grounding run on the ground-truth scene (a person who sees the table exactly).
Profiles vary verbosity, phrasing, hesitation and error rate (a wrong yes/no or option).
"""

from __future__ import annotations

import zlib
from collections import Counter
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from seeask.agent import Action
from seeask.errors import InstructionError
from seeask.grounding import Grounder
from seeask.language.expression import parse_expression
from seeask.sim.world import World
from seeask.vocabulary import CELL_REGIONS, ITSELF, REGIONS, RELATIONS

FITS = 0.5  # a description fits the target when it fits it at least this well relative to the best fit


@dataclass(frozen=True)
class UserProfile:
    name: str
    verbosity: float  # probability of adding a description to a response
    style: str  # "terse" | "casual" | "formal"
    unsure_rate: float = 0.0  # probability of "I'm not sure" to a question about the target's attributes
    error_rate: float = 0.0  # probability of a wrong yes/no or a wrong option
    prefers: tuple[str, ...] = ("color", "location", "relation")  # how they like to describe things


PROFILES: tuple[UserProfile, ...] = (
    UserProfile("terse", 0.0, "terse"),
    UserProfile("casual", 0.3, "casual"),
    UserProfile("formal", 0.3, "formal"),
    UserProfile("chatty", 0.8, "casual"),
    UserProfile("describer", 1.0, "formal", prefers=("relation", "location", "color")),
    UserProfile("colour-minded", 0.5, "casual", prefers=("color", "relation", "location")),
    UserProfile("place-minded", 0.5, "terse", prefers=("location", "relation", "color")),
    UserProfile("hesitant", 0.2, "casual", unsure_rate=0.15),
    UserProfile("hurried", 0.1, "terse", error_rate=0.03),
    UserProfile("careless", 0.4, "casual", error_rate=0.08),
)

YES = {
    "terse": ["yes", "yep", "y"],
    "casual": ["yeah", "yep, that one", "yes that one", "that's right"],
    "formal": ["yes", "yes, that is the one", "that's correct", "correct"],
}
NO = {
    "terse": ["no", "nope"],
    "casual": ["nope", "no", "nah"],
    "formal": ["no", "no, it is not", "that's not it"],
}
COLOR_ANSWERS = ["{c}", "it's {c}", "the {c} one", "{c}, I think", "it is {c}"]
RELATION_WORDS = {
    "left": "to the left of {x}",
    "right": "to the right of {x}",
    "front": "in front of {x}",
    "behind": "behind {x}",
}
CELL_PHRASES = {
    "back left": ["back left", "at the back on the left", "far left corner"],
    "back centre": ["at the back in the middle", "back, in the middle"],
    "back right": ["back right", "at the back on the right", "far right corner"],
    "middle left": ["on the left", "left side, in the middle"],
    "centre": ["in the middle", "in the centre of the table"],
    "middle right": ["on the right", "right side, in the middle"],
    "front left": ["front left", "at the front on the left", "near me on the left"],
    "front centre": ["at the front in the middle", "front, in the middle"],
    "front right": ["front right", "at the front on the right", "near me on the right"],
}


class SimulatedUser:
    """One user with one target in one world."""

    def __init__(
        self, world: World, target: str, profile: UserProfile, seed: int = 0, error_rate: float | None = None
    ):
        self.world = world
        self.truth = world.scene()
        self.target = self.truth.index(target)
        self.profile = profile if error_rate is None else replace(profile, error_rate=error_rate)
        self.rng = np.random.default_rng([world.seed, seed, self.target, zlib.crc32(profile.name.encode())])

    @cached_property
    def _grounder(self) -> Grounder:
        """The user's own understanding of language on the table as it really is."""
        return Grounder(self.truth)

    # -- instructions ---------------------------------------------------------------------------------

    def instruction(self, kind: str) -> str:
        """An under-specified instruction: "self" (self-referential) or "relational"."""
        name = self.world.objects[self.target].category.name
        phrase = f"the {name}"
        if kind == "self":
            color = self.world.objects[self.target].color
            same_color = sum(o.color == color for o in self.world.objects)
            if same_color > 1 and self.rng.random() < 0.3:
                phrase = f"the {color} one"
        elif kind == "relational":
            relation = self._relation_phrase(prefer_ambiguous=True)
            if relation is not None:
                phrase = f"the {name} {relation}"
        else:
            raise ValueError(f"instruction kind must be 'self' or 'relational', got {kind!r}")
        return self._choose(
            [
                "give me {p}",
                "pick up {p}",
                "can you hand me {p}",
                "{p}, please",
                "I want {p}",
                "could you pass me {p}",
            ]
        ).format(p=phrase)

    def _relation_phrase(self, prefer_ambiguous: bool = False) -> str | None:
        """ "next to the bowl" / "left of the plate": a true relation to a uniquely named landmark."""
        names = Counter(o.category.name for o in self.world.objects)
        c = self._grounder.concepts
        options = []
        for y, obj in enumerate(self.world.objects):
            if y == self.target or names[obj.category.name] > 1:
                continue
            d = int(np.argmax(c.relation[self.target, y, : len(RELATIONS)]))
            strength = c.relation[self.target, y, d]
            if strength < 0.7:
                continue
            words = RELATION_WORDS[RELATIONS[d]].format(x=f"the {obj.category.name}")
            if c.near[self.target, y] == c.near[:, y].max():
                words = self._choose([words, f"next to the {obj.category.name}"])
            same = [
                x
                for x, o in enumerate(self.world.objects)
                if o.category.name == self.world.objects[self.target].category.name
            ]
            also_true = sum(c.relation[x, y, d] >= 0.5 for x in same if x != self.target)
            options.append((also_true > 0 if prefer_ambiguous else 0, strength, words))
        if not options:
            return None
        options.sort(reverse=True)
        return options[0][2]

    # -- answers --------------------------------------------------------------------------------------

    def reply(self, action: Action) -> str:
        """A free-form answer to the robot's question or pointing gesture."""
        p = self.profile
        q = action.question
        if action.kind == "point":  # pointing at a false detection points at nothing the user wants
            truthful = action.target in self.truth.ids and self.truth.index(action.target) == self.target
            return self._yes_no(truthful, "this one")
        if q == "do_you_mean":
            return self._yes_no(self._fits(action.text.removeprefix("Do you mean ").rstrip("?")), "that one")
        if q in ("what_color", "where") and self.rng.random() < p.unsure_rate:
            return self._choose(["I'm not sure", "hmm, I don't know", "not sure"])
        if q == "what_color":
            color = self._maybe_wrong(self.world.objects[self.target].color, action.args["options"])
            return self._choose(COLOR_ANSWERS).format(c=color)
        if q == "is_color":
            return self._yes_no(self.world.objects[self.target].color == action.args["color"])
        if q == "where":
            cell = self._maybe_wrong(self._true_cell(), list(CELL_REGIONS))
            return self._choose(CELL_PHRASES[cell])
        if q == "is_location":
            region = list(REGIONS).index(action.args["location"])
            return self._yes_no(self._grounder.concepts.regions[self.target, region] >= 0.5)
        if action.args["reference"] not in self.truth.ids:  # a landmark that is not really there
            return self._choose(["I'm not sure", "I don't know which one you mean"])
        ref = self.truth.index(action.args["reference"])
        rel = self._grounder.concepts.relation[self.target, ref]
        if q == "where_relative":
            options = [*RELATIONS, "itself"]
            truth = "itself" if rel[ITSELF] == 1 else RELATIONS[int(np.argmax(rel[: len(RELATIONS)]))]
            answer = self._maybe_wrong(truth, options)
            if answer == "itself":
                return self._choose(["that's the one", "it is that one", "yes, that one itself"])
            return self._choose(["{w}", "it's {w}", "{w}, I'd say"]).format(
                w=RELATION_WORDS[answer].format(x="it")
            )
        if q == "is_relative":
            return self._yes_no(rel[RELATIONS.index(action.args["relation"])] >= 0.5)
        raise ValueError(f"the simulated user cannot answer {action}")

    def _yes_no(self, truthful: bool, pointing_word: str = "it") -> str:
        says_yes = truthful if self.rng.random() >= self.profile.error_rate else not truthful
        style = self.profile.style
        if says_yes:
            return self._choose(YES[style])
        answer = self._choose(NO[style])
        if self.rng.random() < self.profile.verbosity:
            description = self.describe_target()
            if description:
                answer = f"{answer}, {description}"
        return answer

    def _maybe_wrong(self, truth: str, options: list[str]) -> str:
        if self.rng.random() < self.profile.error_rate:
            return self._choose([o for o in options if o != truth])
        return truth

    def _fits(self, expression: str) -> bool:
        """Whether the robot's words fit the target as well as they fit anything on the table."""
        try:
            fit = self._grounder.likelihood(parse_expression(expression))
        except InstructionError:
            return False
        return bool(fit[self.target] >= FITS * fit.max() and fit.max() > 0)

    def describe_target(self) -> str | None:
        """A truthful description that singles the target out among look-alikes, in the user's words."""
        candidates = []
        obj = self.world.objects[self.target]
        candidates.append(("color", f"the {obj.color} one"))
        cell = self._true_cell()
        side = "left" if cell.endswith("left") else "right" if cell.endswith("right") else None
        candidates.append(
            ("location", f"the one on the {side}" if side else f"the one {CELL_PHRASES[cell][0]}")
        )
        relation = self._relation_phrase()
        if relation:
            candidates.append(("relation", f"the one {relation}"))
        for kind in self.profile.prefers:
            for k, text in candidates:
                if k == kind and self._singles_out(text):
                    return text
        return None

    def _singles_out(self, description: str) -> bool:
        same = [
            x
            for x, o in enumerate(self.world.objects)
            if o.category.name == self.world.objects[self.target].category.name
        ]
        try:
            fit = self._grounder.likelihood(parse_expression(description))
        except InstructionError:
            return False
        rivals = [fit[x] for x in same if x != self.target]
        return fit[self.target] > 0.5 and all(r < 0.5 * fit[self.target] for r in rivals)

    def _true_cell(self) -> str:
        cells = self._grounder.concepts.cells[self.target].ravel()
        return CELL_REGIONS[int(np.argmax(cells))]

    def _choose(self, options: list[str]) -> str:
        return options[int(self.rng.integers(len(options)))]
