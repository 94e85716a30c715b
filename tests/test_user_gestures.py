"""Users read the robot's pointing as people do: a direction seen with angular error, on the real table.

Expectations come from the test's own geometry (true footprint centres and distances), never from the
users' reading code; the published error is taken from ``user_pointing`` only to run users at it.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from seeask.action import Action
from seeask.sim.users.simulated_user import SimulatedUser
from seeask.sim.users.user_pointing import PUBLISHED_ERROR_DEG, Gesture
from seeask.sim.users.user_profiles import PROFILES
from seeask.sim.world.catalogue import BY_NAME as CATEGORIES
from seeask.sim.world.tabletop import TrueObject, World

BY_NAME = {p.name: p for p in PROFILES}
POINT = Action("point", "Is it this one?")
_WHICH = re.compile(r"\bwhich\b|not sure|don't know which")


def _said(reply: str) -> str:
    """yes | no | which, as a reader of the transcript takes a reply to "Is it this one?"."""
    text = reply.lower()
    if _WHICH.search(text):
        return "which"
    return (
        "yes" if re.match(r"(uh, |um, |well, |hmm, )?(yes|yeah|yep|y\b|that's right|correct)", text) else "no"
    )


def _huddle(gap: float = 0.01) -> World:
    """Five red cans in a row across the middle of the table, ``gap`` metres between outlines, and a
    plate far off at the front left."""
    mug = CATEGORIES["can"]
    step = max(mug.size[:2]) + gap
    mugs = [TrueObject(f"can-{k + 1}", mug, "red", ((k - 2) * step, 0.6, 0.0), 0.0) for k in range(5)]
    plate = TrueObject("plate-1", CATEGORIES["plate"], "white", (-0.35, 0.3, 0.0), 0.0)
    return World(7, (*mugs, plate))


def _at(world: World, i: int) -> Gesture:
    return Gesture(world.objects[i].position)


def _replies(world: World, target: int, pointed: int, error: float, profile: str, n: int = 300) -> list[str]:
    user = BY_NAME[profile]
    return [
        _said(
            SimulatedUser(
                world, world.objects[target].id, user, seed=s, error_rate=0.0, gesture_error=error
            ).reply(POINT, _at(world, pointed))
        )
        for s in range(n)
    ]


def test_a_gesture_into_a_tight_group_is_sometimes_misread_at_the_published_error_and_never_at_zero():
    world = _huddle()
    exact = _replies(world, 2, 2, 0.0, "terse")
    assert exact == ["yes"] * len(exact)
    published = _replies(world, 2, 2, PUBLISHED_ERROR_DEG, "terse")
    wrong = sum(r != "yes" for r in published) / len(published)
    assert 0.1 < wrong < 0.9, wrong  # look-alikes 1 cm apart: people often cannot tell which one
    assert "which" in published and "no" in published  # some ask, some take a neighbour


def test_a_gesture_at_a_neighbour_is_sometimes_taken_for_the_target():
    world = _huddle()
    assert _replies(world, 2, 3, 0.0, "terse") == ["no"] * 300
    assert "yes" in _replies(world, 2, 3, PUBLISHED_ERROR_DEG, "terse")


def test_misreadings_grow_with_the_error_and_with_how_close_the_look_alikes_stand():
    def misread(world: World, error: float) -> float:
        return float(np.mean([r != "yes" for r in _replies(world, 2, 2, error, "hurried")]))

    tight, apart = _huddle(0.01), _huddle(0.12)
    assert misread(tight, 1.0) < misread(tight, PUBLISHED_ERROR_DEG) < misread(tight, 10.0)
    assert misread(apart, PUBLISHED_ERROR_DEG) < misread(tight, PUBLISHED_ERROR_DEG)
    assert misread(apart, PUBLISHED_ERROR_DEG) < 0.1  # 12 cm apart, a 3-degree error rarely matters


def test_what_a_person_takes_a_gesture_for_is_a_near_object():
    world = _huddle()
    centre = np.array(world.objects[2].position[:2])
    taken = []
    for s in range(400):
        user = SimulatedUser(world, "can-3", BY_NAME["terse"], seed=s, gesture_error=PUBLISHED_ERROR_DEG)
        seen = user.seen_pointing_at(_at(world, 2))
        taken += [] if seen.nearest is None else [seen.nearest]
        assert seen.nearest is None or seen.nearest in seen.in_cone
    far = [i for i in taken if np.linalg.norm(np.array(world.objects[i].position[:2]) - centre) > 0.25]
    assert len(set(taken)) >= 3 and not far  # neighbours, never the plate across the table


def test_who_asks_which_one_is_the_profiles_trait():
    world = _huddle()
    asked = {
        name: np.mean([r == "which" for r in _replies(world, 2, 2, PUBLISHED_ERROR_DEG, name)])
        for name in ("hesitant", "hurried")
    }
    assert asked["hesitant"] > asked["hurried"] + 0.1, asked
    literal = _replies(world, 2, 2, PUBLISHED_ERROR_DEG, "literal")
    assert "which" in literal  # said in the old users' words: "I'm not sure"


def test_a_gesture_at_the_bare_table_points_at_nothing():
    world = _huddle()
    bare = Gesture((0.35, 0.85, 0.0))  # 25 cm and more from every object
    for profile in ("terse", "literal"):
        user = SimulatedUser(world, "can-3", BY_NAME[profile], seed=1, error_rate=0.0, gesture_error=0.0)
        assert user.seen_pointing_at(bare).nearest is None
        assert _said(user.reply(POINT, bare)) == "no"


def test_a_gesture_at_a_cup_on_a_tray_means_the_cup_and_at_the_tray_the_tray():
    tray, cup = CATEGORIES["tray"], CATEGORIES["cup"]
    world = World(
        8,
        (
            TrueObject("tray-1", tray, "brown", (0.0, 0.6, 0.0), 0.0),
            TrueObject("cup-1", cup, "blue", (0.02, 0.61, tray.size[2]), 0.0, rests_on="tray-1"),
        ),
    )
    user = SimulatedUser(world, "cup-1", BY_NAME["terse"], gesture_error=0.0)
    assert user.seen_pointing_at(_at(world, 1)).nearest == 1
    assert user.seen_pointing_at(_at(world, 0)).nearest == 0


def test_gesture_error_must_be_an_angle():
    world = _huddle()
    for bad in (-1.0, 91.0, float("nan")):
        with pytest.raises(ValueError, match="gesture_error"):
            SimulatedUser(world, "can-1", BY_NAME["terse"], gesture_error=bad)
