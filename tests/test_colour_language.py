"""Lightness words on colours (issue 8): "light blue" is told from navy, "dark blue" from light blue.

Four mugs: navy, light blue, plain blue, red (annotated colours, as written). The expected mug of every
phrase is the one whose annotation a person would pick.
"""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

import seeask
from seeask.vocabulary import COLORS, SHADES, color_weights

MUGS = {
    "image": {"width": 640, "height": 480},
    "objects": [
        {"id": "mug-navy", "label": "mug", "box": [10, 10, 60, 60], "attributes": {"color": "navy"}},
        {"id": "mug-light", "label": "mug", "box": [110, 10, 160, 60], "attributes": {"color": "light blue"}},
        {"id": "mug-blue", "label": "mug", "box": [210, 10, 260, 60], "attributes": {"color": "blue"}},
        {"id": "mug-red", "label": "mug", "box": [310, 10, 360, 60], "attributes": {"color": "red"}},
    ],
}


@pytest.fixture(scope="module")
def mugs() -> seeask.Scene:
    return seeask.Scene.from_dict(MUGS)


@pytest.mark.parametrize(
    ("text", "meant", "least"),
    [
        ("the light blue mug", "mug-light", "mug-navy"),
        ("the pale blue mug", "mug-light", "mug-navy"),
        ("the light-blue mug", "mug-light", "mug-navy"),
        ("the navy mug", "mug-navy", "mug-light"),
        ("the dark blue mug", "mug-navy", "mug-light"),
        ("the deep blue mug", "mug-navy", "mug-light"),
    ],
)
def test_a_lightness_word_prefers_the_object_of_that_shade(mugs, text, meant, least):
    probs = seeask.ground(mugs, text)
    assert max(probs, key=probs.get) == meant, probs
    assert probs[least] < 0.5 * probs["mug-blue"] < probs[meant], probs  # plain blue sits between
    assert probs["mug-red"] < 0.02


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ("the lighter blue mug", "mug-light"),
        ("the lightest blue mug", "mug-light"),
        ("the palest blue mug", "mug-light"),
        ("the darker blue mug", "mug-navy"),
        ("the blue mug, the darker one", "mug-navy"),
        ("the darkest mug", "mug-navy"),
        ("the darkest of the blue mugs", "mug-navy"),
    ],
)
def test_lighter_and_darker_rank_the_named_kind_by_shade(mugs, text, meant):
    """A comparative of lightness ranks the objects the rest of the phrase names: of the blue mugs the
    light blue one is the lighter, the navy one the darker (plain blue between them)."""
    probs = seeask.ground(mugs, text)
    assert max(probs, key=probs.get) == meant, probs
    assert probs["mug-red"] < 0.1, probs


def test_plain_blue_still_fits_every_blue_mug(mugs):
    probs = seeask.ground(mugs, "the blue mug")
    assert min(probs["mug-navy"], probs["mug-light"], probs["mug-blue"]) > 10 * probs["mug-red"]


def test_navy_is_kept_as_written_and_still_answers_blue():
    scene = seeask.Scene.from_dict(MUGS)
    assert scene.objects[0].attributes["color"] == {"navy": 1.0}
    agent = seeask.Agent(scene)
    color = agent.grounder.concepts.color
    assert int(color[0].argmax()) == COLORS.index("blue")  # "What colour is it?": blue


@pytest.mark.parametrize(
    ("text", "description"),
    [
        ("navy", "navy"),
        ("it's navy", "navy"),
        ("sky blue", "sky blue"),
        ("baby blue", "baby blue"),
        ("light blue", "light blue"),
        ("lightblue", "lightblue"),
        ("dark blue", "dark blue"),
        ("blue", None),
        ("bluish", None),
        ("kind of blue", None),
    ],
)
def test_a_shade_answering_what_colour_is_blue_and_keeps_its_shade(text, description):
    """The options are the 13 colours: "navy" answers blue, and the shade stays as the description."""
    answer = seeask.parse_answer(text, COLORS)
    assert (answer.response, answer.description) == ("blue", description)


@pytest.mark.parametrize(
    ("answer", "meant", "least"),
    [
        ("navy", "mug-navy", "mug-light"),
        ("sky blue", "mug-light", "mug-navy"),
        ("lightblue", "mug-light", "mug-navy"),
    ],
)
def test_a_shade_as_the_answer_to_what_colour_picks_that_shade(mugs, answer, meant, least):
    agent = seeask.Agent(mugs)
    agent.listen("the mug")
    agent.ask(next(i for i, q in enumerate(agent.questions) if q.outcomes == COLORS))
    agent.observe(answer)
    belief = agent.belief
    assert max(belief, key=belief.get) == meant, belief
    assert belief[least] < belief["mug-blue"] < belief[meant] and belief["mug-red"] < 0.05, belief


@given(
    st.sampled_from([c for c in COLORS if c not in ("white", "black", "gray")]),
    st.sampled_from(sorted(SHADES)),
)
def test_shaded_weights_stay_a_distribution_led_by_the_hue(hue, word):
    weights = color_weights(f"{word} {hue}")
    assert sum(weights.values()) == pytest.approx(1.0)
    assert max(weights, key=weights.get) == hue
    tone = "white" if SHADES[word] > 0 else "black"
    assert weights[tone] > 0
