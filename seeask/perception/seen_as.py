"""What the detector saw of an object, the key under which a word taught in one session is kept for the
next: its label and its colour.

The packaged detector calls a pencil "scissors"; once a person has taught the robot that this black
"scissors" is a pencil, a later photo's black "scissors" is likely the same kind of thing. A kept word
names, from the start of a session, every object seen the same way: the same most probable label (never
the reserved ``"unknown"``) and the same most probable colour (or none, where no colour was read).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from seeask.scene import Scene, SceneObject


@dataclass(frozen=True)
class SeenAs:
    label: str
    color: str | None


def seen_as(obj: SceneObject) -> SeenAs:
    """The object's most probable real label and colour, as the detector and the colour reader gave them."""
    label = obj.name  # the likeliest real label, "object" when only "unknown" has mass (scene.spoken_name)
    color = obj.attributes.get("color")
    if isinstance(color, dict) and color:
        color = max(color.items(), key=lambda kv: kv[1])[0]
    return SeenAs(label, color if isinstance(color, str) else None)


def words_for(scene: Scene, kept: Iterable[tuple[str, SeenAs]]) -> dict[str, list[str]]:
    """{word: ids of the objects seen as it was}, for the kept (word, seen-as) entries that name any."""
    seen = [seen_as(obj) for obj in scene.objects]
    out: dict[str, list[str]] = {}
    for word, key in kept:
        ids = [obj.id for obj, s in zip(scene.objects, seen, strict=True) if s == key]
        if ids:
            out[word] = sorted({*out.get(word, []), *ids})
    return out
