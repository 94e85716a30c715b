"""Simulated users: people who know the real table and hear only the robot's words.

A user has a target and gives an under-specified instruction: self-referential ("the red mug"),
relational ("the cup next to the bowl") or by category alone ("something to eat"). Then they answer
each Action from the robot's words and the table as it really is, read with their own vocabulary and
their own sense of place (``user_language``, ``user_geometry``): a landmark or a "Do you mean ...?" is
resolved against the true scene, so an ambiguous phrase gets "which one?" and a phrase that names
nothing gets "I don't see that". They hear only the robot's words (``Action.text``): the kind of
question, its colour, place, landmark and options are read from the sentence, never from the Action's
fields. A pointing gesture is seen (``Gesture``: the outline the robot points at, matched to the real
table), so a pointed object is known. They never read the agent's belief, its ids or its code; nothing
here imports the agent's packages.

Profiles set how people talk: terse or chatty, synonyms and typos, fillers ("uh, yes"), descriptions
without a yes or no, "I don't know" on a boundary or for a colour they would not name, off-topic
remarks, and wrong answers at a rate. The "literal" profile speaks with the old users' templates (and
is truthful), so results with the old phrasing and the new can be compared.
"""

from __future__ import annotations

import re
import zlib
from dataclasses import dataclass, replace

import numpy as np

from seeask.action import Action
from seeask.sim.user_geometry import DIRECTIONS
from seeask.sim.user_language import Phrase, Reader, Reading, heard_question, parse_phrase
from seeask.sim.user_lexicon import COLOR_WORDS, HYPERNYMS, SAYS_COLOR, SYNONYMS, typo
from seeask.sim.world import TABLE_X, TABLE_Y, World

INSTRUCTION_KINDS = ("self", "relational", "category")
KNOWN_COLORS = tuple(dict.fromkeys(COLOR_WORDS.values()))  # the colours a person tells apart by name
MIN_POINTED_OVERLAP = 0.3  # a pointed box overlapping no true object this much points at nothing


@dataclass(frozen=True)
class Gesture:
    """What a person sees of the robot pointing: the outline of the thing it points at (a pixel box in
    the robot's camera image, where the pointed detection lies), never the detection's id."""

    box: tuple[float, float, float, float]


@dataclass(frozen=True)
class UserProfile:
    name: str
    verbosity: float  # probability of adding a description to a "no" or a "which one?"
    style: str  # "terse" | "casual" | "formal"
    unsure_rate: float = 0.0  # "I'm not sure" to an open question about the target
    error_rate: float = 0.0  # a wrong yes/no or a wrong option
    prefers: tuple[str, ...] = ("color", "location", "relation")  # how they like to describe things
    synonym_rate: float = 0.0  # "soda" for a can, "notepad" for a book
    hypernym_rate: float = 0.0  # "something to eat", in an instruction that names only the kind
    typo_rate: float = 0.0  # a slip in a typed noun ("scisors")
    filler_rate: float = 0.0  # "uh, yes", "well, no"
    bare_rate: float = 0.0  # a description instead of a "no" ("it's the red one")
    off_topic_rate: float = 0.0  # a remark that answers nothing
    frame: str = "table"  # "Is it on the left?": of the table, or among the things of its kind ("group")
    unnamed_colors: tuple[str, ...] = ()  # colours they would not put a name to
    literal: bool = False  # the old users' templates, nothing else


