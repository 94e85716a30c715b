"""Locations on the table: "on the left", "at the back right", "in the corner", "the middle one",
"closer to the top", "on the far left hand side of the table".

A run of direction and filler words becomes a LocationTerm: the rows and columns of the workspace's 3x3
grid it names, which grounding blends with a ranking among the candidates.
"""

from __future__ import annotations

from seeask.language.entity import Frame, LocationTerm
from seeask.language.frame import frame_of
from seeask.language.lexicon import (
    COL_WORDS,
    COMPARATIVE_WORDS,
    CORNER_WORDS,
    DIRECTION_WORDS,
    HALFWAY_WORDS,
    LOCATION_FILLER,
    MIDDLE_WORDS,
    PILE_WORDS,
    ROW_WORDS,
)
from seeask.language.relations import match_relation
from seeask.language.scanner import Rule, Scanner

# "the left hand spoon", "the middle row"
_LOCATION_ENDS = frozenset(["side", "corner", "end", "edge", "hand", "row", "rows", "column", "columns"])


def _location(s: Scanner) -> bool:
    j = 0
    while s.word(j) in COMPARATIVE_WORDS or (j and s.word(j) in ("to", "the")):
        j += 1  # "closer to the top", "more to the left": the direction after the comparative
    if j and s.word(j) not in DIRECTION_WORDS:
        j = 0
    words: list[str] = []
    while (
        s.word(j) in LOCATION_FILLER or s.word(j) in DIRECTION_WORDS or s.word(j) in CORNER_WORDS
    ) and match_relation(s, j) is None:
        if s.word(j) in DIRECTION_WORDS and s.word(j + 1) in ("most", "sized", "size"):
            break  # "left most": a superlative; "middle-sized": a size
        words.append(s.word(j))
        j += 1
    spatial = [w for w in words if w in DIRECTION_WORDS or w in CORNER_WORDS]
    if not spatial or spatial == ["far"]:
        return False
    # trailing fillers ("on the left of") belong to what follows, unless "of the table"
    while words and words[-1] not in DIRECTION_WORDS and words[-1] not in _LOCATION_ENDS:
        words.pop()
        j -= 1
    places = s.workspace | PILE_WORDS  # "on the left of the table", "at the bottom of the pile"
    if s.word(j) == "of" and s.word(j + 1) == "the" and s.word(j + 2) in places:
        j += 3
    elif s.word(j) == "of" and s.word(j + 1) in places:
        j += 2
    s.i += j
    term = _location_term(spatial, negated=s.take_negation(), frame=frame_of(words), line=_line_of(words))
    s.current.locations.append(term)
    return True


def _line_of(words: list[str]) -> str | None:
    """ "row" or "column" when the words name one ("the middle row", "the left column")."""
    if any(w in ("row", "rows") for w in words):
        return "row"
    return "column" if any(w in ("column", "columns") for w in words) else None


def _location_term(
    spatial: list[str], negated: bool, frame: Frame = None, line: str | None = None
) -> LocationTerm:
    """The grid region the spatial words name; "middle" is resolved against the other words, and
    against the line they name ("the middle row" is the middle from front to back)."""
    rows = {ROW_WORDS[w] for w in spatial if w in ROW_WORDS}
    cols = {COL_WORDS[w] for w in spatial if w in COL_WORDS}
    middle = any(w in MIDDLE_WORDS for w in spatial)
    axis_named = True
    if any(w in HALFWAY_WORDS for w in spatial):  # "halfway back": the middle of that axis
        rows, cols = ({1} if rows or not cols else set()), ({1} if cols else set())
    elif middle and line == "row":  # "the middle row": the middle from front to back
        rows = {1}
    elif middle and line == "column":
        cols = {1}
    else:
        axis_named = False
    if "far" in spatial and not cols and not rows:
        rows = {0}
    if any(w in CORNER_WORDS for w in spatial):  # "the corner", "the left corner": rows / cols at an edge
        rows, cols = rows or {0, 2}, cols or {0, 2}
    elif middle and not axis_named:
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
        middle=middle and not axis_named and all(w in MIDDLE_WORDS for w in spatial),
    )


RULES = (Rule(100, _location),)
