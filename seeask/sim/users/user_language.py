"""How a simulated user hears the robot: its own reading of a phrase against the table as it really is.

A phrase ("the red mug on the left", "the bowl", "the blue cup behind the plate", "the one between the
bowl and the fork", "the second cup from the left", "the cup nearest the fork") is split by the user's own
rules into a noun, a colour, place words, a rank and at most one relation to a landmark, then matched
against the true objects: place words rank an object among the things the noun names ("the left cup" is
the leftmost cup), relations come from true positions. A rank ("the cup furthest to the left", "the
middle cup", "the third cup from the right") or "nearest the fork" picks among the things the rest of the
phrase names, so there the place words are parts of the table ("the cup furthest to the left at the
back": of the cups at the back of the table, the leftmost). The result says whether the phrase names one
object, several comparably (the user will ask "which one?"), or nothing on the table.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from seeask.sim.users.user_colors import heard_basic, seen_basic
from seeask.sim.users.user_geometry import Layout
from seeask.sim.users.user_lexicon import heard_categories, nouns
from seeask.sim.world.tabletop import World

COMPARABLE = 0.6  # a second object fitting at least this share of the best fit makes a phrase ambiguous
FITS = 0.5  # below this nothing is named

_NOT_A_LANDMARK = r"(?! (the )?(left|right|middle|centre|center|front|back|far|table|side|corner|edge)\b)"
_RELATION = re.compile(
    r"\b(to the left of|left of|on the left of|to the right of|right of|on the right of|in front of|"
    r"behind|at the back of|next to|beside|by|near|close to|between|"
    r"(?:nearest|closest)(?: to)?(?! (to )?(the )?(left|right|middle|centre|center|front|back)\b)|"
    rf"on top of|(?:on|in|inside|under|underneath|beneath){_NOT_A_LANDMARK})\b"
)
_RELATION_WORD = {
    "to the left of": "left",
    "left of": "left",
    "on the left of": "left",
    "to the right of": "right",
    "right of": "right",
    "on the right of": "right",
    "in front of": "front",
    "behind": "behind",
    "at the back of": "behind",
    "next to": "next to",
    "beside": "next to",
    "by": "next to",
    "near": "next to",
    "close to": "next to",
    "between": "between",
    "nearest": "nearest",
    "nearest to": "nearest",
    "closest": "nearest",
    "closest to": "nearest",
    "on top of": "on",
    "on": "on",
    "in": "on",  # a person does not mind "on the bowl" for "in the bowl"
    "inside": "on",
    "under": "under",
    "underneath": "under",
    "beneath": "under",
}
_PLACES = (
    (r"\b(leftmost|left)\b", "left"),
    (r"\b(rightmost|right)\b", "right"),
    (r"\b(back|backmost|far)\b", "back"),
    (r"\b(front|frontmost)\b", "front"),
    (r"\b(middle|centre|center)\b", "middle"),
)
_TOWARDS_SPEAKER = (
    (r"\b(nearest|closest|near|close) (to )?(you|me)\b", "front"),
    (r"\b(farthest|furthest) (from )?(you|me)\b", "back"),
)
# a rank among the things named: (pattern, side counted from); the count is group "n" when said
_RANKS = (
    (r"\b(?P<n>second|third|fourth|fifth)\b(?P<between>.*?)\bfrom the (left|right|front|back)\b", None),
    (r"\b(furthest|farthest|nearest|closest|most) (to )?(the )?(left|right|front|back)\b", None),
    (r"(?<!\bin the )\bmiddle\b", "middle"),  # "the middle cup"; "in the middle" is a place
)
_COUNT = {"second": 2, "third": 3, "fourth": 4, "fifth": 5}
_ANY_NOUN = re.compile(r"\b(one|it|that|this|thing|object)\b")
_QUESTION = re.compile(r"[^.?!]*\?")


@dataclass(frozen=True)
class Phrase:
    """A referring phrase as the user understood it."""

    noun: str | None  # None: "the one", "it" (any object)
    color: str | None = None
    places: tuple[str, ...] = ()
    rank: tuple[str, int] | None = None  # ("left", 2): second from the left; ("middle", 1): the middle one
    relation: str | None = None  # left | right | front | behind | next to | between | on | under | nearest
    landmarks: tuple[Phrase, ...] = ()
    unknown: bool = False  # a noun the user has never heard of


@dataclass(frozen=True)
class Reading:
    """What a phrase names on the real table."""

    fit: np.ndarray  # (N,) 0..1 per true object
    named: tuple[int, ...]  # the objects it names comparably, best first; empty: nothing

    @property
    def unique(self) -> int | None:
        return self.named[0] if len(self.named) == 1 else None


def question_of(text: str) -> str:
    """The question sentence of what the robot said, without a notice before it or help after it.

    "I can't see a vase. Do you mean the red cup?" -> "Do you mean the red cup?"; a repeated question's
    "Do you mean the red cup? Yes or no?" -> "Do you mean the red cup?": a person hears the first
    question as the question and what follows as help for answering it.
    """
    questions = _QUESTION.findall(text)
    return questions[0].strip() if questions else text.strip()


@dataclass(frozen=True)
class HeardQuestion:
    """What a person takes the robot to be asking, from its words alone."""

    kind: str  # a HEARD_KINDS entry
    words: str = ""  # the phrase the question is about: "the red cup", "the bowl", "on the left"
    color: str | None = None  # the colour an "Is it red?" asks about


HEARD_KINDS = (
    "do_you_mean",
    "what_color",
    "is_color",
    "where",
    "is_location",
    "where_relative",
    "is_relative",
    "this_one",
)
_HEARD = (  # (pattern on the question sentence, kind); the words asked about are group "w"
    (re.compile(r"^.*?\bdo you mean\s+(?P<w>.+?)[?.!]*$"), "do_you_mean"),
    (re.compile(r"^(what|which) colou?r is it\b"), "what_color"),
    (re.compile(r"^where is it relative to\s+(?P<w>.+?)\s*(:.*)?[?.!]*$"), "where_relative"),
    (re.compile(r"^where is it\b"), "where"),
    (re.compile(r"^is it (this|that) one\b"), "this_one"),
    (re.compile(r"^is it\s+(?P<w>.+?)[?.!]*$"), "is"),
)


def heard_question(text: str) -> HeardQuestion:
    """The question a person hears in the robot's words (a notice before it and help after it ignored).

    "Is it ..." is a colour question when the rest is a colour word, a relational one when it relates
    the object to a landmark ("to the left of the bowl"), else a question about a place on the table.
    Raises ValueError for words that ask nothing a person could recognise.
    """
    sentence = question_of(text)
    said = " ".join(sentence.lower().split())
    for pattern, kind in _HEARD:
        match = pattern.match(said)
        if match is None:
            continue
        words = (match.groupdict().get("w") or "").strip(" ,")
        if kind != "is":
            return HeardQuestion(kind, words)
        color = heard_basic(re.sub(r"[^a-z ]", "", words))
        if color is not None:
            return HeardQuestion("is_color", words, color)
        return HeardQuestion("is_relative" if parse_phrase(words).relation else "is_location", words)
    raise ValueError(f"the simulated user does not understand the question {sentence!r}")


def parse_phrase(text: str) -> Phrase:
    """The user's own split of a phrase into noun, colour, places and one relation."""
    words = " " + re.sub(r"[^a-z ]+", " ", text.lower()) + " "
    for pattern, said in _TOWARDS_SPEAKER:  # "near me" is a place, not a relation to a landmark "me"
        words = re.sub(pattern, f" {said} ", words)
    match = _RELATION.search(words)
    relation, landmarks = None, ()
    if match:
        relation = _RELATION_WORD[match.group(1)]
        rest = words[match.end() :]
        words = words[: match.start()]
        if relation == "between" and " and " in rest:
            first, second = rest.split(" and ", 1)
            landmarks = (parse_phrase(first), parse_phrase(second))
        else:
            landmarks = (parse_phrase(rest),)
    rank = None
    for pattern, side in _RANKS:
        if (found := re.search(pattern, words)) is not None:
            count = found.groupdict().get("n")
            rank = (side or found.group(found.lastindex), _COUNT[count] if count else 1)
            kept = found.groupdict().get("between") or " "
            words = words[: found.start()] + kept + words[found.end() :]
            break
    places = []
    for pattern, place in _PLACES:
        if re.search(pattern, words):
            places.append(place)
            words = re.sub(pattern, " ", words)
    # the head noun comes last ("the orange apple"); of nouns ending there, the longest ("wine glass")
    found = [(m.end(), len(n), n, m.start()) for n in _nouns() for m in re.finditer(rf"\b{n}\b", words)]
    noun = None
    if found:
        end, _, noun, start = max(found)
        if heard_basic(noun) and re.search(r"\bone\b", words):  # "the orange one": a colour
            noun = None
        else:
            words = words[:start] + words[end:]
    color = next((c for w in words.split() if (c := heard_basic(w)) is not None), None)
    unknown = False
    if noun is None and not _ANY_NOUN.search(words):
        content = [w for w in words.split() if w not in _FUNCTION_WORDS and heard_basic(w) is None]
        unknown = bool(content)
    return Phrase(noun, color, tuple(places), rank, relation, landmarks, unknown)


