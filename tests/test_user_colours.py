"""Users see colours as the renderer paints them and name them with the XKCD colour survey's words.

The oracles are independent of the users' code: scikit-image's CIELAB and CIEDE2000, matplotlib's copy of
the survey table, and the agent's own word lists only to show the users say more than those.
"""

from __future__ import annotations

import re

import numpy as np
from matplotlib._color_data import XKCD_COLORS
from skimage.color import deltaE_ciede2000, rgb2lab

from seeask.action import Action
from seeask.sim.users.simulated_user import SimulatedUser
from seeask.sim.users.user_colors import delta_e_2000, seen_basic, srgb_to_lab
from seeask.sim.users.user_phrases import COLOR_ANSWERS
from seeask.sim.users.user_profiles import PROFILES
from seeask.sim.world.catalogue import CATALOGUE
from seeask.sim.world.tabletop import generate_world, paint
from seeask.vocabulary import COLOR_SYNONYMS, COLORS

BY_NAME = {p.name: p for p in PROFILES}
PEOPLE = [p for p in PROFILES if not p.literal]
WHAT_COLOUR = Action("ask", "What colour is it?", "what_color")
SURVEY = {k.removeprefix("xkcd:"): v for k, v in XKCD_COLORS.items()}
AGENTS_WORDS = set(COLORS) | set(COLOR_SYNONYMS)


def _survey_lab(names) -> np.ndarray:
    rgb = np.array([[int(SURVEY[n][i : i + 2], 16) for i in (1, 3, 5)] for n in names]) / 255.0
    return rgb2lab(rgb.reshape(-1, 1, 3)).reshape(-1, 3)


def _colour_word(reply: str) -> str:
    """The colour word of a reply to "What colour is it?", by the reply templates."""
    for template in sorted(COLOR_ANSWERS, key=len, reverse=True):  # "{c}" alone fits anything: last
        m = re.fullmatch(re.escape(template).replace(re.escape("{c}"), "(?P<c>.+)"), reply)
        if m:
            return m.group("c")
    raise AssertionError(f"not a colour answer: {reply!r}")


def _said_colours(profiles, worlds: int = 40) -> list[tuple[str, str]]:
    """(painted colour, word said) for every target of ``worlds`` worlds, asked by each profile."""
    out = []
    for seed in range(worlds):
        world = generate_world(seed, style="severe")
        for o in world.objects:
            for k, profile in enumerate(profiles):
                quiet = profile.__class__(**{**profile.__dict__, "unsure_rate": 0.0, "off_topic_rate": 0.0})
                user = SimulatedUser(world, o.id, quiet, seed=k, error_rate=0.0)
                if o.color.replace("gray", "grey") in profile.unnamed_colors:
                    continue
                out.append((o.color, _colour_word(user.reply(WHAT_COLOUR))))
    return out


def test_the_colour_difference_is_ciede2000_in_cielab():
    rng = np.random.default_rng(0)
    a = rng.uniform([0, -100, -100], [100, 100, 100], (2000, 3))
    b = rng.uniform([0, -100, -100], [100, 100, 100], (2000, 3))
    a[:50, 1:] = 0  # achromatic colours take their own branch of the formula
    assert np.allclose(delta_e_2000(a, b), deltaE_ciede2000(a, b), atol=1e-9)
    assert abs(delta_e_2000([50, 2.6772, -79.7751], [50, 0, -82.7485]) - 2.0425) < 1e-4  # Sharma's pair 1
    rgb = rng.integers(0, 256, (500, 3))
    assert np.allclose(srgb_to_lab(rgb), rgb2lab(rgb.reshape(-1, 1, 3) / 255.0).reshape(-1, 3), atol=0.01)


def test_users_see_each_painted_colour_as_its_own_basic_colour():
    painted = {c for category in CATALOGUE for c in category.colors}
    assert {c: seen_basic(paint(c)) for c in painted} == {c: c.replace("gray", "grey") for c in painted}


def test_users_say_survey_names_beyond_the_agents_colour_words():
    said = _said_colours(PEOPLE)
    words = {w for _, w in said}
    assert words <= set(SURVEY), words - set(SURVEY)
    beyond = words - AGENTS_WORDS
    assert len(beyond) >= 20, beyond  # "scarlet" is the agent's too; "kelley green", "milk chocolate" are not
    assert sum(w not in AGENTS_WORDS for _, w in said) > 0.2 * len(said)


def test_each_colour_word_is_one_of_the_survey_names_nearest_the_painted_colour():
    names = sorted(SURVEY)
    lab = _survey_lab(names)
    allowed = {}
    for painted in {c for c, _ in _said_colours(PEOPLE, worlds=10)}:
        seen = rgb2lab(np.array(paint(painted)).reshape(1, 1, 3) / 255.0).reshape(3)
        nearest = np.argsort(deltaE_ciede2000(np.broadcast_to(seen, lab.shape), lab))[:5]
        allowed[painted] = {names[i] for i in nearest} | {painted.replace("gray", "grey")}
    for painted, word in _said_colours(PEOPLE, worlds=10):
        assert word in allowed[painted], (painted, word, allowed[painted])


def test_a_plain_namer_says_basic_words_and_a_fine_one_varies():
    basic = {c.replace("gray", "grey") for c in COLORS}
    plain = {w for _, w in _said_colours([BY_NAME["terse"]], worlds=15)}
    assert plain <= basic, plain - basic
    fine = _said_colours([BY_NAME["colour-minded"]], worlds=15)
    per_colour = {}
    for painted, word in fine:
        per_colour.setdefault(painted, set()).add(word)
    assert max(len(w) for w in per_colour.values()) >= 3  # one colour, several names across objects