PROFILES: tuple[UserProfile, ...] = (
    UserProfile("terse", 0.0, "terse", synonym_rate=0.1),
    UserProfile("casual", 0.3, "casual", synonym_rate=0.2, typo_rate=0.05, filler_rate=0.2, frame="group"),
    UserProfile("formal", 0.3, "formal", synonym_rate=0.1),
    UserProfile(
        "chatty",
        0.8,
        "casual",
        synonym_rate=0.3,
        hypernym_rate=0.3,
        filler_rate=0.4,
        bare_rate=0.2,
        off_topic_rate=0.03,
        frame="group",
    ),
    UserProfile("describer", 1.0, "formal", prefers=("relation", "location", "color"), bare_rate=0.4),
    UserProfile("colour-minded", 0.5, "casual", prefers=("color", "relation", "location"), synonym_rate=0.2),
    UserProfile("place-minded", 0.5, "terse", prefers=("location", "relation", "color")),
    UserProfile(
        "hesitant",
        0.2,
        "casual",
        unsure_rate=0.15,
        filler_rate=0.5,
        unnamed_colors=("beige", "gray", "silver"),
    ),
    UserProfile("hurried", 0.1, "terse", error_rate=0.03, typo_rate=0.15, frame="group"),
    UserProfile(
        "careless",
        0.4,
        "casual",
        error_rate=0.08,
        synonym_rate=0.3,
        hypernym_rate=0.2,
        typo_rate=0.1,
        off_topic_rate=0.05,
        frame="group",
    ),
    UserProfile("literal", 0.3, "casual", literal=True),
)

# -- what they say ----------------------------------------------------------------------------------------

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
FILLERS = ["uh, ", "um, ", "well, ", "hmm, "]
UNSURE = ["I'm not sure", "hmm, I don't know", "not sure"]
CANNOT_TELL = ["I don't know", "hard to say", "I can't tell"]
NOT_THERE = ["I don't see that", "I don't see {p} on the table", "there's no {n} here"]
WHICH = ["which one?", "which {n}?", "I'm not sure which one you mean", "there are several, which one?"]
OFF_TOPIC = ["sorry, what was the question?", "can you hurry up a bit?", "hold on, my phone is ringing"]
COLOR_ANSWERS = ["{c}", "it's {c}", "the {c} one", "{c}, I think", "it is {c}"]
SAID_DIRECTION = {
    "left": ["to the left of {x}", "left of {x}", "on the left of {x}"],
    "right": ["to the right of {x}", "right of {x}", "on the right of {x}"],
    "front": ["in front of {x}", "in front of {x}, closer to you"],
    "behind": ["behind {x}", "behind {x}, further from you"],
}
TABLE_PLACES = {  # where on the real table, in a person's words
    "left": ["on the left side of the table", "on the left of the table"],
    "right": ["on the right side of the table", "on the right of the table"],
    "front": ["near the front edge", "at the front of the table"],
    "back": ["at the back of the table", "near the far edge"],
    "middle": ["in the middle of the table"],
}
GROUP_PLACES = {  # where among the things of its kind
    ("left",): ["the one on the left", "the leftmost one", "the left one"],
    ("right",): ["the one on the right", "the rightmost one", "the right one"],
    ("front",): ["the one nearest to you", "the front one", "the one at the front"],
    ("back",): ["the one at the back", "the one furthest from you", "the back one"],
    ("back", "left"): ["the one at the back on the left"],
    ("back", "right"): ["the one at the back on the right"],
    ("front", "left"): ["the one at the front on the left"],
    ("front", "right"): ["the one at the front on the right"],
    ("middle",): ["the one in the middle", "the middle one"],
}
ITSELF_ANSWERS = ["that's the one", "it is that one", "yes, that one itself"]

