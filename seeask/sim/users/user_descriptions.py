"""How a simulated person singles an object out in words: its colour, its place, a landmark, what it rests on.

A description is said only once the person's own reading of the real table (``user_language``) takes it
to mean that object alone, so nobody says "the left cup" where two cups stand on the left.
"""

from __future__ import annotations

import numpy as np

from seeask.sim.users.user_colors import nearest_names, seen_basic
from seeask.sim.users.user_geometry import DIRECTIONS
from seeask.sim.users.user_language import Reader
from seeask.sim.users.user_phrases import (
    GROUP_PLACES,
    LITERAL_CELLS,
    LITERAL_RELATION,
    SAID_DIRECTION,
    TABLE_PLACES,
    pick,
)
from seeask.sim.users.user_profiles import UserProfile
from seeask.sim.world.tabletop import TABLE_X, TABLE_Y, World


class Describer:
    """The words one person has for the objects of the real table. ``target`` is the object they mean and
    ``kin`` the objects of its kind (an instruction may leave those ambiguous on purpose); words are drawn
    from the person's own random stream ``rng``."""

    def __init__(
        self,
        world: World,
        reader: Reader,
        profile: UserProfile,
        rng: np.random.Generator,
        target: int,
        kin: list[int],
    ):
        self.world, self.reader, self.profile, self.rng = world, reader, profile, rng
        self.target, self.kin = target, kin

    def say_color(self, i: int) -> str:
        """What this person calls the colour of object ``i`` as they see it (``name``)."""
        return self.name(self.world.objects[i].rgb)

    def name(self, rgb: tuple[int, int, int]) -> str:
        """What this person calls a colour they see: one of the survey's ``color_names`` names nearest to
        it ("scarlet", "battleship grey"), or with a profile of 0 its basic term ("red", "grey")."""
        k = 0 if self.profile.literal else self.profile.color_names
        if k == 0:
            return seen_basic(tuple(rgb))
        return pick(self.rng, list(nearest_names(tuple(rgb), k)))

    def describe(self, i: int, kinds: tuple[str, ...] | None = None) -> str | None:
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
        if kind == "color":
            seen = self.reader.colors[i]
            if seen in self.profile.unnamed_colors:
                return []
            return [(f"the {seen} one", f"the {self.say_color(i)} one")]
        if kind == "location":
            if self.profile.literal:
                cell = self.table_cell(i)
                side = "left" if cell.endswith("left") else "right" if cell.endswith("right") else None
                text = f"the one on the {side}" if side else f"the one {LITERAL_CELLS[cell][0]}"
                return [(text, text)]
            place = self.group_place(i)
            if place is None:
                return []
            said = pick(self.rng, GROUP_PLACES[place])
            return [(said, said)]
        if kind == "relation":
            return [(f"the one {words}", f"the one {words}") for words in self._relations(i)]
        if kind == "stacking":
            return [(f"the one {words}", f"the one {words}") for _, _, words in self._contacts(i)]
        raise ValueError(f"unknown kind of description {kind!r}")

    def group_place(self, i: int | None = None) -> tuple[str, ...] | None:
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

    def relation_words(self, i: int | None = None, prefer_ambiguous: bool = False) -> str | None:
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
                        LITERAL_RELATION[rel] if self.profile.literal else pick(self.rng, SAID_DIRECTION[rel])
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
        kin = [k for k in self.kin if k != i] if i == self.target else []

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
        name = self.world.objects[y].category.name
        for words in (f"the {name}", f"the {self.reader.colors[y]} {name}"):
            if self.reader.read(words).unique == y:
                return words
        return None

    # -- the real table -------------------------------------------------------------------------------

    def table_cell(self, i: int | None = None) -> str:
        """Which ninth of the real table an object stands in (the old users' cells, on the table)."""
        x, y = self.reader.layout.xy[self.target if i is None else i]
        col = min(int(3 * (x - TABLE_X[0]) / (TABLE_X[1] - TABLE_X[0])), 2)
        row = min(int(3 * (TABLE_Y[1] - y) / (TABLE_Y[1] - TABLE_Y[0])), 2)
        return list(LITERAL_CELLS)[3 * max(row, 0) + max(col, 0)]

    def table_place(self) -> str | None:
        """ "at the back of the table, on the left": the parts of the table it is clearly in."""
        layout = self.reader.layout
        parts = [pl for pl in ("back", "front", "left", "right") if layout.on_table(self.target, pl) is True]
        if not parts and layout.on_table(self.target, "middle") is True:
            parts = ["middle"]
        if not parts:
            return None
        return ", ".join(pick(self.rng, TABLE_PLACES[pl]) for pl in parts)
