"""Decomposition of a referring expression into the parts grounding multiplies (paper, Section IV-B).

"the blue cup on the left in front of the red bowl" becomes an Entity whose self-referential part is
"cup" with colour blue, whose location part is "on the left", and whose relation part is "in front of"
another Entity (the red bowl). Relations nest ("the cup left of the bowl behind the bottle": the bottle
is the bowl's landmark). Beyond the paper: superlatives ("the leftmost cup", "the biggest bowl"),
ordinals ("the second mug from the right"), negation ("the cup that is not red"), and anaphora for
answers ("it", "that one", "the other one", "the one next to it").

The spaCy pipeline tokenises, tags and lemmatises; the structure comes from a left-to-right scan over
spatial and colour lexicons rather than from the dependency tree, because the small English parser
attaches "on the left" and "in front of" to the verb instead of the noun (measured, see
docs/design.md). Modifiers attach to the most recent entity; a relation opens a new entity, its landmark.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from seeask.errors import InstructionError
from seeask.language.nlp import load_nlp
from seeask.vocabulary import HOUSEHOLD_OBJECTS, canonical_color

# -- lexicons --------------------------------------------------------------------------------------

# colour words that also name things on a table: a colour only when a noun follows ("the orange cup")
NOUN_COLORS = frozenset(w for w in HOUSEHOLD_OBJECTS if canonical_color(w) is not None)
GENERIC_NOUNS = frozenset(
    [
        "one",
        "ones",
        "thing",
        "things",
        "object",
        "objects",
        "item",
        "items",
        "something",
        "anything",
        "stuff",
        "piece",
        "bit",
    ]
)
TABLE_WORDS = frozenset(
    [
        "table",
        "desk",
        "surface",
        "workspace",
        "counter",
        "picture",
        "image",
        "scene",
        "photo",
        "view",
        "frame",
    ]
)
VIEWER_WORDS = frozenset(["me", "you", "robot", "myself", "yourself", "us"])
OTHER_WORDS = frozenset(["other", "another", "different", "else"])
NEGATIONS = frozenset(["not", "n't", "never", "no", "nor", "without", "except"])
# "but" excludes after one of these ("anything but the blue one", "any marker but the red one")
EXCEPTIVE_QUANTIFIERS = frozenset(["any", "anything", "everything", "all", "anyone", "whatever", "whichever"])
FILLER = frozenset(
    [
        "the",
        "a",
        "an",
        "on",
        "at",
        "in",
        "to",
        "of",
        "side",
        "hand",
        "corner",
        "end",
        "edge",
        "part",
        "very",
        "far",
    ]
)

ROW_WORDS = {"front": 2, "bottom": 2, "near": 2, "nearer": 2, "back": 0, "rear": 0, "top": 0, "behind": 0}
COL_WORDS = {"left": 0, "right": 2}
MIDDLE_WORDS = frozenset(["middle", "center", "centre", "central"])
DIRECTION_WORDS = frozenset(ROW_WORDS) | frozenset(COL_WORDS) | MIDDLE_WORDS | {"far"}

# superlative word -> (measure, sign): the object with the largest sign * measure is meant
SUPERLATIVES: dict[str, tuple[str, int]] = {
    "leftmost": ("x", -1),
    "rightmost": ("x", +1),
    "frontmost": ("y", -1),
    "backmost": ("y", +1),
    "rearmost": ("y", +1),
    "topmost": ("y", +1),
    "bottommost": ("y", -1),
    "biggest": ("area", +1),
    "largest": ("area", +1),
    "big": ("area", +1),
    "large": ("area", +1),
    "bigger": ("area", +1),
    "larger": ("area", +1),
    "huge": ("area", +1),
    "smallest": ("area", -1),
    "small": ("area", -1),
    "little": ("area", -1),
    "tiny": ("area", -1),
    "smaller": ("area", -1),
    "tallest": ("height", +1),
    "tall": ("height", +1),
    "taller": ("height", +1),
    "shortest": ("height", -1),
    "short": ("height", -1),
    "shorter": ("height", -1),
}
EXTREME_WORDS = frozenset(["furthest", "farthest", "most", "extreme"])
CLOSEST_WORDS = frozenset(["closest", "nearest"])
DIRECTION_MEASURE: dict[str, tuple[str, int]] = {
    "left": ("x", -1),
    "right": ("x", +1),
    "front": ("y", -1),
    "bottom": ("y", -1),
    "near": ("y", -1),
    "back": ("y", +1),
    "rear": ("y", +1),
    "top": ("y", +1),
    "behind": ("y", +1),
    "far": ("y", +1),
}
ORDINALS = {
    "first": 1,
    "1st": 1,
    "second": 2,
    "2nd": 2,
    "third": 3,
    "3rd": 3,
    "fourth": 4,
    "4th": 4,
    "fifth": 5,
    "5th": 5,
    "sixth": 6,
    "6th": 6,
    "last": -1,
}


# -- the parsed structure --------------------------------------------------------------------------


@dataclass
class ColorTerm:
    color: str
    negated: bool = False


@dataclass
class LocationTerm:
    """A region of the 3x3 grid: ``rows`` / ``cols`` that qualify (None: any)."""

    rows: frozenset[int] | None
    cols: frozenset[int] | None
    text: str
    negated: bool = False


@dataclass
class RelationTerm:
    """ "x is <kind> of landmark", kind one of left / right / front / behind / near."""

    kind: str
    landmark: Entity
    negated: bool = False


@dataclass
class Superlative:
    """The rank-th most extreme object along ``measure`` (x, y, area, height or near a landmark)."""

    measure: str
    sign: int
    rank: int = 1
    landmark: Entity | None = None
    negated: bool = False


@dataclass
class Entity:
    """One object description: the target, or a landmark of a relation."""

    phrase: str | None = None  # self-referential text matched by the scorer, colours and space removed
    colors: list[ColorTerm] = field(default_factory=list)
    locations: list[LocationTerm] = field(default_factory=list)
    relations: list[RelationTerm] = field(default_factory=list)
    superlatives: list[Superlative] = field(default_factory=list)
    generic: bool = False  # "the thing", "something": names no kind but is a real reference
    anaphor: bool = False  # "it", "that one": the object under discussion
    other: bool = False  # "the other one": not the object under discussion
    words: list[str] = field(default_factory=list)  # unconsumed content tokens, kept in order

    @property
    def is_empty(self) -> bool:
        return not (
            self.phrase
            or self.colors
            or self.locations
            or self.relations
            or self.superlatives
            or self.anaphor
            or self.other
            or self.generic
        )

    def describe(self) -> str:
        """A compact reading of the structure, for logs and tests: cup[blue](on the left)."""
        parts = [self.phrase or ("<it>" if self.anaphor else "<any>")]
        if self.other:
            parts.insert(0, "other")
        parts += [("not " if c.negated else "") + c.color for c in self.colors]
        parts += [("not " if loc.negated else "") + loc.text for loc in self.locations]
        parts += [
            f"{'not ' if s.negated else ''}{s.measure}{'+' if s.sign > 0 else '-'}#{s.rank}"
            + (f" to {s.landmark.describe()}" if s.landmark else "")
            for s in self.superlatives
        ]
        parts += [
            f"{'not ' if r.negated else ''}{r.kind} of ({r.landmark.describe()})" for r in self.relations
        ]
        return " ".join(parts)


# -- the scanner -----------------------------------------------------------------------------------


@dataclass
class _Token:
    text: str  # lower case
    pos: str
    lemma: str


class _Scanner:
    """Left-to-right reader of one expression; see the module docstring for the attachment rule."""

    def __init__(self, tokens: list[_Token]):
        self.t = tokens
        self.i = 0
        self.root = Entity()
        self.current = self.root
        self.negate_next = False

    # helpers
    def word(self, k: int = 0) -> str:
        j = self.i + k
        return self.t[j].text if 0 <= j < len(self.t) else ""

    def _take_negation(self) -> bool:
        negated, self.negate_next = self.negate_next, False
        return negated

    def _skip(self, *words: str) -> None:
        while self.word() in words:
            self.i += 1

    def parse(self) -> Entity:
        while self.i < len(self.t):
            start = self.i
            for step in (
                self._negation,
                self._relation,
                self._superlative,
                self._ordinal,
                self._location,
                self._color,
                self._anaphor_or_other,
                self._noun,
            ):
                if step():
                    break
            if self.i == start:
                self.i += 1
        for entity in list(walk(self.root)):
            _finish_phrase(entity)
            _frame_landmarks_to_locations(entity)
        return self.root

    # one method per construction; each returns True when it consumed tokens
    def _negation(self) -> bool:
        exceptive = self.word() == "but" and any(t.text in EXCEPTIVE_QUANTIFIERS for t in self.t[: self.i])
        if self.word() in NEGATIONS or exceptive or (self.word() == "other" and self.word(1) == "than"):
            self.negate_next = True
            self.i += 2 if self.word() == "other" else 1
            return True
        return False

    def _match_relation(self, k: int = 0) -> tuple[str, int, bool] | None:
        """(kind, length, anaphoric) of a relation phrase starting k tokens ahead, or None."""
        w0, w1, w2, w3 = self.word(k), self.word(k + 1), self.word(k + 2), self.word(k + 3)
        if (w0, w1, w2) == ("in", "front", "of"):
            return "front", 3, False
        if w0 in ("behind", "above", "beyond"):
            return "behind", 1, False
        if w0 in ("below", "before") and w1 in ("the", "a", "an", "that", "this", "it"):
            return "front", 1, False
        if (w0, w1, w2) == ("in", "back", "of"):
            return "behind", 3, False
        if (w0, w1, w2, w3) == ("at", "the", "back", "of"):
            return "behind", 4, False
        if (w0, w1) == ("back", "of"):
            return "behind", 2, False
        if w0 in ("next", "close", "closer", "adjacent", "near") and w1 == "to":
            return "near", 2, False
        if w0 in ("beside", "besides", "near", "nearby", "by", "alongside", "around"):
            return "near", 1, False
        j = k + (self.word(k) in ("to", "on", "at"))
        its = self.word(j) == "its"
        j += self.word(j) in ("the", "its")
        if self.word(j) not in ("left", "right"):
            return None
        side, end = self.word(j), j + 1
        end += self.word(end) in ("side", "hand")
        if self.word(end) in ("of", "from"):
            return side, end + 1 - k, False
        if its:  # "to its left": relative to the object under discussion
            return side, end - k, True
        return None

    def _relation(self) -> bool:
        found = self._match_relation()
        if found is None:
            return False
        kind, length, anaphoric = found
        self.i += length
        landmark = Entity(anaphor=anaphoric)
        self._attach_relation(kind, landmark)
        if not anaphoric:
            self.current = landmark
        return True

    def _attach_relation(self, kind: str, landmark: Entity) -> None:
        self.current.relations.append(RelationTerm(kind, landmark, negated=self._take_negation()))

    def _superlative(self) -> bool:
        w0 = self.word()
        if w0.endswith("most") and w0 not in SUPERLATIVES and w0[:-4].rstrip("-") in DIRECTION_MEASURE:
            w0 = w0[:-4].rstrip("-") + "most"
            measure = DIRECTION_MEASURE[w0[:-4]]
            self.i += 1
        elif (
            w0 in ("left", "right", "front", "back")
            and self.word(1) in ("-", "most")
            and (self.word(1) == "most" or self.word(2) == "most")
        ):
            measure = DIRECTION_MEASURE[w0]
            self.i += 2 if self.word(1) == "most" else 3
        elif w0 in SUPERLATIVES:
            measure = SUPERLATIVES[w0]
            self.i += 1
        elif w0 in EXTREME_WORDS or w0 in CLOSEST_WORDS:
            j = 1
            while self.word(j) in ("to", "the", "on", "at", "from"):
                j += 1
            target = self.word(j)
            if target in DIRECTION_MEASURE and w0 in EXTREME_WORDS:
                measure = DIRECTION_MEASURE[target]
                self.i += j + 1
            elif target in VIEWER_WORDS or self.word(j) == "" or self.word(1) not in ("to", "from"):
                # "closest to me", "the nearest cup": nearest the viewer; "furthest from me": away
                measure = ("y", -1) if w0 in CLOSEST_WORDS else ("y", +1)
                self.i += j + 1 if target in VIEWER_WORDS else 1
            else:  # "closest to the bowl": nearest a landmark
                self.i += 2
                landmark = Entity()
                self.current.superlatives.append(
                    Superlative(
                        "near",
                        +1 if w0 in CLOSEST_WORDS else -1,
                        landmark=landmark,
                        negated=self._take_negation(),
                    )
                )
                self.current = landmark
                return True
        else:
            return False
        self.current.superlatives.append(Superlative(*measure, negated=self._take_negation()))
        return True

    def _ordinal(self) -> bool:
        rank = ORDINALS.get(self.word())
        if rank is None:
            return False
        self.i += 1
        # the counting direction, if said: "second from the right", "third on the left"
        measure, sign = "x", -1
        for j in range(0, 4):
            if self.word(j) in ("from", "on", "at", "in") and self.word(j + 1) in (
                "the",
                "left",
                "right",
                "front",
                "back",
            ):
                k = j + 1 + (self.word(j + 1) == "the")
                if self.word(k) in DIRECTION_MEASURE:
                    measure, sign = DIRECTION_MEASURE[self.word(k)]
                    del self.t[self.i + j : self.i + k + 1]  # consumed: not read again as a location
                    break
        if rank == -1:  # "the last one (on the right)": the most extreme the other way round
            rank, sign = 1, (-sign if measure == "x" and sign == -1 else sign)
        self.current.superlatives.append(Superlative(measure, sign, rank=rank, negated=self._take_negation()))
        return True

    def _location(self) -> bool:
        j = 0
        words: list[str] = []
        while (self.word(j) in FILLER or self.word(j) in DIRECTION_WORDS) and self._match_relation(j) is None:
            if self.word(j) in DIRECTION_WORDS and self.word(j + 1) == "most":
                break  # "left most": a superlative
            words.append(self.word(j))
            j += 1
        spatial = [w for w in words if w in DIRECTION_WORDS]
        if not spatial or spatial == ["far"]:
            return False
        # trailing fillers ("on the left of") belong to what follows, unless "of the table"
        while (
            words and words[-1] not in DIRECTION_WORDS and words[-1] not in ("side", "corner", "end", "edge")
        ):
            words.pop()
            j -= 1
        if self.word(j) == "of" and self.word(j + 1) == "the" and self.word(j + 2) in TABLE_WORDS:
            j += 3
        elif self.word(j) == "of" and self.word(j + 1) in TABLE_WORDS:
            j += 2
        self.i += j
        self.current.locations.append(_location_term(spatial, negated=self._take_negation()))
        return True

    def _color(self) -> bool:
        color = canonical_color(self.word())
        if color is None:
            return False
        if self.word() in NOUN_COLORS and not self._noun_follows():
            return False  # "the orange to the right of ...": the fruit, not the colour
        self.i += 1
        self._skip("-", "colored", "coloured", "ish", "ish-")
        self.current.colors.append(ColorTerm(color, negated=self._take_negation()))
        return True

    def _noun_follows(self) -> bool:
        nxt = self.t[self.i + 1] if self.i + 1 < len(self.t) else None
        return (
            nxt is not None
            and (nxt.pos in ("NOUN", "PROPN") or nxt.text in GENERIC_NOUNS)
            and (self._match_relation(1) is None and nxt.text not in DIRECTION_WORDS)
        )

    def _anaphor_or_other(self) -> bool:
        w0 = self.word()
        if w0 in OTHER_WORDS:
            self.current.other = True
            self.i += 1
            return True
        if w0 == "it" or (w0 in ("that", "this", "same") and self.word(1) in ("one", "")):
            if self.word(1) in ("is", "'s", "was") and self.current is self.root and w0 == "it":
                self.i += 2  # "it's the red one": the subject of the answer, not a landmark
                return True
            if self._take_negation():  # "not that one": any object but the one under discussion
                self.current.other = True
            else:
                self.current.anaphor = True
            self.i += 2 if self.word(1) == "one" else 1
            return True
        return False

    def _noun(self) -> bool:
        tok = self.t[self.i]
        if tok.text in VIEWER_WORDS or tok.text in TABLE_WORDS:
            self.current.words.append(tok.text)
            self.i += 1
            return True
        if tok.text in GENERIC_NOUNS:
            self.current.generic = True
            self.current.words.append(tok.text)
            self.i += 1
            return True
        prev = self.t[self.i - 1] if self.i > 0 else None
        after_modifier = prev is not None and (
            prev.text in ("the", "a", "an") or prev.pos == "ADJ" or canonical_color(prev.text) is not None
        )
        after_article = (
            after_modifier
            and tok.pos in ("AUX", "VERB", "ADP", "PRON")
            and tok.text
            not in (
                "it",
                "that",
                "this",
                "is",
                "are",
                "was",
                "of",
                "to",
                "on",
                "in",
                "at",
                "from",
                "by",
                "near",
                "with",
            )
        )
        if (
            after_article
            or tok.pos in ("NOUN", "PROPN", "ADJ", "VERB", "X", "NUM", "ADV")
            or (tok.pos in ("ADP", "PART") and self.current.words)
        ):
            if tok.pos == "ADV" and tok.text in ("please", "just", "very", "really", "also", "too", "then"):
                self.i += 1
                return True
            self.current.words.append(tok.lemma if tok.pos == "NOUN" else tok.text)
            self.i += 1
            return True
        return False


def _location_term(spatial: list[str], negated: bool) -> LocationTerm:
    rows = {ROW_WORDS[w] for w in spatial if w in ROW_WORDS}
    cols = {COL_WORDS[w] for w in spatial if w in COL_WORDS}
    if "far" in spatial and not cols and not rows:
        rows = {0}
    if any(w in MIDDLE_WORDS for w in spatial):
        if cols and not rows:
            rows = {1}
        elif (rows and not cols) or (not rows and not cols):
            cols = {1}
    return LocationTerm(
        rows=frozenset(rows) or None, cols=frozenset(cols) or None, text=" ".join(spatial), negated=negated
    )


_FRAME_LOCATION = {
    "left": (None, {0}),
    "right": (None, {2}),
    "front": ({2}, None),
    "behind": ({0}, None),
    "near": ({2}, None),
}


def _frame_landmarks_to_locations(entity: Entity) -> None:
    """ "left of the table" is a location, and "near me" means the viewer's side: not relations."""
    kept = []
    for rel in entity.relations:
        lm = rel.landmark
        words = set(lm.words)
        plain = not (lm.colors or lm.locations or lm.relations or lm.superlatives or lm.anaphor)
        on_table = bool(words & TABLE_WORDS) and plain
        at_viewer = bool(words & VIEWER_WORDS) and plain
        if on_table and rel.kind == "near":
            continue  # "near the table" says nothing
        if on_table or at_viewer:
            rows, cols = _FRAME_LOCATION["near" if at_viewer else rel.kind]
            if at_viewer and rel.kind in ("left", "right"):
                rows, cols = _FRAME_LOCATION[rel.kind]
            entity.locations.append(
                LocationTerm(
                    frozenset(rows) if rows else None,
                    frozenset(cols) if cols else None,
                    text=f"{rel.kind} of the {'table' if on_table else 'viewer'}",
                    negated=rel.negated,
                )
            )
        else:
            kept.append(rel)
    entity.relations = kept


