"""Spatial language as people use it on a cluttered table: relative locations, stacking, proximity and
sets, the speaker's frame, "the other X", ordinals, disjunctions, and answers that locate among the
objects under discussion. Every scene is built here by hand, with its expected object chosen by looking
at the geometry, not by running the grounder."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import seeask
from seeask.grounding import Grounder
from seeask.language.expression import parse_expression

WIDE = {"width": 1920, "height": 1080}


def scene_of(objects, image=WIDE):
    """objects: (id, label, box) or (id, label, box, extra-fields dict)."""
    out = []
    for obj in objects:
        oid, label, box, *extra = obj
        out.append({"id": oid, "label": label, "box": list(box), **(extra[0] if extra else {})})
    return seeask.Scene.from_dict({"image": image, "objects": out})


def best(scene, text, **kw):
    probs = seeask.ground(scene, text, **kw)
    return max(probs, key=probs.get), probs


# -- relative locations ----------------------------------------------------------------------------

# everything lies in the middle band of a wide photo; the apple is the highest object in the image
CENTRAL = scene_of(
    [
        ("knife-upper", "knife", (800, 480, 900, 510)),
        ("knife-lower", "knife", (820, 560, 920, 590)),
        ("apple", "apple", (1000, 300, 1050, 350)),
        ("fork-left", "fork", (650, 520, 690, 600)),
        ("fork-middle", "fork", (880, 600, 920, 680)),
        ("fork-right", "fork", (1100, 500, 1140, 580)),
    ]
)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the upper knife", "knife-upper"),
        ("the knife at the top", "knife-upper"),
        ("the lower knife", "knife-lower"),
        ("the knife at the bottom", "knife-lower"),
        ("the left fork", "fork-left"),
        ("the fork on the left side", "fork-left"),
        ("the fork on the right", "fork-right"),
        ("the middle fork", "fork-middle"),
        ("the fork in the middle", "fork-middle"),
    ],
)
def test_relative_location_ranks_among_the_named_kind_in_a_wide_photo(text, expected):
    target, probs = best(CENTRAL, text)
    assert target == expected and probs[expected] > 0.8


def test_upper_knife_is_not_overtaken_by_an_apple_near_the_top():
    _, probs = best(CENTRAL, "the upper knife")
    assert probs["apple"] < 0.05 < probs["knife-lower"] * 10


def test_location_evidence_is_soft_for_the_named_kind():
    # the lower knife does not fit "upper", but it is a knife: it keeps a probability far above zero
    _, probs = best(CENTRAL, "the upper knife")
    assert probs["knife-lower"] > 1e-3


def test_workspace_grid_spans_the_objects_not_the_canvas():
    # three cups clustered in the central third of a wide photo: the workspace grid still has a left
    # and a right column, so the grid alone (no candidates to rank: one cup each side of a bowl) works
    scene = scene_of(
        [
            ("cup-a", "cup", (700, 500, 760, 560)),
            ("bowl", "bowl", (900, 500, 1000, 560)),
            ("cup-b", "cup", (1150, 500, 1210, 560)),
        ]
    )
    cells = Grounder(scene).concepts.cells
    assert cells[0, :, 0].sum() > 0.9 and cells[2, :, 2].sum() > 0.9 and cells[1, :, 1].sum() > 0.9
    assert best(scene, "the thing on the right")[0] == "cup-b"
    assert best(scene, "the object in the centre")[0] == "bowl"


def test_corner_locations_use_both_axes():
    scene = scene_of(
        [
            ("cup-bl", "cup", (700, 600, 760, 660)),
            ("cup-tl", "cup", (700, 400, 760, 460)),
            ("cup-br", "cup", (1000, 600, 1060, 660)),
            ("cup-tr", "cup", (1000, 400, 1060, 460)),
        ]
    )
    assert best(scene, "the cup in the bottom-left corner")[0] == "cup-bl"
    assert best(scene, "the top right cup")[0] == "cup-tr"
    assert best(scene, "the cup at the back on the left")[0] == "cup-tl"


# -- answers locate among the objects under discussion ----------------------------------------------

UTENSILS = scene_of(
    [
        ("spoon-left", "spoon", (850, 500, 880, 600)),
        ("spoon-right", "spoon", (950, 500, 980, 600)),
        ("knife", "knife", (1150, 500, 1180, 600)),  # at the right edge of the table
        ("plate", "plate", (700, 480, 820, 560)),
    ]
)


def test_answer_the_one_on_the_right_after_the_spoon_picks_the_right_spoon():
    agent = seeask.Agent(UTENSILS)
    agent.instruct("give me the spoon")
    action = agent.answer("the one on the right")
    belief = agent.belief
    assert max(belief, key=belief.get) == "spoon-right"
    assert belief["spoon-right"] > 2 * belief["knife"]
    while action.kind != "grasp":
        action = agent.answer("yes" if action.target == "spoon-right" else "no, the one on the right")
    assert action.target == "spoon-right"


def test_generic_description_ranks_among_the_context_not_the_whole_table():
    grounder = Grounder(UTENSILS)
    entity = parse_expression("the one on the right", allow_anaphora=True)
    spoons = np.array([0.5, 0.5, 0.0, 0.0])
    with_context = grounder.likelihood(entity, context=spoons)
    without = grounder.likelihood(entity)
    assert with_context[1] > 3 * with_context[0]  # the right-hand one of the spoons
    assert without[2] > 3 * without[1]  # over the whole table the knife is the right-hand object
    assert with_context[1] > 5 * without[1]


# -- stacking and contact --------------------------------------------------------------------------

STACKED = scene_of(
    [
        ("tray", "tray", (100, 300, 500, 500)),
        ("fork", "fork", (200, 380, 400, 420)),  # lies flat inside the tray's box
        ("mug", "mug", (420, 200, 480, 460)),  # stands on the tray's right end, its top above the tray
        ("bottle", "bottle", (600, 150, 660, 380)),  # stands alone
        ("book", "book", (700, 350, 900, 450)),
        ("cup", "cup", (760, 270, 820, 400)),  # stands on the book
        ("plate", "plate", (1000, 380, 1200, 460)),
    ],
    image={"width": 1300, "height": 600},
)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the fork on the tray", "fork"),
        ("the thing lying on the tray", "fork"),
        ("the mug on top of the tray", "mug"),
        ("the tray under the mug", "tray"),
        ("the object underneath the fork", "tray"),
        ("the book with the cup on top", "book"),
        ("the thing that has the cup on it", "book"),
        ("the cup sitting on the book", "cup"),
        ("the thing on the book", "cup"),
        ("the one beneath the cup", "book"),
    ],
)
def test_stacking_from_boxes(text, expected):
    assert best(STACKED, text)[0] == expected


def test_under_a_thing_that_rests_on_nothing_is_below_it_in_the_image():
    """A bowl behind a row of cups, on nothing: "the cup under the bowl" is the cup below it in the photo,
    as "below" reads; where the landmark rests on something, "under" stays the thing it rests on."""
    scene = scene_of(
        [
            ("cup-l", "cup", (90, 320, 170, 420)),
            ("cup-m", "cup", (280, 320, 360, 420)),
            ("cup-r", "cup", (470, 320, 550, 420)),
            ("bowl", "bowl", (250, 110, 390, 200)),
        ],
        image={"width": 640, "height": 480},
    )
    for word in ("under", "underneath", "beneath", "below"):
        assert best(scene, f"the cup {word} the bowl")[0] == "cup-m", word
    assert best(STACKED, "the thing under the cup")[0] == "book"  # the cup stands on the book


def test_stacking_needs_the_base_on_the_supporter():
    on = Grounder(STACKED).concepts.on
    ids = STACKED.ids
    fork, tray, bottle, cup, book = (ids.index(k) for k in ("fork", "tray", "bottle", "cup", "book"))
    assert on[fork, tray] > 0.8 and on[cup, book] > 0.8
    assert on[tray, fork] < 0.05 and on[book, cup] < 0.05  # the supporter is not on what it supports
    assert on[bottle].max() < 0.05  # standing alone


def test_stacking_from_3d_heights():
    # boxes overlap for all three (a camera looking down); heights say the apple rests on the plate
    scene = scene_of(
        [
            ("plate", "plate", (400, 300, 600, 400), {"position": [0.0, 0.5, 0.01]}),
            ("apple", "apple", (460, 280, 540, 360), {"position": [0.01, 0.5, 0.06]}),
            ("cup", "cup", (470, 250, 560, 380), {"position": [0.3, 0.5, 0.05]}),
        ],
        image={"width": 800, "height": 600},
    )
    assert best(scene, "the thing on the plate")[0] == "apple"
    assert best(scene, "the one under the apple")[0] == "plate"
    _, probs = best(scene, "the thing on the plate")
    assert probs["cup"] < 0.05  # high up, but beside the plate, not over it


# -- proximity and sets ----------------------------------------------------------------------------

ROW = scene_of(
    [
        ("cup-a", "cup", (130, 500, 190, 560)),
        ("plate", "plate", (200, 500, 300, 560)),
        ("cup-b", "cup", (340, 500, 400, 560)),
        ("bowl-1", "bowl", (600, 500, 700, 560)),
        ("cup-c", "cup", (740, 500, 800, 560)),
        ("bowl-2", "bowl", (840, 500, 940, 560)),
        ("cup-d", "cup", (1400, 500, 1460, 560)),
    ]
)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the cup between the two bowls", "cup-c"),
        ("the cup between the plate and the bowl", "cup-b"),
        ("the cup in between the bowls", "cup-c"),
        ("the cup among the bowls", "cup-c"),
        ("the cup closest to the plate", "cup-a"),
        ("the cup far from the plate", "cup-d"),
        ("the cup furthest from the plate", "cup-d"),
        ("the cup away from the bowls", "cup-d"),
    ],
)
def test_proximity_and_sets(text, expected):
    assert best(ROW, text)[0] == expected


def test_closest_to_beats_the_other_side():
    _, probs = best(ROW, "the cup next to the plate")
    assert probs["cup-a"] + probs["cup-b"] > 0.9 and probs["cup-d"] < 0.02


# a bowl left of two red apples, a bowl right of them and left of a green apple, all in one row
COUNTED = scene_of(
    [
        ("bowl-left", "bowl", (100, 500, 220, 580), {"attributes": {"color": "white"}}),
        ("apple-1", "apple", (400, 510, 460, 570), {"attributes": {"color": "red"}}),
        ("apple-2", "apple", (520, 510, 580, 570), {"attributes": {"color": "red"}}),
        ("bowl-right", "bowl", (760, 500, 880, 580), {"attributes": {"color": "white"}}),
        ("apple-3", "apple", (1200, 510, 1260, 570), {"attributes": {"color": "green"}}),
    ]
)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the bowl left of the two red apples", "bowl-left"),
        ("the bowl to the right of two red apples", "bowl-right"),
        ("the bowl on the left of 2 red apples", "bowl-left"),
        ("grab the white bowl just right of the two red apples", "bowl-right"),
    ],
)
def test_a_counted_landmark_with_a_colour_is_the_landmark_not_the_head(text, expected):
    assert parse_expression(text).phrase == "bowl"
    assert best(COUNTED, text)[0] == expected


# -- the speaker's frame ---------------------------------------------------------------------------

# the camera (and the robot) look from the image bottom; in viewpoint "user" the user stands opposite
FRAMED = scene_of(
    [
        ("mug-front-left", "mug", (700, 700, 760, 780)),
        ("mug-back-right", "mug", (1100, 300, 1160, 380)),
    ]
)


@pytest.mark.parametrize(
    ("text", "robot", "user"),
    [
        ("the mug nearest to me", "mug-front-left", "mug-back-right"),
        ("the mug near me", "mug-front-left", "mug-back-right"),
        ("the mug away from you", "mug-back-right", "mug-back-right"),  # "you": the robot, in both
        ("the mug close to your side", "mug-front-left", "mug-front-left"),
        ("the mug on your left", "mug-front-left", "mug-front-left"),
        ("the mug on my right", "mug-back-right", "mug-front-left"),
        ("the mug on the left", "mug-front-left", "mug-back-right"),
        ("the mug furthest from me", "mug-back-right", "mug-front-left"),
    ],
)
def test_speaker_frame_in_both_viewpoints(text, robot, user):
    assert best(FRAMED, text)[0] == robot
    assert best(FRAMED, text, viewpoint="user")[0] == user


def test_agent_config_viewpoint_reaches_the_speaker_frame():
    agent = seeask.Agent(FRAMED, config=seeask.AgentConfig(viewpoint="user", interaction=False))
    assert agent.instruct("the mug nearest to me").target == "mug-back-right"


# -- the other X, ordinals -------------------------------------------------------------------------

MUGS = scene_of(
    [
        ("mug-left", "mug", (700, 500, 760, 560)),
        ("mug-right", "mug", (1000, 500, 1060, 560)),
        ("bowl", "bowl", (850, 500, 950, 560)),
    ]
)


def test_the_mug_right_of_the_other_mug():
    target, probs = best(MUGS, "the mug right of the other mug")
    assert target == "mug-right" and probs["mug-right"] > 0.8
    assert best(MUGS, "the mug to the left of the other mug")[0] == "mug-left"


def test_the_other_mug_without_an_antecedent_leaves_the_choice_open():
    # nothing is under discussion yet, so "the other mug" is a mug and the robot must ask which
    _, probs = best(MUGS, "the other mug")
    assert abs(probs["mug-left"] - probs["mug-right"]) < 0.02 and probs["bowl"] < 0.05


def test_the_other_one_in_an_answer_is_the_other_of_the_kind():
    grounder = Grounder(MUGS)
    fit = grounder.likelihood(parse_expression("the other one", allow_anaphora=True), antecedent=0)
    assert fit[1] > 0.9 and fit[0] < 0.05 and fit[2] < 0.05


LINE = scene_of(
    [
        ("apple-1", "apple", (600, 500, 650, 550)),
        ("bowl-1", "bowl", (680, 480, 780, 560)),
        ("apple-2", "apple", (800, 500, 850, 550)),
        ("bowl-2", "bowl", (880, 480, 980, 560)),
        ("apple-3", "apple", (1000, 500, 1050, 550)),
        ("bowl-3", "bowl", (1080, 480, 1180, 560)),
        ("apple-4", "apple", (1200, 500, 1250, 550)),
    ]
)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the second bowl", "bowl-2"),
        ("the third apple from the left", "apple-3"),
        ("the second apple from the right", "apple-3"),
        ("the bowl in the middle of the three", "bowl-2"),
        ("the middle one of the three bowls", "bowl-2"),
        ("the last apple", "apple-4"),
    ],
)
def test_ordinals_and_the_middle_of_a_set(text, expected):
    target, probs = best(LINE, text)
    assert target == expected and probs[expected] > 0.6


# -- disjunctions ----------------------------------------------------------------------------------

PENS = scene_of(
    [
        ("pen-black", "pen", (700, 500, 720, 600), {"attributes": {"color": "black"}}),
        ("pen-red", "pen", (800, 500, 820, 600), {"attributes": {"color": "red"}}),
        ("pen-blue", "pen", (900, 500, 920, 600), {"attributes": {"color": "blue"}}),
        ("cup-red", "cup", (1000, 500, 1060, 560), {"attributes": {"color": "red"}}),
    ]
)


@pytest.mark.parametrize(
    "text", ["the black or red pen", "the black pen or the red one", "the pen, black or red"]
)
def test_disjunction_spreads_over_both_readings(text):
    _, probs = best(PENS, text)
    assert abs(probs["pen-black"] - probs["pen-red"]) < 0.05
    assert probs["pen-black"] + probs["pen-red"] > 0.9 and probs["pen-blue"] < 0.05
    # each pen fits one of the readings fully: as an answer's description it would not dent either
    fit = Grounder(PENS).likelihood(parse_expression(text))
    assert fit[0] > 0.8 and fit[1] > 0.8 and fit[2] < 0.1


def test_disjunction_of_generic_readings():
    _, probs = best(PENS, "the black or the red one")
    assert probs["pen-blue"] < 0.05 and probs["pen-black"] > 0.25 and probs["pen-red"] > 0.25
    assert probs["cup-red"] > 0.25  # "one" names no kind: the red cup is as much a red one


def test_a_reading_that_names_nothing_in_view_does_not_sink_the_other():
    _, probs = best(PENS, "the blue pen or the stapler")
    assert probs["pen-blue"] > 0.9


# -- no object of another category overtakes the named one -----------------------------------------

KINDS = ["apple", "bowl", "book", "banana", "tray", "can", "plate", "fork"]
PHRASES = [
    "on the left",
    "on the right",
    "at the back",
    "in the front",
    "in the middle",
    "in the corner",
    "next to the {other}",
    "far from the {other}",
    "on the {other}",
    "under the {other}",
    "left of the {other}",
    "behind the {other}",
    "closest to the {other}",
    "between the {other} and the {third}",
    "that is not red",
    "that is blue",
]


@st.composite
def cluttered_scenes(draw):
    n = draw(st.integers(3, 9))
    kinds = draw(st.lists(st.sampled_from(KINDS), min_size=n, max_size=n))
    objects = []
    for i, kind in enumerate(kinds):
        x = draw(st.integers(0, 1700))
        y = draw(st.integers(0, 900))
        w = draw(st.integers(20, 200))
        h = draw(st.integers(20, 160))
        color = draw(st.sampled_from(["red", "blue", "green", "white"]))
        objects.append((f"o{i}", kind, (x, y, x + w, y + h), {"attributes": {"color": color}}))
    return scene_of(objects)


@settings(max_examples=40, deadline=None)
@given(cluttered_scenes(), st.sampled_from(PHRASES), st.data())
def test_no_object_of_another_category_overtakes_the_named_one(scene, phrase, data):
    kinds = sorted({obj.name for obj in scene.objects})
    named = data.draw(st.sampled_from(kinds))
    other = data.draw(st.sampled_from(kinds))
    third = data.draw(st.sampled_from(kinds))
    text = f"the {named} " + phrase.format(other=other, third=third)
    target, probs = best(scene, text)
    assert scene.objects[scene.index(target)].name == named, text
    assert min(probs.values()) > 0


def test_a_negated_noun_rules_out_that_kind():
    # the red cup is red too, but the user ruled its kind out
    target, probs = best(PENS, "the red thing that isn't the cup")
    assert target == "pen-red" and probs["cup-red"] < 0.05