# the old users' phrasing, spoken word for word by the "literal" profile
LITERAL_RELATION = {
    "left": "to the left of {x}",
    "right": "to the right of {x}",
    "front": "in front of {x}",
    "behind": "behind {x}",
}
LITERAL_CELLS = {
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
LITERAL_INSTRUCTIONS = [
    "give me {p}",
    "pick up {p}",
    "can you hand me {p}",
    "{p}, please",
    "I want {p}",
    "could you pass me {p}",
]
INSTRUCTIONS = [*LITERAL_INSTRUCTIONS, "um, get me {p}", "I need {p}", "grab {p} for me", "{p}"]


class SimulatedUser:
    """One person with one target in one world."""

    def __init__(
        self,
        world: World,
        target_id: str,
        profile: UserProfile,
        seed: int = 0,
        error_rate: float | None = None,
    ):
        ids = [o.id for o in world.objects]
        if target_id not in ids:
            raise ValueError(f"target {target_id!r} is not in world {world.seed} (objects: {ids})")
        if error_rate is not None and not 0.0 <= error_rate <= 1.0:
            raise ValueError(f"error_rate must lie in [0, 1], got {error_rate}")
        self.world = world
        self.target = ids.index(target_id)
        self.profile = profile if error_rate is None else replace(profile, error_rate=error_rate)
        self.reader = Reader(world)
        self._category = world.objects[self.target].category.name
        self._color = world.objects[self.target].color
        self._kin = [i for i, o in enumerate(world.objects) if o.category.name == self._category]
        self.rng = np.random.default_rng([world.seed, seed, self.target, zlib.crc32(profile.name.encode())])

    # -- instructions ---------------------------------------------------------------------------------

    def instruction(self, kind: str) -> str:
        """An under-specified instruction: "self", "relational" (names a landmark) or "category"."""
        if kind not in INSTRUCTION_KINDS:
            raise ValueError(f"instruction kind must be one of {INSTRUCTION_KINDS}, got {kind!r}")
        if self.profile.literal:
            return self._choose(LITERAL_INSTRUCTIONS).format(p=self._literal_phrase(kind))
        if kind == "category":
            phrase = self._category_phrase()
        elif kind == "relational":
            relation = self._relation_words(prefer_ambiguous=True)
            phrase = f"the {self._noun()} {relation}" if relation else self._self_phrase()
        else:
            phrase = self._self_phrase()
        return self._choose(INSTRUCTIONS).format(p=phrase)

    def _literal_phrase(self, kind: str) -> str:
        phrase = f"the {self._category}"
        if kind == "self":
            same_color = sum(o.color == self._color for o in self.world.objects)
            if same_color > 1 and self.rng.random() < 0.3:
                phrase = f"the {self._color} one"
        elif kind == "relational":
            relation = self._relation_words(prefer_ambiguous=True)
            if relation is not None:
                phrase = f"the {self._category} {relation}"
        return phrase

    def _category_phrase(self) -> str:
        p = self.profile
        if self.rng.random() < p.hypernym_rate:
            covering = [h for h, kinds in HYPERNYMS.items() if self._category in kinds]
            # a person says "something to eat" only where it is no vaguer than the name
            fair = [
                h
                for h in covering
                if all(
                    o.category.name == self._category or o.category.name not in HYPERNYMS[h]
                    for o in self.world.objects
                )
            ]
            if fair:
                return self._choose(fair)
        noun = self._noun()
        article = self._choose(["the", "the", "an" if noun[:1] in "aeiou" else "a"])
        return f"{article} {noun}"

    def _self_phrase(self) -> str:
        form = self.rng.choice(["name", "color", "place", "color one"], p=[0.3, 0.35, 0.2, 0.15])
        noun = self._noun()
        if form == "color":
            return f"the {self._say_color(self._color)} {noun}"
        if form == "color one":
            return f"the {self._say_color(self._color)} one"
        if form == "place":
            place = self._group_place()
            if place is not None:
                return self._choose(GROUP_PLACES[place]).replace("one", noun, 1)
        return f"the {noun}"

    def _noun(self) -> str:
        """What this person calls the target's kind this time: its name, a synonym, maybe mistyped."""
        p = self.profile
        word = self._category
        if not p.literal and SYNONYMS.get(word) and self.rng.random() < p.synonym_rate:
            word = self._choose(list(SYNONYMS[word]))
        if not p.literal and self.rng.random() < p.typo_rate:
            word = typo(word, self.rng)
        return word

    # -- answers --------------------------------------------------------------------------------------

    def reply(self, action: Action, gesture: Gesture | None = None) -> str:
        """A free-form answer to the robot's words, and for "Is it this one?" to the gesture seen with them.

        Only ``action.text`` is read (a person hears words, not the Action's fields), so the question's
        kind, its colour, place or landmark, and its options all come from the user's own hearing.
        """
        p = self.profile
        heard = heard_question(action.text)
        if heard.kind == "this_one" and gesture is None:
            raise ValueError(f"{action.text!r} asks about a pointed object: pass the gesture the user sees")
        if not p.literal and self.rng.random() < p.off_topic_rate:
            return self._choose(OFF_TOPIC)
        if heard.kind == "this_one":  # the gesture is seen; at a false detection it points at nothing
            pointed = self.seen_pointing_at(gesture)
            return self._yes_no(pointed == self.target, about=pointed)
        if heard.kind == "do_you_mean":
            return self._do_you_mean(heard.words)
        if heard.kind == "what_color":
            return self._what_color()
        if heard.kind == "is_color":
            return self._is_color(heard.color)
        if heard.kind == "where":
            return self._where()
        if heard.kind == "is_location":
            return self._is_location(parse_phrase(heard.words).places)
        if heard.kind == "where_relative":
            return self._where_relative(heard.words)
        return self._is_relative(parse_phrase(heard.words))

    def seen_pointing_at(self, gesture: Gesture) -> int | None:
        """The true object a pointing gesture singles out: the one whose outline the pointed box covers
        best (at least MIN_POINTED_OVERLAP of the union), else None (the robot points at nothing)."""
        overlap = np.array([_iou(gesture.box, self.world.box(i)) for i in range(len(self.world.objects))])
        best = int(np.argmax(overlap))
        return best if overlap[best] >= MIN_POINTED_OVERLAP else None

    def _do_you_mean(self, words: str) -> str:
        reading = self.reader.read(words)
        if reading.unique == self.target:
            return self._yes_no(True, about=self.target)
        if self.target in reading.named and not self.profile.literal:  # it could be, it could be another
            return self._which(words)
        if not reading.named and not self.profile.literal:
            return self._not_there(words)
        about = reading.named[0] if reading.named else None
        return self._yes_no(self.target in reading.named, about=about)

    def _what_color(self) -> str:
        p = self.profile
        if self.rng.random() < p.unsure_rate:
            return self._choose(UNSURE)
        if self._color in p.unnamed_colors:
            return self._choose(CANNOT_TELL)
        color = self._maybe_wrong(self._color, list(KNOWN_COLORS))
        return self._choose(COLOR_ANSWERS).format(c=self._say_color(color))

    def _is_color(self, color: str) -> str:
        if {color, self._color} & set(self.profile.unnamed_colors):
            return self._choose(CANNOT_TELL)
        return self._yes_no(self._color == color)

    def _where(self) -> str:
        p = self.profile
        if self.rng.random() < p.unsure_rate:
            return self._choose(UNSURE if p.literal else UNSURE + CANNOT_TELL)
        if p.literal:
            return self._choose(LITERAL_CELLS[self._maybe_wrong(self._table_cell(), list(LITERAL_CELLS))])
        if self.rng.random() < p.error_rate:  # describes a look-alike's place instead
            others = [i for i in self._kin if i != self.target]
            if others:
                return self._describe(int(self._choose(others))) or self._choose(CANNOT_TELL)
        if len(self._kin) > 1 and (resting := self._describe(self.target, ("stacking",))):
            return resting  # on a tray, a person says so before any place
        among_kin = self._describe(self.target, ("location", "relation")) if len(self._kin) > 1 else None
        on_table = self._table_place()
        first, second = (on_table, among_kin) if p.frame == "table" else (among_kin, on_table)
        # with no words for its place, a person says what it looks like, or that they cannot tell
        return first or second or self._describe(self.target) or self._choose(CANNOT_TELL)

    def _is_location(self, places: tuple[str, ...]) -> str:
        if not places:
            return self._choose(UNSURE)
        if self.profile.frame == "group" and len(self._kin) > 1:
            fit = float(self.reader.layout.extreme(np.array(self._kin), places)[self._kin.index(self.target)])
            verdict = True if fit >= 0.9 else False if fit <= 0.3 else None
        else:
            verdicts = [self.reader.layout.on_table(self.target, pl, places) for pl in places]
            verdict = False if False in verdicts else None if None in verdicts else True
        if verdict is None:
            return self._choose(UNSURE if self.profile.literal else CANNOT_TELL)
        return self._yes_no(verdict)

    def _where_relative(self, landmark: str) -> str:
        reading = self.reader.read(landmark)
        y = reading.unique
        if y is None:
            return self._unresolved_landmark(reading, landmark)
        if y == self.target:
            return self._choose(ITSELF_ANSWERS)
        layout = self.reader.layout
        if layout.touching[self.target, y] and not self.profile.literal:  # no side: on it, in it, under it
            contact = (
                "in" if layout.inside[self.target, y] else "on" if layout.rests[self.target, y] else "under"
            )
            return self._filler(self._choose(["it's {c} {x}", "{c} {x}"]).format(c=contact, x=landmark))
        fits = {rel: float(layout.direction(rel, y)[self.target]) for rel in DIRECTIONS}
        ranked = sorted(fits, key=fits.get, reverse=True)
        best = self._maybe_wrong(ranked[0], list(DIRECTIONS))
        if self.profile.literal:
            return self._choose(["{w}", "it's {w}", "{w}, I'd say"]).format(
                w=LITERAL_RELATION[best].format(x="it")
            )
        words = self._choose(SAID_DIRECTION[best]).format(x=self._choose(["it", landmark]))
        if best == ranked[0] and fits[ranked[1]] >= 0.35:  # on a diagonal, people say both
            words += f" and a bit {SAID_DIRECTION[ranked[1]][0].format(x='it').removesuffix(' it')}"
        return self._filler(self._choose(["{w}", "it's {w}"]).format(w=words))

    def _is_relative(self, phrase: Phrase) -> str:
        if phrase.relation not in DIRECTIONS or not phrase.landmarks:
            return self._choose(UNSURE)
        landmark_words = _landmark_words(phrase)
        reading = self.reader.read(phrase.landmarks[0])
        y = reading.unique
        if y is None:
            return self._unresolved_landmark(reading, landmark_words)
        fit = float(self.reader.layout.direction(phrase.relation, y)[self.target])
        if self.profile.literal:
            return self._yes_no(fit >= 0.5)
        if 0.25 < fit < 0.6:  # on a diagonal: a person cannot say yes or no
            return self._choose([*CANNOT_TELL, "sort of"])
        return self._yes_no(fit >= 0.6)

    # -- ways of answering ----------------------------------------------------------------------------

    def _yes_no(self, truthful: bool, about: int | None = None) -> str:
        """Yes or no (wrong at the error rate), with a description after a no as the profile likes."""
        p = self.profile
        says_yes = truthful if self.rng.random() >= p.error_rate else not truthful
        if says_yes:
            return self._filler(self._choose(YES[p.style]))
        no = self._choose(NO[p.style])
        if self.rng.random() >= p.verbosity:
            return self._filler(no)
        description = self._other_one(about) or self._describe(self.target)
        if description is None:
            return self._filler(no)
        if self.rng.random() < p.bare_rate:
            return self._choose(["{d}", "it's {d}", "I mean {d}"]).format(d=description)
        return self._filler(f"{no}, {description}")

    def _other_one(self, about: int | None) -> str | None:
        """ "the other one": only when the question was about the target's single look-alike."""
        p = self.profile
        if (
            p.literal
            or about is None
            or about == self.target
            or len(self._kin) != 2
            or about not in self._kin
        ):
            return None
        return "the other one" if self.rng.random() < 0.5 else None

    def _which(self, words: str) -> str:
        """ "which one?" to a phrase that fits the target and a look-alike, maybe with what they mean."""
        phrase = parse_phrase(words)
        answer = self._choose(WHICH).format(n=phrase.noun or "one")
        if self.rng.random() < self.profile.verbosity:
            description = self._describe(self.target)
            if description:
                answer = f"{answer} I mean {description}"
        return answer

    def _not_there(self, words: str) -> str:
        if self.rng.random() < 0.5:
            return self._choose(NO[self.profile.style])
        return self._choose(NOT_THERE).format(p=words, n=_without_article(words))

    def _unresolved_landmark(self, reading: Reading, landmark: str) -> str:
        if self.profile.literal:
            return self._choose(["I'm not sure", "I don't know which one you mean"])
        if reading.named:
            return self._choose(WHICH).format(n=parse_phrase(landmark).noun or "one")
        return self._choose(NOT_THERE).format(p=landmark, n=_without_article(landmark))

    def _filler(self, answer: str) -> str:
        if not self.profile.literal and self.rng.random() < self.profile.filler_rate:
            return self._choose(FILLERS) + answer
        return answer

    def _maybe_wrong(self, truth: str, options: list[str]) -> str:
        wrong = [o for o in options if o != truth]
        if wrong and self.rng.random() < self.profile.error_rate:
            return self._choose(wrong)
        return truth

    def _say_color(self, color: str) -> str:
        p = self.profile
        if not p.literal and color in SAYS_COLOR and self.rng.random() < p.synonym_rate:
            return self._choose(list(SAYS_COLOR[color]))
        return color

    # -- descriptions that single an object out, checked with the user's own reading -------------------

    def _describe(self, i: int, kinds: tuple[str, ...] | None = None) -> str | None:
        """Words that single object ``i`` out on the table (checked with the user's own reading), or None."""
        name = self.world.objects[i].category.name
        kinds = kinds or self.profile.prefers
        if not self.profile.literal:  # "the cup on the tray": what a person sees first, when it settles it
            kinds = ("stacking", *kinds)
        for kind in kinds:
            for check, said in self._candidates(i, kind):
                if self.reader.read(check.replace("the one", f"the {name}", 1)).unique == i:
                    return said
        return None

    def _candidates(self, i: int, kind: str) -> list[tuple[str, str]]:
        """(words to check, words to say) for one way of describing object ``i``."""
        obj = self.world.objects[i]
        if kind == "color":
            if obj.color in self.profile.unnamed_colors:
                return []
            said = f"the {self._say_color(obj.color)} one"
            return [(f"the {obj.color} one", said)]
        if kind == "location":
            if self.profile.literal:
                cell = self._table_cell(i)
                side = "left" if cell.endswith("left") else "right" if cell.endswith("right") else None
                text = f"the one on the {side}" if side else f"the one {LITERAL_CELLS[cell][0]}"
                return [(text, text)]
            place = self._group_place(i)
            if place is None:
                return []
            said = self._choose(GROUP_PLACES[place])
            return [(said, said)]
        if kind == "relation":
            return [(f"the one {words}", f"the one {words}") for words in self._relations(i)]
        if kind == "stacking":
            return [(f"the one {words}", f"the one {words}") for _, _, words in self._contacts(i)]
        raise ValueError(f"unknown kind of description {kind!r}")

    def _group_place(self, i: int | None = None) -> tuple[str, ...] | None:
        """The place words that make object ``i`` the one of its kind ("the left one"), if any."""
        i = self.target if i is None else i
        kin = [k for k, o in enumerate(self.world.objects) if o.category == self.world.objects[i].category]
        if len(kin) < 2:
            return None
        layout = self.reader.layout
        for places in GROUP_PLACES:
            fit = layout.extreme(np.array(kin), places)
            others = [f for k, f in zip(kin, fit, strict=True) if k != i]
            if fit[kin.index(i)] >= 0.99 and max(others) < 0.5:
                return places
        return None

    def _relation_words(self, i: int | None = None, prefer_ambiguous: bool = False) -> str | None:
        """The relation an instruction names; ``prefer_ambiguous``: one that is true of a look-alike too."""
        options = self._relations(self.target if i is None else i, prefer_ambiguous)
        return options[0] if options else None

    def _relations(self, i: int, prefer_ambiguous: bool = False) -> list[str]:
        """ "next to the bowl", "behind the red plate", "between the bowl and the fork": true relations to
        landmarks the user can name, the clearest first."""
        layout = self.reader.layout
        named = {y: name for y in range(len(layout)) if y != i and (name := self._landmark_name(y))}
        options = [] if self.profile.literal else self._contacts(i)
        for y, name in named.items():
            for rel in DIRECTIONS:
                fit = float(layout.direction(rel, y)[i])
                if fit >= 0.75:
                    template = (
                        LITERAL_RELATION[rel] if self.profile.literal else self._choose(SAID_DIRECTION[rel])
                    )
                    options.append((layout.direction(rel, y), fit, template.format(x=name)))
            if layout.next_to(y)[i] >= 0.9:
                options.append((layout.next_to(y), 0.9, f"next to {name}"))
        if not self.profile.literal:
            pairs = [(a, b) for a in named for b in named if a < b]
            for a, b in pairs:
                between = layout.between(a, b)
                if between[i] >= 0.8:
                    options.append((between, 0.85, f"between {named[a]} and {named[b]}"))
        kin = [k for k in self._kin if k != i] if i == self.target else []

        def also_true(fits: np.ndarray) -> bool:
            return prefer_ambiguous and any(fits[k] >= 0.5 for k in kin)

        options.sort(key=lambda o: (also_true(o[0]), o[1]), reverse=True)
        return [words for _, _, words in options]

    def _contacts(self, i: int) -> list[tuple[np.ndarray, float, str]]:
        """ "on the tray", "in the bowl", "under the mug": what object ``i`` rests on or holds, as
        (fit of every object, fit of ``i``, words), for each such thing the user can name."""
        layout = self.reader.layout
        out = []
        for y in range(len(layout)):
            name = self._landmark_name(y) if layout.touching[i, y] else None
            if name is None:
                continue
            if layout.rests[i, y]:
                out.append((layout.on(y), 1.0, f"{'in' if layout.inside[i, y] else 'on'} {name}"))
            else:
                out.append((layout.under(y), 0.95, f"under {name}"))
        return out

    def _landmark_name(self, y: int) -> str | None:
        """ "the bowl" or "the red bowl": the shortest name that the user's own reading pins on ``y``."""
        obj = self.world.objects[y]
        for words in (f"the {obj.category.name}", f"the {obj.color} {obj.category.name}"):
            if self.reader.read(words).unique == y:
                return words
        return None

    # -- the real table -------------------------------------------------------------------------------

    def _table_cell(self, i: int | None = None) -> str:
        """Which ninth of the real table an object stands in (the old users' cells, on the table)."""
        x, y = self.reader.layout.xy[self.target if i is None else i]
        col = min(int(3 * (x - TABLE_X[0]) / (TABLE_X[1] - TABLE_X[0])), 2)
        row = min(int(3 * (TABLE_Y[1] - y) / (TABLE_Y[1] - TABLE_Y[0])), 2)
        return list(LITERAL_CELLS)[3 * max(row, 0) + max(col, 0)]

    def _table_place(self) -> str | None:
        """ "at the back of the table, on the left": the parts of the table it is clearly in."""
        layout = self.reader.layout
        parts = [pl for pl in ("back", "front", "left", "right") if layout.on_table(self.target, pl) is True]
        if not parts and layout.on_table(self.target, "middle") is True:
            parts = ["middle"]
        if not parts:
            return None
        return ", ".join(self._choose(TABLE_PLACES[pl]) for pl in parts)

    def _choose(self, options: list):
        return options[int(self.rng.integers(len(options)))]


def _iou(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    """Intersection over union of two pixel boxes (x0, y0, x1, y1)."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    if w <= 0 or h <= 0:
        return 0.0
    inter = w * h
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


def _landmark_words(phrase: Phrase) -> str:
    landmark = phrase.landmarks[0]
    color = f"{landmark.color} " if landmark.color else ""
    return f"the {color}{landmark.noun or 'one'}"


def _without_article(words: str) -> str:
    return re.sub(r"(?i)^(the|a|an)\s+", "", words.strip())