def drop_landmarks(entity: Entity, phrase: str) -> bool:
    """Remove every relation or superlative whose landmark is ``phrase``; True when one was removed.

    Used when perception cannot see a landmark ("the banana left of the vase" with no vase in view):
    the rest of the description still says which object is meant.
    """
    before = len(entity.relations) + len(entity.superlatives)
    entity.relations = [r for r in entity.relations if r.landmark.phrase != phrase]
    entity.superlatives = [
        s for s in entity.superlatives if s.landmark is None or s.landmark.phrase != phrase
    ]
    removed = len(entity.relations) + len(entity.superlatives) < before
    for rel in entity.relations:
        removed |= drop_landmarks(rel.landmark, phrase)
    return removed


def walk(entity: Entity):
    """The entity and every landmark below it, depth first."""
    yield entity
    for rel in entity.relations:
        yield from walk(rel.landmark)
    for sup in entity.superlatives:
        if sup.landmark is not None:
            yield from walk(sup.landmark)


def _finish_phrase(entity: Entity) -> None:
    """Turn the leftover content words into the self-referential phrase (or None when only generic).

    "something to drink from" keeps its clause; "the cup of" loses the dangling preposition.
    """
    words = list(entity.words)
    if any(w in VIEWER_WORDS for w in words) or any(w in TABLE_WORDS for w in words):
        entity.phrase = None
        return
    content = [w for w in words if w not in GENERIC_NOUNS]
    if not content:
        entity.phrase = None
        return
    has_clause = any(w in ("to", "for", "from", "with") for w in words)
    if not has_clause:
        while words and words[-1] in ("of", "to", "from", "with", "for", "up", "off"):
            words.pop()
        words = [w for w in words if w not in GENERIC_NOUNS]
    entity.phrase = " ".join(words) or None


