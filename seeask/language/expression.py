"""Decomposition of a referring expression into the parts grounding multiplies (paper, Section IV-B).

"the blue cup on the left in front of the red bowl" becomes an Entity whose self-referential part is
"cup" with colour blue, whose location part is "on the left", and whose relation part is "in front of"
another Entity (the red bowl). Relations nest ("the cup left of the bowl behind the bottle": the bottle
is the bowl's landmark). Beyond the paper: stacking ("the fork on the tray", "the book with the cup on
top"), proximity and sets ("far from", "between the X and the Y", "among the bowls"), superlatives
("the leftmost cup", "the one closest to the plate"), ordinals ("the second mug from the right"), the
speaker's frame ("nearest to me", "on your left"), "the other X", disjunctions ("the black or the red
one"), negation ("the cup that is not red"), and anaphora for answers ("it", "the one next to it").

The spaCy pipeline tokenises, tags and lemmatises; the structure comes from a left-to-right scan that
matches the phrase tables of ``seeask.language.lexicon`` (longest phrase first) rather than from the
dependency tree, because the small English parser attaches "on the left" and "in front of" to the verb
instead of the noun (measured, see docs/design.md). Modifiers attach to the most recent entity; a
relation opens a new entity, its landmark.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal

from seeask.errors import InstructionError
from seeask.language.correction import split_correction, withdrawn_opening
from seeask.language.lexicon import (
    ANAPHORIC_RELATIONS,
    BE_WORDS,
    CLOSEST_WORDS,
    COL_WORDS,
    COMPARATIVE_WORDS,
    CORNER_WORDS,
    COUNT_WORDS,
    DETERMINERS,
    DIRECTION_COMPOUND_TAILS,
    DIRECTION_MEASURE,
    DIRECTION_WORDS,
    DISJUNCTIONS,
    EXCEPTIVE_QUANTIFIERS,
    EXTREME_WORDS,
    FILLER_WORDS,
    GENERIC_NOUNS,
    HEDGE_PHRASES,
    LISTENER_WORDS,
    LOCATION_FILLER,
    MIDDLE_WORDS,
    NEEDS_LANDMARK,
    NEGATION_PHRASES,
    NEGATIONS,
    NOUN_COLORS,
    OPPOSITE_STACKING_PHRASES,
    ORDINALS,
    OTHER_WORDS,
    PLACE_NOUNS,
    POSSESSIVES,
    RELATED_TO_NOTHING,
    RELATION_PHRASES,
    REQUEST_TAILS,
    REQUEST_WORDS,
    ROW_WORDS,
    SPEAKER_WORDS,
    STRANDED_ENDS,
    SUPERLATIVES,
    TABLE_WORDS,
    VIEWER_WORDS,
    WITH_GROUP_PHRASES,
    WITH_NEGATIONS,
    WITH_PHRASES,
    WITH_TAILS,
)
from seeask.language.nlp import load_nlp
from seeask.language.spelling import is_changed_colour, is_dropped_or_swapped, is_english, is_swap
from seeask.vocabulary import (
    COLOR_SYNONYMS,
    COLORS,
    SHADES,
    canonical_color,
    ish_hue,
    shade,
    split_color_compound,
)

__all__ = ["ROW_WORDS", "Entity", "drop_landmarks", "parse_expression", "walk"]

# Whose side a spatial word is said from: the configured viewpoint (None), the person speaking ("me",
# "my left"), or the robot spoken to ("you", "your side"). The grounder maps these onto the scene.
Frame = Literal["speaker", "listener"] | None

_MAX_PHRASE = max(len(p) for p in (*RELATION_PHRASES, *ANAPHORIC_RELATIONS))
_MAX_NOTHING = max(len(p) for p in RELATED_TO_NOTHING)


# -- the parsed structure --------------------------------------------------------------------------


@dataclass
class ColorTerm:
    color: str
    negated: bool = False
    shade: float = 0.0  # lighter (+) or darker (-) than the hue: "light blue" +1, "navy" -1


@dataclass
class LocationTerm:
    """A region of the workspace's 3x3 grid: ``rows`` / ``cols`` that qualify (None: any).

    ``middle`` marks a bare "the middle one": centred among the candidates on both axes.
    """

    rows: frozenset[int] | None
    cols: frozenset[int] | None
    text: str
    negated: bool = False
    frame: Frame = None
    middle: bool = False


@dataclass
class RelationTerm:
    """ "x is <kind> of landmark": a direction of vocabulary.RELATIONS, near, far, on, under, among, with
    (a group: "with the bowls"), has (on it or beside it: "the plate with the banana"), or between
    ``landmark`` and ``second`` (None: two different objects that both fit ``landmark``)."""

    kind: str
    landmark: Entity
    negated: bool = False
    second: Entity | None = None


@dataclass
class Superlative:
    """The rank-th most extreme object along ``measure`` (x, y, area, height or near a landmark)."""

    measure: str
    sign: int
    rank: int = 1
    landmark: Entity | None = None
    negated: bool = False
    frame: Frame = None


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
    other: bool = False  # "the other one": not the object under discussion (or, as a landmark, the target)
    alternatives: list[Entity] = field(default_factory=list)  # "... or ...": other readings, any may hold
    excluded: str | None = None  # "the fruit that's not an orange": a kind the object is not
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
            or self.excluded
        )

    def describe(self) -> str:
        """A compact reading of the structure, for logs and tests: cup[blue](on the left)."""
        parts = [self.phrase or ("<it>" if self.anaphor else "<any>")]
        if self.other:
            parts.insert(0, "other")
        if self.excluded:
            parts.append(f"not-a {self.excluded}")
        parts += [("not " if c.negated else "") + c.color for c in self.colors]
        parts += [("not " if loc.negated else "") + loc.text + _at(loc.frame) for loc in self.locations]
        parts += [
            f"{'not ' if s.negated else ''}{s.measure}{'+' if s.sign > 0 else '-'}#{s.rank}{_at(s.frame)}"
            + (f" to {s.landmark.describe()}" if s.landmark else "")
            for s in self.superlatives
        ]
        parts += [
            f"{'not ' if r.negated else ''}{r.kind} of ({r.landmark.describe()})"
            + (f" and ({r.second.describe()})" if r.second is not None else "")
            for r in self.relations
        ]
        return " | ".join([" ".join(parts), *(alt.describe() for alt in self.alternatives)])


def _at(frame: Frame) -> str:
    return {"speaker": "@me", "listener": "@you"}.get(frame, "")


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
        self.open_between: RelationTerm | None = None  # "between the cup ..." waits for its "and ..."
        self.heads: dict[int, Entity] = {}  # an alternative reading -> the entity it is an alternative of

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

    def _content_after(self, k: int) -> str:
        """The first word from k tokens ahead that is not a determiner ("" at the end)."""
        while self.word(k) in DETERMINERS:
            k += 1
        return self.word(k)

    def parse(self) -> Entity:
        while self.i < len(self.t):
            start = self.i
            for step in (
                self._filler,
                self._negation,
                self._disjunction,
                self._related_to_nothing,
                self._stranded,
                self._with_on_top,
                self._relation,
                self._superlative,
                self._ordinal,
                self._location,
                self._count,
                self._second_landmark,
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
        for entity in list(walk(self.root)):
            if entity.alternatives:
                _share_head(entity)
            _other_landmarks_take_the_kind(entity)
        if self.root.is_empty and self.root.alternatives:  # "or the red one": the first reading is empty
            first, *rest = self.root.alternatives
            first.alternatives = rest
            self.root = first
        return self.root

    # one method per construction; each returns True when it consumed tokens
    def _filler(self) -> bool:
        if self.word() in FILLER_WORDS:
            self.i += 1
            return True
        if (self.word(), self.word(1)) in HEDGE_PHRASES:
            self.i += 2
            return True
        return False

    def _negation(self) -> bool:
        if self.word() == "without" and self.current.words:
            return self._without()
        if (self.word(), self.word(1)) in NEGATION_PHRASES:
            self.negate_next = True
            self.i += 2
            return True
        exceptive = self.word() == "but" and any(t.text in EXCEPTIVE_QUANTIFIERS for t in self.t[: self.i])
        if self.word() in NEGATIONS or exceptive:  # "any marker but the blue one"
            self.negate_next = True
            self.i += 1
            return True
        return False

    def _disjunction(self) -> bool:
        """ "the black or the red one": "or" opens another reading of the entity being described.

        Under a negation, "or" joins instead: "not white or red" is neither (De Morgan).
        """
        if self.word() not in DISJUNCTIONS:
            return False
        self.i += 1
        colors = self.current.colors
        if colors and colors[-1].negated and canonical_color(self._content_after(0)) is not None:
            self.negate_next = True
            return True
        head = self.heads.get(id(self.current), self.current)
        if head is not self.root and self.heads.get(id(head)) is self.root:
            head = self.root
        alternative = Entity()
        head.alternatives.append(alternative)
        self.heads[id(alternative)] = head
        self.current = alternative
        return True

    def _match_relation(self, k: int = 0) -> tuple[str, int, bool] | None:
        """(kind, length, anaphoric) of the longest relation phrase starting k tokens ahead, or None."""
        for length in range(_MAX_PHRASE, 0, -1):
            phrase = tuple(self.word(k + j) for j in range(length))
            if phrase in ANAPHORIC_RELATIONS:
                return ANAPHORIC_RELATIONS[phrase], length, True
            kind = RELATION_PHRASES.get(phrase)
            if kind is None:
                continue
            landmark = self._content_after(k + length)
            if not landmark or (landmark in COUNT_WORDS and kind != "between"):
                continue  # no landmark ("the cup in front"), or a count ("in the middle of the three")
            if length == 1 and phrase[0] in NEEDS_LANDMARK and landmark in DIRECTION_WORDS | CORNER_WORDS:
                continue  # "on the left", "in the corner": a location, not a relation
            if kind in ("near", "far") and landmark in DIRECTION_WORDS - {"near"}:
                continue  # "closer to the top": a comparative location, not nearness to an object
            return kind, length, False
        return None

    def _relation(self) -> bool:
        found = self._match_relation()
        if found is None:
            return False
        kind, length, anaphoric = found
        if tuple(self.word(j) for j in range(length)) in OPPOSITE_STACKING_PHRASES:
            self.negate_next = not self.negate_next  # "off the tray": not on it
        self.i += length
        landmark = Entity(anaphor=anaphoric)
        self._attach_relation(kind, landmark)
        if not anaphoric:
            self.current = landmark
        return True

    def _related_to_nothing(self) -> bool:
        """ "the cup by itself", "the empty plate": near (under) nothing, the negation of "near anything"."""
        for length in range(_MAX_NOTHING, 0, -1):
            kind = RELATED_TO_NOTHING.get(tuple(self.word(j) for j in range(length)))
            if kind is not None:
                self.i += length
                anything = Entity(generic=True, words=["anything"])
                self.current.relations.append(RelationTerm(kind, anything, negated=not self._take_negation()))
                return True
        return False

    def _stranded(self) -> bool:
        """ "the plate the bottle is standing on": a clause about a landmark that rests on the object, its
        preposition at the very end; the object is under the landmark."""
        start = 1 if self.word() in ("that", "which") else 0
        if not self.current.words or self.current is not self.root or self.word(start) not in DETERMINERS:
            return False
        words = [t.text for t in self.t[self.i :]]
        end = next((len(e) for e in STRANDED_ENDS if tuple(words[-len(e) :]) == e), 0)
        be = next((k for k in range(start + 2, len(words) - end) if words[k] in BE_WORDS), None)
        if not end or be is None:
            return False
        del self.t[self.i + be :]  # "is standing on": said of the landmark, which the relation now carries
        self.i += start
        landmark = Entity()
        self._attach_relation("under", landmark)
        self.current = landmark
        return True

    def _with_on_top(self) -> bool:
        """ "the book with the cup on top": the landmark sits between the opener and a tail that closes it."""
        for length in (2, 1):
            kind = WITH_PHRASES.get(tuple(self.word(j) for j in range(length)))
            if kind is None:
                continue
            for start in range(length + 1, length + 6):
                for tail in WITH_TAILS:
                    if tuple(self.word(start + j) for j in range(len(tail))) == tail:
                        del self.t[self.i + start : self.i + start + len(tail)]
                        self.i += length
                        if self.word() in WITH_NEGATIONS:  # "with no mug on it", "with nothing on top"
                            self.negate_next = True
                            self.i += self.word() != "nothing"
                        landmark = Entity()
                        self._attach_relation(kind, landmark)
                        self.current = landmark
                        return True
        for length in (2, 1):
            if tuple(self.word(j) for j in range(length)) in WITH_GROUP_PHRASES and self._plural_after(
                length
            ):
                self.i += length
                landmark = Entity()
                self._attach_relation("with", landmark)
                self.current = landmark
                return True
        if self.word() == "with" and self.current is self.root and self.current.words:
            # "the plate with the banana": the banana on it or beside it; the words stay in the phrase too,
            # for a part the table does not show as an object ("the mug with the lid")
            end = next((k for k, t in enumerate(self.t[self.i + 1 :], self.i + 1) if t.pos == "NOUN"), None)
            if end is not None:
                landmark = _Scanner(self.t[self.i + 1 : end + 1]).parse()
                self.root.relations.append(RelationTerm("has", landmark))
        return False

    def _plural_after(self, k: int) -> bool:
        """True when the first noun from k tokens ahead, past determiners, counts and colours, is plural."""
        for tok in self.t[self.i + k : self.i + k + 5]:
            if tok.text in DETERMINERS or tok.text in COUNT_WORDS or tok.pos == "ADJ":
                continue
            return tok.pos == "NOUN" and tok.lemma != tok.text
        return False

    def _without(self) -> bool:
        """ "the plate without a banana", "the tray without anything (on it)": nothing of that kind on it."""
        for start in range(1, 6):
            for tail in WITH_TAILS:
                if tuple(self.word(start + j) for j in range(len(tail))) == tail:
                    del self.t[self.i + start : self.i + start + len(tail)]
                    break
        self.i += 1
        self.negate_next = True
        landmark = Entity()
        self._attach_relation("under", landmark)
        self.current = landmark
        return True

    def _attach_relation(self, kind: str, landmark: Entity) -> None:
        term = RelationTerm(kind, landmark, negated=self._take_negation())
        self.current.relations.append(term)
        self.open_between = term if kind == "between" else None

    def _second_landmark(self) -> bool:
        """ "between the cup and the bowl": "and" opens the second landmark of the open "between"."""
        if self.word() != "and" or self.open_between is None:
            return False
        self.i += 1
        self.open_between.second = Entity()
        self.current = self.open_between.second
        self.open_between = None
        return True

    def _superlative(self) -> bool:
        w0 = self.word()
        frame: Frame = None
        if w0.endswith("most") and w0 not in SUPERLATIVES and w0[:-4].rstrip("-") in DIRECTION_MEASURE:
            measure = DIRECTION_MEASURE[w0[:-4].rstrip("-")]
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
            if target in DIRECTION_MEASURE and (w0 in EXTREME_WORDS or target not in ("near", "far")):
                measure = DIRECTION_MEASURE[target]  # "furthest to the left", "nearest the front"
                self.i += j + 1
            elif target in VIEWER_WORDS or target == "" or j == 1:
                # "closest to me", "the nearest cup": nearest the viewer; "furthest from you": away
                measure = ("y", -1) if w0 in CLOSEST_WORDS else ("y", +1)
                frame = _frame_of([target])
                self.i += j + 1 if target in VIEWER_WORDS else 1
            else:  # "closest to the bowl", "nearest the plate": nearest a landmark
                self.i += 2 if self.word(1) in ("to", "from") else 1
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
        self.current.superlatives.append(Superlative(*measure, negated=self._take_negation(), frame=frame))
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
        while self.word(j) in COMPARATIVE_WORDS or (j and self.word(j) in ("to", "the")):
            j += 1  # "closer to the top", "more to the left": the direction after the comparative
        if j and self.word(j) not in DIRECTION_WORDS:
            j = 0
        words: list[str] = []
        while (
            self.word(j) in LOCATION_FILLER or self.word(j) in DIRECTION_WORDS or self.word(j) in CORNER_WORDS
        ) and self._match_relation(j) is None:
            if self.word(j) in DIRECTION_WORDS and self.word(j + 1) == "most":
                break  # "left most": a superlative
            words.append(self.word(j))
            j += 1
        spatial = [w for w in words if w in DIRECTION_WORDS or w in CORNER_WORDS]
        if not spatial or spatial == ["far"]:
            return False
        # trailing fillers ("on the left of") belong to what follows, unless "of the table"
        while words and words[-1] not in DIRECTION_WORDS and words[-1] not in _LOCATION_ENDS:
            words.pop()
            j -= 1
        if self.word(j) == "of" and self.word(j + 1) == "the" and self.word(j + 2) in TABLE_WORDS:
            j += 3
        elif self.word(j) == "of" and self.word(j + 1) in TABLE_WORDS:
            j += 2
        self.i += j
        term = _location_term(spatial, negated=self._take_negation(), frame=_frame_of(words))
        self.current.locations.append(term)
        return True

    def _count(self) -> bool:
        """ "of the three", "of the two cups": how many candidates there are, which grounding knows."""
        j = 1 if self.word() == "of" else 0
        while self.word(j) in ("the", "these", "those"):
            j += 1
        if self.word(j) not in COUNT_WORDS:
            return False
        self.i += j + 1
        return True

    def _color(self) -> bool:
        lighter = SHADES.get(self.word(), 0.0)  # "light blue", "dark-blue": a shade word before the hue
        k = (2 if self.word(1) == "-" else 1) if lighter else 0
        word = self.word(k)
        color = canonical_color(word) or ish_hue(word)  # "bluish", "reddish": the hue, said loosely
        if color is None:
            return False
        self.i += k
        if word in NOUN_COLORS and not self._noun_follows():
            self.i -= k
            return False  # "the orange to the right of ...": the fruit, not the colour
        self.i += 1
        self._skip("-", "colored", "coloured", "ish", "ish-")
        term = ColorTerm(color, negated=self._take_negation(), shade=lighter or shade(word))
        self.current.colors.append(term)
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

    def _negation_reaches_on(self) -> bool:
        """ "not the banana on the plate": a leading negation covers the relation after the noun."""
        described = self.current.words or self.current.colors or self.current.generic
        return not described and self._match_relation(1) is not None

    def _noun(self) -> bool:
        tok = self.t[self.i]
        if tok.text in POSSESSIVES and self.word(1) not in PLACE_NOUNS:
            self.i += 1  # "my mobile": the mobile
            return True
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
            and tok.text not in _NOT_NOUNS_AFTER_ARTICLE
        )
        if (
            after_article
            or tok.pos in ("NOUN", "PROPN", "ADJ", "VERB", "X", "NUM", "ADV")
            or (tok.pos in ("ADP", "PART") and self.current.words)
        ):
            if tok.pos == "ADV" and tok.text in _ADVERB_FILLER:
                self.i += 1
                return True
            said_of_the_head = tok.pos == "ADJ" and bool(self.current.words)  # "the glass that isn't clear"
            if (
                self.negate_next
                and (tok.pos in ("NOUN", "PROPN") or said_of_the_head)
                and not self._negation_reaches_on()
            ):
                # "the red thing that isn't the mug", "not the hammer, the other one": not that kind;
                # "the can that is not soup": not what the words say of it
                self.current.excluded = " ".join(filter(None, [self.current.excluded, tok.lemma]))
                self._take_negation()
                self.i += 1
                return True
            self.current.words.append(tok.lemma if tok.pos == "NOUN" else tok.text)
            self.i += 1
            return True
        return False


_PLACE_NOUNS = frozenset(["side", "end", "edge"])
_LOCATION_ENDS = frozenset(["side", "corner", "end", "edge", "hand"])  # "the left hand spoon"
_NOT_NOUNS_AFTER_ARTICLE = frozenset(
    [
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
        "and",
    ]
)
_ADVERB_FILLER = frozenset(["please", "just", "very", "really", "also", "too", "then", "either"])


def _frame_of(words: list[str]) -> Frame:
    if any(w in SPEAKER_WORDS for w in words):
        return "speaker"
    if any(w in LISTENER_WORDS for w in words):
        return "listener"
    return None


def _location_term(spatial: list[str], negated: bool, frame: Frame = None) -> LocationTerm:
    rows = {ROW_WORDS[w] for w in spatial if w in ROW_WORDS}
    cols = {COL_WORDS[w] for w in spatial if w in COL_WORDS}
    middle = any(w in MIDDLE_WORDS for w in spatial)
    if "far" in spatial and not cols and not rows:
        rows = {0}
    if any(w in CORNER_WORDS for w in spatial):  # "the corner", "the left corner": rows / cols at an edge
        rows, cols = rows or {0, 2}, cols or {0, 2}
    elif middle:
        if cols and not rows:
            rows = {1}
        elif (rows and not cols) or (not rows and not cols):
            cols = {1}
    return LocationTerm(
        rows=frozenset(rows) or None,
        cols=frozenset(cols) or None,
        text=" ".join(spatial),
        negated=negated,
        frame=frame,
        middle=middle and all(w in MIDDLE_WORDS for w in spatial),
    )


# a relation to the table or to a person is a place on the table: kind -> (rows, cols)
_FRAME_LOCATION = {
    "left": (None, {0}),
    "right": (None, {2}),
    "front": ({2}, None),
    "behind": ({0}, None),
    "near": ({2}, None),
    "on": ({2}, None),  # "on your side"
    "among": ({2}, None),
    "far": ({0}, None),  # "away from you"
}


def _frame_landmarks_to_locations(entity: Entity) -> None:
    """ "left of the table" is a location, and "near me" means the speaker's side: not relations."""
    kept = []
    for rel in entity.relations:
        lm = rel.landmark
        words = set(lm.words)
        plain = not (lm.colors or lm.locations or lm.relations or lm.superlatives or lm.anaphor)
        on_table = bool(words & TABLE_WORDS) and plain
        at_viewer = bool(words & VIEWER_WORDS) and plain
        if (on_table and rel.kind not in ("left", "right", "front", "behind")) or (
            at_viewer and rel.kind not in _FRAME_LOCATION
        ):
            continue  # "on the table", "near the table", "under me" say nothing
        if on_table or at_viewer:
            rows, cols = _FRAME_LOCATION[rel.kind]
            entity.locations.append(
                LocationTerm(
                    frozenset(rows) if rows else None,
                    frozenset(cols) if cols else None,
                    text=f"{rel.kind} of the {'table' if on_table else 'viewer'}",
                    negated=rel.negated,
                    frame=None if on_table else _frame_of(lm.words),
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
    entity.relations = [
        r
        for r in entity.relations
        if r.landmark.phrase != phrase and (r.second is None or r.second.phrase != phrase)
    ]
    entity.superlatives = [
        s for s in entity.superlatives if s.landmark is None or s.landmark.phrase != phrase
    ]
    removed = len(entity.relations) + len(entity.superlatives) < before
    for rel in entity.relations:
        removed |= drop_landmarks(rel.landmark, phrase)
    for alt in entity.alternatives:
        removed |= drop_landmarks(alt, phrase)
    return removed


def walk(entity: Entity):
    """The entity, its alternatives and every landmark below them, depth first."""
    yield entity
    for rel in entity.relations:
        yield from walk(rel.landmark)
        if rel.second is not None:
            yield from walk(rel.second)
    for sup in entity.superlatives:
        if sup.landmark is not None:
            yield from walk(sup.landmark)
    for alt in entity.alternatives:
        yield from walk(alt)


def _finish_phrase(entity: Entity) -> None:
    """Turn the leftover content words into the self-referential phrase (or None when only generic).

    "something to drink from" keeps its clause; "the cup of" loses the dangling preposition; "the cup
    you can see through" is the cup, a clause about the viewer following its noun.
    """
    words = list(entity.words)
    viewer = next((k for k, w in enumerate(words) if w in VIEWER_WORDS), None)
    if viewer and any(w not in GENERIC_NOUNS for w in words[:viewer]):
        words = words[:viewer]
    if any(w in VIEWER_WORDS for w in words) or any(w in TABLE_WORDS for w in words):
        entity.phrase = None
        return
    content = [w for w in words if w not in GENERIC_NOUNS]
    if not content:
        entity.phrase = None
        return
    has_clause = any(w in ("to", "for", "from", "with") for w in words)
    if not has_clause:
        while words and words[-1] in ("of", "to", "from", "with", "for", "up", "off", "and"):
            words.pop()
        words = [w for w in words if w not in GENERIC_NOUNS]
    entity.phrase = " ".join(words) or None


# -- readings that share words -------------------------------------------------------------------


def _share_head(entity: Entity) -> None:
    """ "the black or red pen": a reading that names no kind takes the head noun of the nearest one that does.

    English puts the head last ("black or red pen"), so later readings are asked first; the trailing
    location and relations of that reading come with it unless the reading has its own.
    """
    readings = [entity, *entity.alternatives]
    for k, reading in enumerate(readings):
        if reading.phrase is not None or reading.anaphor or reading.other:
            continue
        donors = [r for r in readings[k + 1 :] + readings[:k][::-1] if r.phrase is not None]
        if donors:
            reading.phrase = donors[0].phrase
            reading.generic = False
            if not (reading.locations or reading.relations or reading.superlatives):
                reading.locations = list(donors[0].locations)
                reading.relations = list(donors[0].relations)
                reading.superlatives = list(donors[0].superlatives)


def _other_landmarks_take_the_kind(entity: Entity) -> None:
    """ "the spoon left of the other one": the landmark is another object of the described kind."""
    landmarks = [r.landmark for r in entity.relations] + [r.second for r in entity.relations if r.second]
    landmarks += [s.landmark for s in entity.superlatives if s.landmark is not None]
    for landmark in landmarks:
        if landmark.other and landmark.phrase is None and entity.phrase is not None:
            landmark.phrase = entity.phrase
            landmark.generic = False


# -- entry point -----------------------------------------------------------------------------------


def tokens_of(text: str) -> list[_Token]:
    """spaCy tokens of ``text``, lower-cased, with punctuation dropped, run-together words split
    ("lefthand", "lightblue") and slips of the closed word classes respelled ("gren", "rigth")."""
    doc = load_nlp()(text.lower())
    tokens = [_Token(t.text, t.pos_, t.lemma_) for t in doc if not t.is_punct and not t.is_space]
    tokens = [part for tok in tokens for part in _split(tok)]
    return [_respelled(tok, tokens[k + 1] if k + 1 < len(tokens) else None) for k, tok in enumerate(tokens)]


# the closed word classes a slip is read back onto: colours and directions
CLOSED_WORDS = frozenset(COLORS) | frozenset(COLOR_SYNONYMS) | frozenset(ROW_WORDS) | frozenset(COL_WORDS)
CLOSED_WORDS |= MIDDLE_WORDS


def _split(tok: _Token) -> list[_Token]:
    """A word that is not English but two closed-class words run together, as those two words."""
    if is_english(tok.text):
        return [tok]
    parts = split_color_compound(tok.text)
    if parts is None:
        cuts = [
            (tok.text[:cut], tok.text[cut:])
            for cut in range(3, len(tok.text) - 2)
            if tok.text[:cut] in DIRECTION_WORDS and tok.text[cut:] in DIRECTION_COMPOUND_TAILS
        ]
        parts = cuts[0] if cuts else None
    return [tok] if parts is None else [_Token(w, "ADJ", w) for w in parts]


def _respelled(tok: _Token, following: _Token | None) -> _Token:
    """``tok``, or the one colour or direction word it is a slip of (``respelled``)."""
    meant = respelled(tok.text, before_noun=following is not None and following.pos in ("NOUN", "PROPN"))
    return tok if meant == tok.text else _Token(meant, "ADJ", meant)


def respelled(word: str, *, before_noun: bool = False) -> str:
    """``word``, or the one colour or direction word it is a slip of: a letter dropped or two swapped
    ("gren", "rigth"), or before a noun one letter of a colour of 5 letters or more changed ("the grean
    cup"; of 28,358 one-letter slips of the household names that are not English, 15 read as another
    closed word by the first rule, "bown" as brown, 27 by both, scripts/slip_risk.py). An English word
    is a slip only as a swap of neighbouring letters before a noun ("the bleu toothbrush")."""
    if word in CLOSED_WORDS:
        return word
    if not is_english(word):
        # a dropped letter or a swap; a changed letter makes slips of names too ("eray"), so only onto a
        # colour of 5 letters or more and before a noun ("the grean cup")
        meant = [
            w
            for w in CLOSED_WORDS
            if is_dropped_or_swapped(word, w)
            or (before_noun and canonical_color(w) is not None and is_changed_colour(word, w))
        ]
    elif before_noun:
        meant = [w for w in CLOSED_WORDS if canonical_color(w) is not None and is_swap(word, w)]
    else:
        meant = []
    if len({canonical_color(w) or w for w in meant}) != 1:
        return word  # no slip, or a slip of two different words ("pnk": pink or punk is no guess)
    return meant[0]


def strip_request(tokens: list[_Token]) -> list[_Token]:
    """Drop the request around the object phrase: "could you please give me ..." and "... for me"."""
    i = 0
    while i < len(tokens) and (tokens[i].text in REQUEST_WORDS or tokens[i].pos in ("AUX", "INTJ", "SCONJ")):
        if tokens[i].text == "it" or (tokens[i].text in ("that", "this") and i + 1 < len(tokens)):
            break
        i += 1
    end = len(tokens)
    for tail in sorted(REQUEST_TAILS, key=len, reverse=True):
        if end - i > len(tail) and tuple(t.text for t in tokens[end - len(tail) : end]) == tail:
            end -= len(tail)
            break
    return tokens[i:end]


def parse_expression(text: str, *, allow_anaphora: bool = False) -> Entity:
    """Decompose ``text`` into an Entity; InstructionError when it describes no object at all."""
    if not isinstance(text, str) or not text.strip():
        raise InstructionError("the instruction is empty: say which object you mean, e.g. 'give me the cup'")
    taken_back, said = split_correction(withdrawn_opening(text))
    entity = _Scanner(strip_request(tokens_of(said))).parse()
    if taken_back and not entity.phrase and set(entity.words) <= {"one", "ones"} and not entity.other:
        # "the cup on the right... no wait, the left one": the correction keeps the kind it did not repeat
        kind = _Scanner(strip_request(tokens_of(taken_back))).parse().phrase
        entity = replace(entity, phrase=kind, generic=entity.generic and not kind)
    for rel in entity.relations:
        if entity.excluded and rel.landmark.anaphor and not rel.landmark.phrase:
            rel.landmark = Entity(phrase=entity.excluded)  # "not the fork, the spoon left of it": the fork
    if entity.is_empty or (entity.anaphor and not allow_anaphora and not entity.phrase):
        raise InstructionError(
            f"{text.strip()!r} does not describe an object: name it, give its colour or say where it is"
        )
    return entity