_FUNCTION_WORDS = frozenset(
    [
        "the",
        "a",
        "an",
        "on",
        "in",
        "at",
        "of",
        "to",
        "is",
        "it",
        "its",
        "side",
        "table",
        "edge",
        "corner",
        "part",
        "please",
        "just",
    ]
)


@lru_cache(maxsize=1)
def _nouns() -> tuple[str, ...]:
    return tuple(nouns())


class Reader:
    """One user's reading of phrases on one true table."""

    def __init__(self, world: World):
        self.world = world
        self.layout = Layout(world)
        self.categories = [o.category.name for o in world.objects]
        self.colors = [seen_basic(o.rgb) for o in world.objects]  # the basic colour each is seen in

    def read(self, phrase: Phrase | str) -> Reading:
        if isinstance(phrase, str):
            phrase = parse_phrase(phrase)
        fit = self.fit(phrase)
        named = _comparable(fit)
        return Reading(fit, tuple(int(i) for i in named[np.argsort(-fit[named], kind="stable")]))

    def fit(self, phrase: Phrase) -> np.ndarray:
        """(N,) how well each true object fits the phrase."""
        n = len(self.categories)
        if phrase.unknown:
            return np.zeros(n)
        fit = np.ones(n) if phrase.noun is None else heard_categories(phrase.noun, self.categories)
        if phrase.color is not None:
            fit = fit * np.where(np.array(self.colors) == phrase.color, 1.0, 0.05)
        picks = phrase.rank is not None or phrase.relation == "nearest"
        if phrase.places:
            fit = fit * (self._table_fit(phrase.places) if picks else self._place_fit(fit, phrase.places))
        if phrase.relation == "nearest":
            fit = fit * self._nearest_fit(fit, phrase.landmarks)
        elif phrase.relation is not None:
            fit = fit * self._relation_fit(phrase)
        if phrase.rank is not None:
            fit = fit * self._rank_fit(fit, *phrase.rank)
        return fit

    def _table_fit(self, places: tuple[str, ...]) -> np.ndarray:
        """Each object against the parts of the real table the place words name (a boundary still fits)."""
        verdicts = [[self.layout.on_table(i, p, places) for p in places] for i in range(len(self.layout))]
        return np.array([0.2 if False in v else 0.7 if None in v else 1.0 for v in verdicts])

    def _rank_fit(self, fit: np.ndarray, side: str, nth: int) -> np.ndarray:
        """ "the second one from the left", "the middle one": counted among the things named so far."""
        members = _comparable(fit)
        out = np.zeros(len(fit))
        if len(members):
            out[members] = self.layout.counted(members, side, nth)
        return out

    def _nearest_fit(self, fit: np.ndarray, landmarks: tuple[Phrase, ...]) -> np.ndarray:
        """Of the things named so far, the one nearest the landmark (each landmark the words could be)."""
        named = self.read(landmarks[0]).named if landmarks else ()
        fits = [np.zeros(len(fit))]
        for y in named:
            members = np.array([i for i in _comparable(fit) if i != y], dtype=int)
            if len(members):
                fits.append(np.zeros(len(fit)))
                fits[-1][members] = self.layout.nearest(members, y)
        return np.max(fits, axis=0)

    def _place_fit(self, fit: np.ndarray, places: tuple[str, ...]) -> np.ndarray:
        """Among the things named so far, the left one; a thing alone is checked against the table."""
        members = np.flatnonzero(fit >= FITS)
        out = np.zeros(len(fit))
        if len(members) == 1:
            i = int(members[0])
            verdicts = [self.layout.on_table(i, p, places) for p in places]
            out[i] = 0.2 if False in verdicts else 1.0
        elif len(members) > 1:
            out[members] = self.layout.extreme(members, places)
        return out

    def _relation_fit(self, phrase: Phrase) -> np.ndarray:
        """Best fit over the landmarks the landmark phrase names (a person tries each one it could be)."""
        readings = [self.read(p) for p in phrase.landmarks]
        if not readings or any(not r.named for r in readings):
            return np.zeros(len(self.categories))
        if phrase.relation == "between":
            if len(readings) < 2:
                return np.zeros(len(self.categories))
            fits = [self.layout.between(a, b) for a in readings[0].named for b in readings[1].named if a != b]
        elif phrase.relation == "next to":
            fits = [self.layout.next_to(y) for y in readings[0].named]
        elif phrase.relation in ("on", "under"):
            contact = self.layout.on if phrase.relation == "on" else self.layout.under
            fits = [contact(y) for y in readings[0].named]
        else:
            fits = [self.layout.direction(phrase.relation, y) for y in readings[0].named]
        return np.max(fits, axis=0) if fits else np.zeros(len(self.categories))


def _comparable(fit: np.ndarray) -> np.ndarray:
    """Indices of the objects a fit names: at least FITS and comparable to the best one."""
    best = float(fit.max()) if len(fit) else 0.0
    return np.flatnonzero(fit >= max(FITS, COMPARABLE * best)) if best >= FITS else np.array([], dtype=int)
