import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import seeask
from seeask.grounding import Grounder, NothingMatchesError


def top(scene, text):
    probs = seeask.ground(scene, text)
    assert abs(sum(probs.values()) - 1) < 1e-9
    return max(probs, key=probs.get), probs


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the red cup", "cup-red"),
        ("the cup on the right", "cup-green"),
        ("the cup in front of the bowl", "cup-blue"),
        ("the leftmost cup", "cup-red"),
        ("the second cup from the right", "cup-blue"),
        ("the cup closest to the bottle", "cup-green"),
        ("the cup below the apple", "cup-red"),
        ("the green bottle", "bottle"),
        ("the biggest thing", "bowl"),
        ("some fruit", "apple"),
        ("the green thing at the front", "cup-green"),
        ("the cup left of the cup left of the green cup", "cup-red"),
    ],
)
def test_grounding_finds_the_object(three_cups, text, expected):
    assert top(three_cups, text)[0] == expected


def test_an_ambiguous_instruction_spreads_over_the_candidates(three_cups):
    _, probs = top(three_cups, "give me the cup")
    cups = [probs[k] for k in ("cup-red", "cup-blue", "cup-green")]
    assert max(cups) - min(cups) < 0.02 and sum(cups) > 0.9


def test_negation_removes_the_negated(three_cups):
    _, probs = top(three_cups, "the cup that is not red")
    assert probs["cup-red"] < 0.05 and probs["cup-blue"] > 0.4 and probs["cup-green"] > 0.4


def test_nested_relations_use_the_inner_landmark(example_scenes):
    scene = example_scenes["mugs_and_bowls"]
    # "at the back" / "at the front" pick the landmark bowl, and the relation then picks the mug
    assert top(scene, "the mug right of the bowl at the front")[0] == "mug-blue"
    assert top(scene, "the mug left of the bowl at the back")[0] == "mug-white"


def test_3d_scene_uses_positions(example_scenes):
    scene = example_scenes["bottles_3d"]
    assert top(scene, "the bottle behind the can")[0] == "bottle-blue"
    assert top(scene, "the white bottle")[0] == "bottle-white"
    assert top(scene, "the soda can")[0] == "can"


def test_user_viewpoint_flips_left_and_right(three_cups):
    probs = seeask.ground(three_cups, "the cup on the left", viewpoint="user")
    assert max(probs, key=probs.get) == "cup-green"


@pytest.mark.parametrize("text", ["the stapler", "asdf", "blah blah", "the stapler next to the cup"])
def test_nothing_matching_is_an_instruction_error(three_cups, text):
    with pytest.raises(NothingMatchesError, match="nothing in the scene looks like"):
        seeask.ground(three_cups, text)


def test_a_kin_of_a_runner_up_label_nothing_looks_like_is_refused_not_looped_on():
    """The word "cherry" is kin (a fruit) of "apple", which perception gave only as a tray's runner-up label:
    no object looks like a cherry, so the robot says what it sees (it once retried forever)."""
    scene = seeask.Scene.from_dict(
        {
            "objects": [
                {"id": "tray", "labels": {"tray": 0.95, "apple": 0.05}, "box": [0, 0, 50, 50]},
                {"id": "mug", "label": "mug", "box": [100, 0, 150, 50]},
            ]
        }
    )
    with pytest.raises(NothingMatchesError, match="nothing in the scene looks like 'cherry'"):
        seeask.ground(scene, "pick up the cherry one")


def test_a_landmark_nothing_looks_like_is_left_out_and_the_rest_grounded(three_cups):
    """Issue 24's floor: "the cup next to the stapler" is a cup, and the grounder says what it left out."""
    entity, probs = Grounder(three_cups).understand("the red cup next to the stapler")
    assert entity.unseen == ["stapler"] and not entity.relations
    assert three_cups.ids[int(np.argmax(probs))] == "cup-red"


@pytest.mark.parametrize("text", ["", "hello", "please"])
def test_empty_instructions_are_errors(three_cups, text):
    with pytest.raises(seeask.InstructionError):
        seeask.ground(three_cups, text)


@settings(max_examples=120, deadline=None)
@given(
    st.text(max_size=60)
    | st.lists(
        st.sampled_from(
            [
                "the",
                "red",
                "cup",
                "left",
                "of",
                "not",
                "bowl",
                "behind",
                "second",
                "from",
                "right",
                "biggest",
                "it",
                "other",
                "one",
                "next",
                "to",
                "in",
                "front",
                "green",
                "thing",
                "closest",
                "me",
            ]
        ),
        max_size=10,
    ).map(" ".join)
)
def test_grounding_never_raises_anything_but_instruction_errors(three_cups, text):
    try:
        probs = seeask.ground(three_cups, text)
    except seeask.InstructionError:
        return
    values = np.array(list(probs.values()))
    assert np.all(values > 0) and abs(values.sum() - 1) < 1e-9


@pytest.mark.parametrize(
    "text",
    [
        "the cup on the left",
        "the cup behind the bottle",
        "the cup on the bowl",
        "the cup between the apple and the bowl",
        "the cup far from the green cup",
        "the leftmost cup at the back next to the apple",
        "the cup that is not green on the right",
    ],
)
def test_no_spatial_term_zeroes_an_object_of_the_named_kind(three_cups, text):
    _, probs = top(three_cups, text)
    cups = [probs[k] for k in ("cup-red", "cup-blue", "cup-green")]
    assert min(cups) > 5e-3  # every cup stays possible: a wrong word is recoverable
    assert max(probs, key=probs.get).startswith("cup")


def test_locations_rank_within_the_workspace_not_the_image(three_cups):
    # the bowl and the apple share the back row; "the thing at the back on the left" is the apple
    assert top(three_cups, "the thing at the back on the left")[0] == "apple"
    assert top(three_cups, "the object in the middle at the back")[0] == "bowl"
