"""Issue 24's classes: words people use when the object is part of a task, a game or a room, on scenes
and phrasings written here (not the round-4 testers' lines). Every expected object is chosen by looking
at the scene, not by running the grounder."""

from __future__ import annotations

import pytest

import seeask
from seeask.grounding import Grounder, NothingMatchesError

IMAGE = {"width": 1200, "height": 800}


def scene_of(objects):
    """objects: (id, label, box) or (id, label, box, colour)."""
    out = []
    for oid, label, box, *colour in objects:
        obj = {"id": oid, "label": label, "box": list(box)}
        if colour:
            obj["attributes"] = {"color": colour[0]}
        out.append(obj)
    return seeask.Scene.from_dict({"image": IMAGE, "objects": out})


def best(scene, text):
    probs = seeask.ground(scene, text)
    return max(probs, key=probs.get), probs


# a living room seen from the door: three mugs in a row, two pens by a laptop and by a bin, a lamp, a
# side table, a pillow
ROOM = scene_of(
    [
        ("mug-left", "mug", (100, 400, 160, 470), "red"),
        ("mug-mid", "mug", (500, 400, 560, 470), "red"),
        ("mug-right", "mug", (1000, 400, 1060, 470), "red"),
        ("laptop", "laptop", (200, 100, 420, 250)),
        ("pen-laptop", "pen", (430, 200, 480, 215)),
        ("bin", "bin", (800, 100, 900, 230)),
        ("pen-bin", "pen", (910, 200, 960, 215)),
        ("lamp", "lamp", (600, 80, 660, 240)),
        ("side-table", "side table", (650, 600, 850, 780)),
        ("pillow", "pillow", (300, 600, 450, 700)),
    ]
)


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ("head to the kitchen and fetch me the mug on the right", "mug-right"),
        ("go upstairs, then pick up the left mug", "mug-left"),
        ("in the study on the first floor, grab the pen next to the laptop", "pen-laptop"),
        ("walk over to the bin and take the pen beside the bin", "pen-bin"),
        ("the lamp, bring it over here", "lamp"),
        ("switch off the lamp", "lamp"),
        ("wipe down the side table", "side-table"),
        ("clean the outside of the bin", "bin"),
        ("give the side table a quick dust", "side-table"),
        ("dust the table", "side-table"),
    ],
)
def test_the_object_of_the_task_is_grounded_and_the_route_is_context(text, meant):
    got, probs = best(ROOM, text)
    assert got == meant, probs


def test_a_landmark_out_of_view_is_left_out_and_said():
    entity, probs = Grounder(ROOM).understand("the pillow near the plant")
    assert ROOM.ids[int(probs.argmax())] == "pillow" and probs.max() > 0.9
    assert entity.unseen == ["plant"]
    agent = seeask.Agent(ROOM)
    agent.instruct("the pillow near the plant")
    assert any("plant" in notice for notice in agent.notices)


def test_words_that_name_nothing_are_ignored_not_refused():
    _, probs = Grounder(ROOM).understand("go to the garage and zorble the laptop")
    assert ROOM.ids[int(probs.argmax())] == "laptop"


def test_a_text_naming_nothing_here_is_still_refused():
    with pytest.raises(NothingMatchesError, match="I can see"):
        seeask.ground(ROOM, "go to the kitchen and bring me the saucepan")


# two boxes and two bottles, each pair one left and one right; a cup between
SHELF = scene_of(
    [
        ("box-left", "box", (100, 300, 200, 400)),
        ("bottle-left", "bottle", (220, 300, 260, 420)),
        ("cup", "cup", (560, 320, 620, 400)),
        ("bottle-right", "bottle", (900, 300, 940, 420)),
        ("box-right", "box", (960, 300, 1060, 400)),
    ]
)


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ("the box next to the left bottle", "box-left"),
        ("the cup between the two bottles", "cup"),
        ("the box beside the second bottle from the right", "box-left"),
    ],
)
def test_a_landmark_s_modifiers_leave_the_head_noun_alone(text, meant):
    got, probs = best(SHELF, text)
    assert got == meant, probs


