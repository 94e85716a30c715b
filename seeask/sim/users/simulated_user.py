"""Simulated users: people who know the real table and hear only the robot's words.

A user has a target and gives an under-specified instruction: self-referential ("the red mug"),
relational ("the cup next to the bowl") or by category alone ("something to eat"). Then they answer
each Action from the robot's words and the table as it really is, read with their own vocabulary and
their own sense of place (``user_language``, ``user_geometry``): a landmark or a "Do you mean ...?" is
resolved against the true scene, so an ambiguous phrase gets "which one?" and a phrase that names
nothing gets "I don't see that". They hear only the robot's words (``Action.text``): the kind of
question, its colour, place, landmark and options are read from the sentence, never from the Action's
fields. A pointing gesture is seen (``Gesture``: the direction the robot points in, read with a person's
angular error against the real table, ``user_pointing``), never the detection's id. Colours are seen as
the renderer paints them and named with the XKCD survey's words (``user_colors``). They never read the
agent's belief, its ids or its code; nothing here imports the agent's packages.

How a person talks is their profile (``user_profiles``), in words of their own (``user_phrases``); the
descriptions that single an object out are ``user_descriptions``.
"""

from __future__ import annotations

import re
import zlib
from dataclasses import replace

import numpy as np

from seeask.action import Action
from seeask.sim.users.user_colors import BASIC_TERMS, basic_rgb
from seeask.sim.users.user_descriptions import Describer
from seeask.sim.users.user_geometry import DIRECTIONS
from seeask.sim.users.user_language import Phrase, Reader, Reading, heard_question, parse_phrase
from seeask.sim.users.user_lexicon import HYPERNYMS, SYNONYMS, typo
from seeask.sim.users.user_phrases import (
    CANNOT_TELL,
    COLOR_ANSWERS,
    FILLERS,
    GROUP_PLACES,
    INSTRUCTIONS,
    ITSELF_ANSWERS,
    LITERAL_CELLS,
    LITERAL_INSTRUCTIONS,
    LITERAL_RELATION,
    LITERAL_WHICH,
    NO,
    NOT_THERE,
    OFF_TOPIC,
    SAID_DIRECTION,
    UNSURE,
    WHICH,
    YES,
    pick,
)
from seeask.sim.users.user_pointing import (
    PUBLISHED_ERROR_DEG,
    Gesture,
    PointingReading,
    perceived_direction,
    read_pointing,
)
from seeask.sim.users.user_profiles import UserProfile
from seeask.sim.world.tabletop import World

INSTRUCTION_KINDS = ("self", "relational", "category")


