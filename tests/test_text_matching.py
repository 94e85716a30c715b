"""People's nouns survive grounding: synonyms, plurals, compounds and typos; absent things are still refused.

Every scene here is built from labels alone (an annotated photo), so the only evidence is the text match.
"""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import seeask
from seeask.grounding import NothingMatchesError
from seeask.language.nouns import EXACT, SIBLING, default_matcher
from seeask.language.wordnet import WordNet
from seeask.perception.simulated import SAME_KIND

TABLE = [
    "notebook",
    "remote control",
    "teddy bear",
    "can",
    "glass",
    "basket",
    "scissors",
    "bottle",
    "banana",
    "mug",
    "carrot",
]


def scene_of(labels, descriptions=None, colors=None):
    objects = []
    for i, label in enumerate(labels):
        obj = {"id": f"{label}-{i}", "label": label, "box": [i * 60, 0, i * 60 + 50, 50]}
        if descriptions and descriptions[i]:
            obj["description"] = descriptions[i]
        if colors and colors[i]:
            obj["attributes"] = {"color": colors[i]}
        objects.append(obj)
    return seeask.Scene.from_dict({"objects": objects})


@pytest.fixture(scope="module")
def table():
    return scene_of(TABLE)


def top(scene, text):
    probs = seeask.ground(scene, text)
    best = max(probs, key=probs.get)
    return best.rsplit("-", 1)[0], probs[best]


@pytest.mark.parametrize(
    ("text", "label"),
    [
        ("the notepad", "notebook"),
        ("the book", "notebook"),
        ("the TV remote", "remote control"),
        ("the remote", "remote control"),
        ("the stuffed animal", "teddy bear"),
        ("the soda", "can"),
        ("the tumbler", "glass"),
        ("the mugs", "mug"),
        ("the coffee mug", "mug"),
        ("the water bottle", "bottle"),
        ("the scisors", "scissors"),
        ("the botle", "bottle"),
        ("the bananna", "banana"),
        ("the noteboook", "notebook"),
        ("the carot", "carrot"),
        ("the bottles", "bottle"),
    ],
)
def test_a_persons_noun_grounds_to_the_object_it_names(table, text, label):
    assert top(table, text)[0] == label


@pytest.mark.parametrize(
    "text", ["the stapler", "the hammer", "the umbrella", "the toothbrush", "the wallet"]
)
def test_a_thing_that_is_not_on_the_table_is_still_refused(table, text):
    with pytest.raises(NothingMatchesError, match=r"I can see: .*banana"):
        seeask.ground(table, text)


@pytest.mark.parametrize(
    ("labels", "text"),
    [
        (["cup", "cup", "bowl"], "the stapler"),
        (["cup", "mug", "plate"], "the scisors"),  # a typo of something absent stays absent
        (["apple", "banana"], "the botle"),
        (["notebook", "pen"], "the bananna"),
        (["wrench", "hammer", "pliers"], "the cpu"),  # a slip of a cup only where there is a cup
        (["pen", "book"], "the cap"),  # a real word one letter off a 3-letter name is not a slip of it
    ],
)
def test_typos_and_names_of_absent_things_are_refused(labels, text):
    with pytest.raises(NothingMatchesError):
        seeask.ground(scene_of(labels), text)


def test_a_noun_close_to_something_visible_is_grounded_with_lower_confidence():
    desk = scene_of(["notebook", "cup", "bowl", "pen"])
    named, p_named = top(scene_of(["book", "cup", "bowl", "pen"]), "the book")
    stand_in, p_stand_in = top(desk, "the book")
    assert named == "book" and stand_in == "notebook"
    assert p_named > 0.95 and 0.4 < p_stand_in < 0.85  # the robot should confirm, not grasp at once
    action = seeask.Agent(desk).instruct("give me the book")
    assert action.kind != "grasp"


@pytest.mark.parametrize(
    ("labels", "text", "target"),
    [
        (["ladle", "spoon", "spoon", "bowl"], "the ladle", "ladle"),
        (["spoon", "ladle", "ladle"], "the spoon", "spoon"),
        (["wrench", "screwdriver", "screwdriver"], "the wrench", "wrench"),
        (["mug", "cup", "cup"], "the mug", "mug"),
        (["pencil", "pen", "pen"], "the pencil", "pencil"),
        (["kettle", "teapot", "teapot"], "the kettle", "kettle"),
        (["book", "notebook", "notebook"], "the book", "book"),
    ],
)
def test_the_named_kind_dominates_its_near_kinds(labels, text, target):
    label, p = top(scene_of(labels), text)
    assert label == target and p >= 0.9


def test_the_only_stapler_on_the_desk_is_grasped_without_a_question():
    desk = seeask.Scene.load(seeask.__path__[0] + "/examples/office_desk.json")
    action = seeask.Agent(desk).instruct("give me the stapler")
    assert action.kind == "grasp" and action.target == "stapler"


def test_a_compound_modifier_picks_the_object_that_carries_it():
    bottles = scene_of(["bottle", "bottle", "bottle"], descriptions=[None, "a water bottle", "a wine bottle"])
    label_and_p = seeask.ground(bottles, "the water bottle")
    assert max(label_and_p, key=label_and_p.get) == "bottle-1" and label_and_p["bottle-1"] > 0.8
    # a modifier no object carries ("coffee" of "coffee mug") is no evidence against any of them
    probs = seeask.ground(scene_of(["mug", "mug"]), "the coffee mug")
    assert abs(probs["mug-0"] - probs["mug-1"]) < 0.01


