"""The simulated scorer is open-vocabulary on the language side (real MiniLM embeddings)."""

import numpy as np
import pytest

from seeask.language.embeddings import default_embedder
from seeask.perception.simulated import SimulatedScorer
from seeask.scene import Scene

KINDS = ["cup", "mug", "banana", "apple", "bottle", "bowl"]


@pytest.fixture(scope="module")
def scorer():
    scene = Scene.from_dict(
        {"objects": [{"id": k, "label": k, "box": [i * 10, 0, i * 10 + 5, 5]} for i, k in enumerate(KINDS)]}
    )
    return SimulatedScorer(scene)


def fit(scorer, text):
    return dict(zip(KINDS, scorer.match([text])[0], strict=True))


def test_it_keeps_the_scorer_contract(scorer):
    fits = scorer.match(["mug", "banana", "something to eat"])
    assert fits.shape == (3, len(KINDS)) and np.all((fits >= 0) & (fits <= 1))
    assert KINDS[int(fits[0].argmax())] == "mug" and KINDS[int(fits[1].argmax())] == "banana"
    coloured = SimulatedScorer(
        Scene.from_dict(
            {
                "objects": [
                    {
                        "id": "a",
                        "label": "mug",
                        "box": [0, 0, 5, 5],
                        "attributes": {"color": {"red": 0.8, "blue": 0.2}},
                    },
                    {"id": "b", "label": "mug", "box": [9, 0, 14, 5], "attributes": {"color": "green"}},
                ]
            }
        )
    )
    colours = coloured.attribute_distribution("color", ["red", "blue", "green"])
    assert colours.shape == (2, 3) and np.allclose(colours.sum(axis=1), 1)
    assert colours[0, 0] > colours[0, 1] > colours[0, 2] and colours[1].argmax() == 2
    yes = coloured.attribute_yes("color", ["red", "green"])
    assert yes.shape == (2, 2) and np.all((yes > 0) & (yes < 1))
    assert yes[0, 0] > 0.5 > yes[1, 0] and yes[1, 1] > 0.5 > yes[0, 1]


def test_the_mug_prefers_the_mug_to_the_related_cup_and_both_to_bananas(scorer):
    f = fit(scorer, "mug")
    assert f["mug"] > 0.9
    assert f["mug"] > 10 * f["cup"]  # the very noun outranks a merely related one
    assert f["cup"] > 10 * max(f["banana"], f["apple"])


def fits_on(labels, text):
    scene = Scene.from_dict(
        {"objects": [{"id": k, "label": k, "box": [i * 10, 0, i * 10 + 5, 5]} for i, k in enumerate(labels)]}
    )
    return dict(zip(labels, SimulatedScorer(scene).match([text])[0], strict=True))


def test_with_no_mug_on_the_table_the_mug_fits_the_cup():
    f = fits_on(["cup", "banana", "apple", "bottle", "bowl"], "mug")
    assert f["cup"] > 0.5 and f["cup"] > 2 * max(f["bowl"], f["bottle"])  # a stand-in: confirm it
    assert max(fits_on(["banana", "apple", "bowl"], "mug").values()) < 0.1  # nothing fits a mug at all


def test_some_fruit_prefers_the_apple_and_banana_to_tableware(scorer):
    f = fit(scorer, "some fruit")
    assert min(f["apple"], f["banana"]) > 5 * max(f["cup"], f["mug"], f["bowl"])


def test_something_to_drink_from_prefers_cups_and_bottles(scorer):
    f = fit(scorer, "something to drink from")
    assert min(f["cup"], f["mug"], f["bottle"]) > 2 * max(f["banana"], f["apple"], f["bowl"])


@pytest.mark.parametrize("absent", ["stapler", "asdf", "qwerty zxcv", "lorem ipsum"])
def test_things_not_on_the_table_fit_nothing(scorer, absent):
    assert scorer.match([absent]).max() < 0.1


def test_colours_come_from_attributes_description_or_label():
    scene = Scene.from_dict(
        {
            "objects": [
                {
                    "id": "a",
                    "label": "cup",
                    "box": [0, 0, 5, 5],
                    "attributes": {"color": {"blue": 0.8, "purple": 0.2}},
                },
                {"id": "b", "label": "mug", "box": [10, 0, 15, 5], "description": "a red ceramic mug"},
                {"id": "c", "label": "green apple", "box": [20, 0, 25, 5]},
                {"id": "d", "label": "bowl", "box": [30, 0, 35, 5]},
            ]
        }
    )
    from seeask.vocabulary import COLORS

    dist = SimulatedScorer(scene).attribute_distribution("color", COLORS)
    assert np.allclose(dist.sum(axis=1), 1)
    top = [COLORS[i] for i in dist.argmax(axis=1)]
    assert top[:3] == ["blue", "red", "green"]
    assert dist[0, COLORS.index("purple")] > dist[0, COLORS.index("red")]
    assert np.allclose(dist[3], 1 / len(COLORS))  # nothing known: uniform


def test_embeddings_are_cached_and_batched():
    embedder = default_embedder()
    embedder.encode(["a cached phrase"])
    before = len(embedder._cache)
    embedder.encode(["a cached phrase", "a cached phrase"])
    assert len(embedder._cache) == before
    v = embedder.encode(["left", "on the left side"])
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0)