# -- entry point -----------------------------------------------------------------------------------

REQUEST_WORDS = frozenset(
    [
        "give",
        "hand",
        "pass",
        "get",
        "grab",
        "pick",
        "bring",
        "fetch",
        "take",
        "want",
        "need",
        "like",
        "would",
        "could",
        "can",
        "will",
        "please",
        "me",
        "us",
        "i",
        "i'd",
        "i'm",
        "you",
        "robot",
        "hey",
        "ok",
        "okay",
        "up",
        "over",
        "find",
        "show",
        "point",
        "looking",
        "look",
        "for",
        "where",
        "is",
        "which",
        "select",
        "choose",
        "let",
        "have",
        "'d",
        "'m",
        "do",
        "just",
        "kindly",
        "now",
    ]
)


def tokens_of(text: str) -> list[_Token]:
    """spaCy tokens of ``text``, lower-cased, with punctuation dropped."""
    doc = load_nlp()(text.lower())
    return [_Token(t.text, t.pos_, t.lemma_) for t in doc if not t.is_punct and not t.is_space]


def strip_request(tokens: list[_Token]) -> list[_Token]:
    """Drop the leading request ("could you please give me ...") so the object phrase remains."""
    i = 0
    while i < len(tokens) and (tokens[i].text in REQUEST_WORDS or tokens[i].pos in ("AUX", "INTJ", "SCONJ")):
        if tokens[i].text == "it" or (tokens[i].text in ("that", "this") and i + 1 < len(tokens)):
            break
        i += 1
    return tokens[i:]


def parse_expression(text: str, *, allow_anaphora: bool = False) -> Entity:
    """Decompose ``text`` into an Entity; InstructionError when it describes no object at all."""
    if not isinstance(text, str) or not text.strip():
        raise InstructionError("the instruction is empty: say which object you mean, e.g. 'give me the cup'")
    tokens = strip_request(tokens_of(text))
    entity = _Scanner(tokens).parse()
    if entity.is_empty or (entity.anaphor and not allow_anaphora and not entity.phrase):
        raise InstructionError(
            f"{text.strip()!r} does not describe an object: name it, give its colour or say where it is"
        )
    return entity