def test_the_description_field_is_evidence_in_the_example_scene():
    scene = seeask.Scene.load(seeask.__path__[0] + "/examples/bottles_3d.json")
    probs = seeask.ground(scene, "the water bottle")
    assert max(probs, key=probs.get) == "bottle-white" and probs["bottle-white"] > 0.8


def test_free_colour_words_ground_the_object_that_has_them():
    bottles = scene_of(["bottle", "bottle", "bottle"], colors=["clear", "dark blue", "silver-grey"])
    cases = [
        ("the clear bottle", 0),
        ("the transparent bottle", 0),  # the same look in other words
        ("the see-through one", 0),
        ("the blue bottle", 1),  # "dark blue" is blue
        ("the plastic bottle", None),
    ]
    for text, expected in cases:
        probs = seeask.ground(bottles, text)
        if expected is None:  # no object is known to be plastic: nothing to tell them apart by
            assert max(probs.values()) - min(probs.values()) < 0.05
        else:
            assert max(probs, key=probs.get) == f"bottle-{expected}" and probs[f"bottle-{expected}"] > 0.8


# -- the matcher itself ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("query", "name", "low", "high"),
    [
        ("mugs", "mug", EXACT, EXACT),
        ("remote", "remote control", EXACT, EXACT),
        ("coffee mug", "mug", EXACT, EXACT),
        ("tumbler", "glass", SAME_KIND, 0.99),
        ("botle", "bottle", SAME_KIND, 0.99),
        ("tennis ball", "baseball", 0.0, SAME_KIND - 0.01),  # two kinds of ball, not one
        ("water bottle", "wine bottle", 0.0, SAME_KIND - 0.01),
        ("pineapple", "banana", SIBLING, SAME_KIND - 0.01),
        ("bowl", "ball", 0.0, SAME_KIND - 0.01),  # a rare WordNet sense ("bowl", a bowling ball) is ignored
        ("cap", "cup", 0.0, SAME_KIND - 0.01),  # a real word is not a typo of another
        ("cuo", "cup", SAME_KIND, 0.99),  # three letters are enough for a slip
        ("mgu", "mug", SAME_KIND, 0.99),
        ("cpu", "cup", SAME_KIND, 0.99),  # a real word with two neighbouring letters swapped is a slip
        ("tray", "gray", 0.0, SAME_KIND - 0.01),
        ("wrench", "screwdriver", 0.0, SAME_KIND - 0.01),  # MiniLM's 0.64 is relatedness
    ],
)
def test_matcher_levels(query, name, low, high):
    s = float(default_matcher().similarity([query], [name])[0, 0])
    assert low - 1e-9 <= s <= high + 1e-9


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(TABLE), st.sampled_from(TABLE))
def test_the_matcher_is_at_most_exact_and_exact_on_itself(a, b):
    m = default_matcher()
    s = m.similarity([a, b], [a, b])
    assert s.max() <= EXACT + 1e-6
    assert s[0, 0] == pytest.approx(EXACT) and s[1, 1] == pytest.approx(EXACT)


def test_wordnet_reads_plurals_synonyms_and_kinds():
    wn = WordNet()
    assert wn.base_forms("knives") == ("knife",)
    assert "mug" in wn.base_forms("mugs")
    assert not wn.knows("scisors")
    remote = {s.offset for s in wn.synsets("remote")}
    assert remote & {s.offset for s in wn.synsets("remote control")}
    glass = {s.offset for s in wn.synsets("glass")}
    assert any(glass & set(wn.ancestors(s, 1)) for s in wn.synsets("tumbler"))


def test_a_missing_wordnet_says_how_to_install_it(tmp_path):
    with pytest.raises(seeask.errors.ModelNotFoundError, match="wordnet-base"):
        WordNet(tmp_path)


@pytest.mark.parametrize(
    ("labels", "text", "kin"),
    [
        (["cup", "cup", "fork", "apple"], "the glass", {"cup"}),  # WordNet siblings: both containers
        (["cup", "mug", "fork", "apple"], "the tumbler", {"cup", "mug"}),  # a curated stand-in
        (["bowl", "plate", "fork", "apple"], "the bin", {"bowl"}),
        (["box", "plate", "fork", "apple"], "the bin", {"box"}),
    ],
)
def test_an_absent_thing_with_kin_on_the_table_is_grounded_on_its_kin_not_refused(labels, text, kin):
    probs = seeask.ground(scene_of(labels), text)
    on_kin = [p for key, p in probs.items() if key.rsplit("-", 1)[0] in kin]
    others = [p for key, p in probs.items() if key.rsplit("-", 1)[0] not in kin]
    assert min(on_kin) > 1.5 * max(others), probs  # not flat: the kin is preferred
    action = seeask.Agent(scene_of(labels)).instruct(f"give me {text}")
    assert action.kind != "grasp"  # a stand-in is confirmed first


@pytest.mark.parametrize(
    ("labels", "text"),
    [
        (["cup", "plate", "fork"], "the bottle"),  # related, but no kin of a cup
        (["cup", "cup", "fork", "apple"], "the wallet"),  # WordNet's cousins (both containers) are not kin
        (["marker", "mug", "notebook", "scissors", "stapler"], "the keyboard"),
    ],
)
def test_an_absent_thing_without_kin_on_the_table_is_still_refused(labels, text):
    with pytest.raises(NothingMatchesError):
        seeask.ground(scene_of(labels), text)


@pytest.mark.parametrize(
    ("query", "name", "kin"), [("pear", "apple", False), ("lemon", "orange", False), ("glass", "cup", True)]
)
def test_foods_are_no_stand_ins_for_their_siblings(query, name, kin):
    """An apple is no pear (both edible fruit); a cup will do for a glass (both containers)."""
    assert default_matcher().kin(query, name) is kin