class SimulatedUser:
    """One person with one target in one world."""

    def __init__(
        self,
        world: World,
        target_id: str,
        profile: UserProfile,
        seed: int = 0,
        error_rate: float | None = None,
        gesture_error: float = PUBLISHED_ERROR_DEG,
    ):
        ids = [o.id for o in world.objects]
        if target_id not in ids:
            raise ValueError(f"target {target_id!r} is not in world {world.seed} (objects: {ids})")
        if error_rate is not None and not 0.0 <= error_rate <= 1.0:
            raise ValueError(f"error_rate must lie in [0, 1], got {error_rate}")
        if not 0.0 <= gesture_error <= 90.0:
            raise ValueError(f"gesture_error must lie in [0, 90] degrees, got {gesture_error}")
        self.world = world
        self.target = ids.index(target_id)
        self.profile = profile if error_rate is None else replace(profile, error_rate=error_rate)
        self.gesture_error = float(gesture_error)
        self.reader = Reader(world)
        self._category = world.objects[self.target].category.name
        self._color = self.reader.colors[self.target]  # the basic colour this person sees it in
        self._kin = [i for i, o in enumerate(world.objects) if o.category.name == self._category]
        self.rng = np.random.default_rng([world.seed, seed, self.target, zlib.crc32(profile.name.encode())])
        self.words = Describer(world, self.reader, self.profile, self.rng, self.target, self._kin)

    # -- instructions ---------------------------------------------------------------------------------

    def instruction(self, kind: str) -> str:
        """An under-specified instruction: "self", "relational" (names a landmark) or "category"."""
        if kind not in INSTRUCTION_KINDS:
            raise ValueError(f"instruction kind must be one of {INSTRUCTION_KINDS}, got {kind!r}")
        if self.profile.literal:
            return pick(self.rng, LITERAL_INSTRUCTIONS).format(p=self._literal_phrase(kind))
        if kind == "category":
            phrase = self._category_phrase()
        elif kind == "relational":
            relation = self.words.relation_words(prefer_ambiguous=True)
            phrase = f"the {self._noun()} {relation}" if relation else self._self_phrase()
        else:
            phrase = self._self_phrase()
        return pick(self.rng, INSTRUCTIONS).format(p=phrase)

    def _literal_phrase(self, kind: str) -> str:
        phrase = f"the {self._category}"
        if kind == "self":
            same_color = self.reader.colors.count(self._color)
            if same_color > 1 and self.rng.random() < 0.3:
                phrase = f"the {self._color} one"
        elif kind == "relational":
            relation = self.words.relation_words(prefer_ambiguous=True)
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
                return pick(self.rng, fair)
        noun = self._noun()
        article = pick(self.rng, ["the", "the", "an" if noun[:1] in "aeiou" else "a"])
        return f"{article} {noun}"

    def _self_phrase(self) -> str:
        form = self.rng.choice(["name", "color", "place", "color one"], p=[0.3, 0.35, 0.2, 0.15])
        noun = self._noun()
        if form == "color":
            return f"the {self.words.say_color(self.target)} {noun}"
        if form == "color one":
            return f"the {self.words.say_color(self.target)} one"
        if form == "place":
            place = self.words.group_place()
            if place is not None:
                return pick(self.rng, GROUP_PLACES[place]).replace("one", noun, 1)
        return f"the {noun}"

    def _noun(self) -> str:
        """What this person calls the target's kind this time: its name, a synonym, maybe mistyped."""
        p = self.profile
        word = self._category
        if not p.literal and SYNONYMS.get(word) and self.rng.random() < p.synonym_rate:
            word = pick(self.rng, list(SYNONYMS[word]))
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
            return pick(self.rng, OFF_TOPIC)
        if heard.kind == "this_one":  # the gesture is seen; at a false detection it points at nothing
            seen = self.seen_pointing_at(gesture)
            doubt = self.target in seen.in_cone and len(seen.in_cone) > 1
            if doubt and self.rng.random() < p.gesture_doubt:
                return pick(self.rng, LITERAL_WHICH) if p.literal else self._which("one")
            return self._yes_no(seen.nearest == self.target, about=seen.nearest)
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

    def seen_pointing_at(self, gesture: Gesture) -> PointingReading:
        """What this person takes a gesture to point at, seen with their angular error (``user_pointing``)."""
        direction = perceived_direction(gesture, self.gesture_error, self.rng)
        return read_pointing(self.reader.layout, gesture, direction, self.gesture_error)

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
            return pick(self.rng, UNSURE)
        if self._color in p.unnamed_colors:
            return pick(self.rng, CANNOT_TELL)
        color = self._maybe_wrong(self._color, list(BASIC_TERMS))
        wrong = color != self._color
        said = self.words.name(basic_rgb(color)) if wrong else self.words.say_color(self.target)
        return pick(self.rng, COLOR_ANSWERS).format(c=said)

    def _is_color(self, color: str) -> str:
        if {color, self._color} & set(self.profile.unnamed_colors):
            return pick(self.rng, CANNOT_TELL)
        return self._yes_no(self._color == color)

    def _where(self) -> str:
        p = self.profile
        if self.rng.random() < p.unsure_rate:
            return pick(self.rng, UNSURE if p.literal else UNSURE + CANNOT_TELL)
        if p.literal:
            return pick(
                self.rng, LITERAL_CELLS[self._maybe_wrong(self.words.table_cell(), list(LITERAL_CELLS))]
            )
        if self.rng.random() < p.error_rate:  # describes a look-alike's place instead
            others = [i for i in self._kin if i != self.target]
            if others:
                return self.words.describe(int(pick(self.rng, others))) or pick(self.rng, CANNOT_TELL)
        if len(self._kin) > 1 and (resting := self.words.describe(self.target, ("stacking",))):
            return resting  # on a tray, a person says so before any place
        among_kin = self.words.describe(self.target, ("location", "relation")) if len(self._kin) > 1 else None
        on_table = self.words.table_place()
        first, second = (on_table, among_kin) if p.frame == "table" else (among_kin, on_table)
        # with no words for its place, a person says what it looks like, or that they cannot tell
        return first or second or self.words.describe(self.target) or pick(self.rng, CANNOT_TELL)

    def _is_location(self, places: tuple[str, ...]) -> str:
        if not places:
            return pick(self.rng, UNSURE)
        if self.profile.frame == "group" and len(self._kin) > 1:
            fit = float(self.reader.layout.extreme(np.array(self._kin), places)[self._kin.index(self.target)])
            verdict = True if fit >= 0.9 else False if fit <= 0.3 else None
        else:
            verdicts = [self.reader.layout.on_table(self.target, pl, places) for pl in places]
            verdict = False if False in verdicts else None if None in verdicts else True
        if verdict is None:
            return pick(self.rng, UNSURE if self.profile.literal else CANNOT_TELL)
        return self._yes_no(verdict)

    def _where_relative(self, landmark: str) -> str:
        reading = self.reader.read(landmark)
        y = reading.unique
        if y is None:
            return self._unresolved_landmark(reading, landmark)
        if y == self.target:
            return pick(self.rng, ITSELF_ANSWERS)
        layout = self.reader.layout
        if layout.touching[self.target, y] and not self.profile.literal:  # no side: on it, in it, under it
            contact = (
                "in" if layout.inside[self.target, y] else "on" if layout.rests[self.target, y] else "under"
            )
            return self._filler(pick(self.rng, ["it's {c} {x}", "{c} {x}"]).format(c=contact, x=landmark))
        fits = {rel: float(layout.direction(rel, y)[self.target]) for rel in DIRECTIONS}
        ranked = sorted(fits, key=fits.get, reverse=True)
        best = self._maybe_wrong(ranked[0], list(DIRECTIONS))
        if self.profile.literal:
            return pick(self.rng, ["{w}", "it's {w}", "{w}, I'd say"]).format(
                w=LITERAL_RELATION[best].format(x="it")
            )
        words = pick(self.rng, SAID_DIRECTION[best]).format(x=pick(self.rng, ["it", landmark]))
        if best == ranked[0] and fits[ranked[1]] >= 0.35:  # on a diagonal, people say both
            words += f" and a bit {SAID_DIRECTION[ranked[1]][0].format(x='it').removesuffix(' it')}"
        return self._filler(pick(self.rng, ["{w}", "it's {w}"]).format(w=words))

    def _is_relative(self, phrase: Phrase) -> str:
        if phrase.relation not in DIRECTIONS or not phrase.landmarks:
            return pick(self.rng, UNSURE)
        landmark_words = _landmark_words(phrase)
        reading = self.reader.read(phrase.landmarks[0])
        y = reading.unique
        if y is None:
            return self._unresolved_landmark(reading, landmark_words)
        fit = float(self.reader.layout.direction(phrase.relation, y)[self.target])
        if self.profile.literal:
            return self._yes_no(fit >= 0.5)
        if 0.25 < fit < 0.6:  # on a diagonal: a person cannot say yes or no
            return pick(self.rng, [*CANNOT_TELL, "sort of"])
        return self._yes_no(fit >= 0.6)

    # -- ways of answering ----------------------------------------------------------------------------

    def _yes_no(self, truthful: bool, about: int | None = None) -> str:
        """Yes or no (wrong at the error rate), with a description after a no as the profile likes."""
        p = self.profile
        says_yes = truthful if self.rng.random() >= p.error_rate else not truthful
        if says_yes:
            return self._filler(pick(self.rng, YES[p.style]))
        no = pick(self.rng, NO[p.style])
        if self.rng.random() >= p.verbosity:
            return self._filler(no)
        description = self._other_one(about) or self.words.describe(self.target)
        if description is None:
            return self._filler(no)
        if self.rng.random() < p.bare_rate:
            return pick(self.rng, ["{d}", "it's {d}", "I mean {d}"]).format(d=description)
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
        answer = pick(self.rng, WHICH).format(n=phrase.noun or "one")
        if self.rng.random() < self.profile.verbosity:
            description = self.words.describe(self.target)
            if description:
                answer = f"{answer} I mean {description}"
        return answer

    def _not_there(self, words: str) -> str:
        if self.rng.random() < 0.5:
            return pick(self.rng, NO[self.profile.style])
        return pick(self.rng, NOT_THERE).format(p=words, n=_without_article(words))

    def _unresolved_landmark(self, reading: Reading, landmark: str) -> str:
        if self.profile.literal:
            return pick(self.rng, LITERAL_WHICH)
        if reading.named:
            return pick(self.rng, WHICH).format(n=parse_phrase(landmark).noun or "one")
        return pick(self.rng, NOT_THERE).format(p=landmark, n=_without_article(landmark))

    def _filler(self, answer: str) -> str:
        if not self.profile.literal and self.rng.random() < self.profile.filler_rate:
            return pick(self.rng, FILLERS) + answer
        return answer

    def _maybe_wrong(self, truth: str, options: list[str]) -> str:
        wrong = [o for o in options if o != truth]
        if wrong and self.rng.random() < self.profile.error_rate:
            return pick(self.rng, wrong)
        return truth


def _landmark_words(phrase: Phrase) -> str:
    landmark = phrase.landmarks[0]
    color = f"{landmark.color} " if landmark.color else ""
    return f"the {color}{landmark.noun or 'one'}"


def _without_article(words: str) -> str:
    return re.sub(r"(?i)^(the|a|an)\s+", "", words.strip())