# the dot game: grey dots of every lightness, two sizes
DOTS = scene_of(
    [
        ("black-big", "dot", (100, 100, 220, 220), "black"),
        ("black-small", "dot", (300, 100, 330, 130), "black"),
        ("darkgrey-big", "dot", (500, 100, 620, 220), "dark gray"),
        ("grey-small", "dot", (700, 100, 730, 130), "gray"),
        ("lightgrey-big", "dot", (100, 500, 220, 620), "light gray"),
        ("white-small", "dot", (300, 500, 330, 530), "white"),
        ("white-big", "dot", (500, 500, 620, 620), "white"),
    ]
)


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ("the little dark one", "black-small"),
        ("a big pale dot", "white-big"),
        ("the small light one", "white-small"),
        ("the large dark grey dot", "darkgrey-big"),
        ("the light grey one", "lightgrey-big"),
        ("the dot that is almost black", "darkgrey-big"),
        ("the blackest small dot", "black-small"),
        ("the whitest of the small dots", "white-small"),
    ],
)
def test_lightness_and_size_are_scales_read_without_a_hue(text, meant):
    got, probs = best(DOTS, text)
    assert got == meant, probs


# a photo from above without depth: a pen lying across a ruler (the compact one of two crossing boxes
# on the long one), two notebooks overlapping at a side (the upper one whole, the lower one cut by it)
PILE = scene_of(
    [
        ("ruler", "ruler", (100, 300, 500, 340)),
        ("pen", "pen", (280, 240, 320, 400)),
        ("notebook-top", "notebook", (700, 300, 900, 550)),
        ("notebook-under", "notebook", (850, 320, 1000, 530)),
    ]
)


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ("the ruler under the pen", "ruler"),
        ("the pen on the ruler", "pen"),
        ("the notebook on top", "notebook-top"),
        ("the notebook at the bottom of the pile", "notebook-under"),
    ],
)
def test_stacking_from_boxes_alone_the_whole_one_is_on_top(text, meant):
    got, probs = best(PILE, text)
    assert got == meant, probs


def test_a_word_with_two_readings_is_the_noun_when_the_scene_has_the_thing():
    scene = scene_of(
        [
            ("lighter", "lighter", (100, 100, 140, 180), "red"),
            ("cup-white", "cup", (600, 100, 680, 200), "white"),
            ("cup-black", "cup", (900, 100, 980, 200), "black"),
        ]
    )
    assert best(scene, "pass me the lighter")[0] == "lighter"
    assert best(scene, "the lighter cup")[0] == "cup-white"  # the comparative, said of a noun


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ("the mug somewhere in the middle-ish", "mug-mid"),
        ("the mug more or less on the right", "mug-right"),
        ("roughly the leftish mug", "mug-left"),
    ],
)
def test_hedged_places_say_the_place_all_the_same(text, meant):
    got, probs = best(ROOM, text)
    assert got == meant, probs


TOYS = scene_of([("toy", "toy", (100, 100, 250, 300)), ("cup", "cup", (500, 100, 580, 200))])


@pytest.mark.parametrize(("text", "meant"), [("the bear", "toy"), ("give me the teddy bear", "toy")])
def test_a_kind_the_table_shows_under_another_name_grounds_to_it(text, meant):
    got, probs = best(TOYS, text)
    assert got == meant and probs[meant] > 0.5, probs


def test_a_noun_with_no_kin_on_the_table_is_refused():
    scene = scene_of(
        [
            ("cup", "cup", (100, 100, 180, 200)),
            ("plate", "plate", (400, 100, 600, 200)),
            ("fork", "fork", (700, 100, 720, 260)),
        ]
    )
    with pytest.raises(NothingMatchesError, match="elephant"):
        seeask.ground(scene, "the elephant")


CUTLERY = scene_of(
    [
        ("fork-by-knife", "fork", (100, 100, 120, 300)),
        ("knife", "knife", (140, 100, 160, 300)),
        ("fork-across", "fork", (600, 300, 800, 320)),
    ]
)


def test_a_relation_no_construction_reads_gives_no_evidence_and_is_said_back():
    """ "parallel to" is not understood: the fork is still the head (never the knife), and the robot
    says what it did not get before asking which fork."""
    probs = seeask.ground(CUTLERY, "the fork parallel to the knife")
    assert probs["knife"] < 0.01 and probs["fork-by-knife"] == pytest.approx(probs["fork-across"])
    action = seeask.Agent(CUTLERY).instruct("grab the fork parallel to the knife")
    assert action.kind == "ask" and action.text.startswith("I didn't get 'parallel to'.")
