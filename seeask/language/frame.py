"""The speaker's frame: "on my left", "nearest to you", "near me", "left of the table".

A spatial word said with a viewer word is from that person's side (``Frame``); the grounder maps the
frame onto the scene's viewpoint. A relation whose landmark is the table or a person is no relation to
an object but a place on the table, so it becomes a location.
"""

from __future__ import annotations

from seeask.language.entity import SIDE_PLACES, Entity, Frame, LocationTerm
from seeask.language.lexicon import LISTENER_WORDS, SPEAKER_WORDS, VIEWER_WORDS


def frame_of(words: list[str]) -> Frame:
    """Whose side ``words`` speak from: "my left" the speaker's, "your side" the listener's, else None."""
    if any(w in SPEAKER_WORDS for w in words):
        return "speaker"
    if any(w in LISTENER_WORDS for w in words):
        return "listener"
    return None


# a relation to the table or to a person is a place on the table: kind -> (rows, cols)
_FRAME_LOCATION = {
    **SIDE_PLACES,
    "near": ({2}, None),
    "on": ({2}, None),  # "on your side"
    "among": ({2}, None),
    "far": ({0}, None),  # "away from you"
}


def frame_landmarks_to_locations(entity: Entity, workspace: frozenset[str]) -> None:
    """ "left of the table" is a location, and "near me" means the speaker's side: not relations."""
    kept = []
    for rel in entity.relations:
        lm = rel.landmark
        words = set(lm.words)
        plain = not (lm.colors or lm.locations or lm.relations or lm.superlatives or lm.anaphor)
        on_table = bool(words & workspace) and plain
        at_viewer = bool(words & VIEWER_WORDS) and plain
        if (on_table and rel.kind not in SIDE_PLACES) or (at_viewer and rel.kind not in _FRAME_LOCATION):
            continue  # "on the table", "near the table", "under me" say nothing
        if on_table or at_viewer:
            text = f"{rel.kind} of the {'table' if on_table else 'viewer'}"
            frame = None if on_table else frame_of(lm.words)
            entity.locations.append(_place(rel.kind, text, rel.negated, frame))
        else:
            kept.append(rel)
    entity.relations = kept


def _place(kind: str, text: str, negated: bool, frame: Frame = None) -> LocationTerm:
    """The place on the table a relation to the table or a viewer names."""
    rows, cols = _FRAME_LOCATION[kind]
    return LocationTerm(
        frozenset(rows) if rows else None,
        frozenset(cols) if cols else None,
        text=text,
        negated=negated,
        frame=frame,
    )
