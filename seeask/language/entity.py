"""The parsed structure of a referring expression: an Entity and the terms grounding multiplies.

The construction modules of ``seeask.language`` build it; grounding, the planner and the answer parser
read it. It holds no parsing logic, so any layer above language can import it without the scanner.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

# Whose side a spatial word is said from: the configured viewpoint (None), the person speaking ("me",
# "my left"), or the robot spoken to ("you", "your side"). The grounder maps these onto the scene.
Frame = Literal["speaker", "listener"] | None


@dataclass
class ColorTerm:
    color: str
    negated: bool = False
    shade: float = 0.0  # lighter (+) or darker (-) than the hue: "light blue" +1, "navy" -1


@dataclass
class LightnessTerm:
    """ "the dark one", "a light dot", "the pale mug": a colour said by its lightness alone, without a hue:
    x's colour is darker (side -1) or lighter (+1) than a middle grey."""

    side: int
    negated: bool = False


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
    """The rank-th most extreme object along ``measure``: x, y, area, height, light, edge (the distance
    to the table's edge) or near (a landmark); with ``sign`` 0 the one in the middle ("a medium one")."""

    measure: str
    sign: int
    rank: int = 1
    within: bool = False  # one of the ``rank`` most extreme, not the rank-th: "of the two small mugs"
    # a size said as a place on its scale ("big", not "biggest"): the share of the candidates' range at
    # that end it names (tiny 0.2, small 0.5); grounding reads it so beside another rank, which then
    # ranks among them ("the darkest big dot")
    scale: float | None = None
    landmark: Entity | None = None
    negated: bool = False
    frame: Frame = None


@dataclass
class Entity:
    """One object description: the target, or a landmark of a relation."""

    phrase: str | None = None  # self-referential text matched by the scorer, colours and space removed
    colors: list[ColorTerm] = field(default_factory=list)
    lightness: list[LightnessTerm] = field(default_factory=list)
    locations: list[LocationTerm] = field(default_factory=list)
    relations: list[RelationTerm] = field(default_factory=list)
    superlatives: list[Superlative] = field(default_factory=list)
    generic: bool = False  # "the thing", "something": names no kind but is a real reference
    anaphor: bool = False  # "it", "that one": the object under discussion
    other: bool = False  # "the other one": not the object under discussion (or, as a landmark, the target)
    alternatives: list[Entity] = field(default_factory=list)  # "... or ...": other readings, any may hold
    excluded: str | None = None  # "the fruit that's not an orange": a kind the object is not
    words: list[str] = field(default_factory=list)  # unconsumed content tokens, kept in order
    # what was said but gives no evidence: words or phrases no construction could read ("parallel to"),
    # and, once grounded, words of the phrase that named nothing in the scene
    ignored: list[str] = field(default_factory=list)
    unseen: list[str] = field(default_factory=list)  # landmarks nothing in the scene looks like, dropped

    @property
    def is_empty(self) -> bool:
        return not (
            self.phrase
            or self.colors
            or self.lightness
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
        parts += [("not " if t.negated else "") + ("light" if t.side > 0 else "dark") for t in self.lightness]
        parts += [("not " if loc.negated else "") + loc.text + _at(loc.frame) for loc in self.locations]
        parts += [
            f"{'not ' if s.negated else ''}{s.measure}{'+' if s.sign > 0 else '-' if s.sign else '='}"
            + f"{'<=' if s.within else '#'}{s.rank}{_at(s.frame)}"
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


# the place on the table each side of a landmark is, (rows, cols) of the 3x3 grid: "left of the table"
SIDE_PLACES: dict[str, tuple[set[int] | None, set[int] | None]] = {
    "left": (None, {0}),
    "right": (None, {2}),
    "front": ({2}, None),
    "behind": ({0}, None),
}


def drop_landmarks(entity: Entity, phrase: str) -> bool:
    """Leave out every landmark ``phrase`` names; True when one was there.

    Used when perception cannot see a landmark: the rest of the description still says which object is
    meant ("the pillow near the plant", no plant in view, is the pillow), and a side or the middle of
    what is out of sight is that place on the table, which is what holds the objects and is rarely
    seen itself ("the bottle in the middle of the top shelf", "the cup on the left of the counter").
    """
    found = False
    for node in list(walk(entity)):
        kept = []
        for rel in node.relations:
            if rel.landmark.phrase != phrase and (rel.second is None or rel.second.phrase != phrase):
                kept.append(rel)
                continue
            found = True
            if rel.kind in SIDE_PLACES:
                rows, cols = SIDE_PLACES[rel.kind]
                node.locations.append(
                    LocationTerm(
                        frozenset(rows) if rows else None,
                        frozenset(cols) if cols else None,
                        rel.kind,
                        rel.negated,
                    )
                )
            elif rel.kind == "among" and rel.second is None:  # "in the middle of the shelf"
                node.locations.append(LocationTerm(None, frozenset([1]), "middle", rel.negated, middle=True))
        node.relations = kept
        before = len(node.superlatives)
        node.superlatives = [
            s for s in node.superlatives if s.landmark is None or s.landmark.phrase != phrase
        ]
        found |= len(node.superlatives) < before
    return found


def names_anything(entity: Entity) -> bool:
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


def rank_order(superlatives: list[Superlative]) -> list[Superlative]:
    """The order ranks narrow the candidates in: sizes on their scale and counted sets first ("the darker
    of the two small mugs", "the darkest big dot"), then the ranks, the one said nearest the noun first
    ("the darkest big dot": among the big dots, the darkest)."""
    first = [s for s in superlatives if s.within or s.scale is not None]
    return first + [s for s in reversed(superlatives) if s not in first]
