"""Issue 24's floor: one-shot grounding is never worse than picking at random among the objects whose
label the text names, and never refuses a text that names a kind of object in its scene.

The reference is computed here from the suite's raw scene JSON and the words of the text (a label, or
its plural, said as words of the text), sharing nothing with SeeAsk's parser, matcher or grounder; the
grounder's side comes from the suite's evaluator (``seeask.ground``). Every block of lines is held to
the floor on its own: the main suite's rounds, the two fresh testers' blocks of round 4, and rounds 5-7.
"""

from __future__ import annotations

import re

import pytest
from human_phrasing.evaluate import HERE, Expression, Outcome, ground_all, load_expressions, load_scene_dicts

import seeask

ROUND4, ROUND5, ROUND6, ROUND7 = (HERE / f"round{n}" for n in (4, 5, 6, 7))
# (name, data folder, first line, last line) of every block of people's phrasings
BLOCKS = [
    ("main 1-461 (issue 8)", HERE, 1, 461),
    ("main 462-539 (round 2)", HERE, 462, 539),
    ("main 540-578 (round 2, held out)", HERE, 540, 578),
    ("main 579-702 (round 3)", HERE, 579, 702),
    ("round 4 1-162 (household)", ROUND4, 1, 162),
    ("round 4 163-332 (shades and sizes)", ROUND4, 163, 332),
    ("round 5 (fresh tester)", ROUND5, 1, 10_000),
    ("round 6 (fresh tester)", ROUND6, 1, 10_000),
    ("round 7 (fresh tester)", ROUND7, 1, 10_000),
]
FOLDERS = tuple(dict.fromkeys(folder for _, folder, _, _ in BLOCKS))
_WORD = re.compile(r"[a-z0-9]+")


def plural_forms(word: str) -> set[str]:
    """The word and its regular English plurals (cup/cups, glass/glasses, knife/knives, cherry/cherries)."""
    forms = {word, word + "s", word + "es"}
    if word.endswith("y"):
        forms.add(word[:-1] + "ies")
    if word.endswith("f"):
        forms.add(word[:-1] + "ves")
    if word.endswith("fe"):
        forms.add(word[:-2] + "ves")
    return forms


def says_label(text: str, label: str) -> bool:
    """True when the label's words stand in the text as words, its last word perhaps plural."""
    words = _WORD.findall(text.lower())
    label_words = _WORD.findall(label.lower())
    if not label_words:
        return False
    *head, last = label_words
    n = len(label_words)
    return any(
        words[i : i + n - 1] == head and words[i + n - 1] in plural_forms(last)
        for i in range(len(words) - n + 1)
    )


def named_objects(scene: dict, text: str) -> list[str]:
    """Ids of the objects one of whose labels the text says (the scene's raw JSON, not seeask.Scene)."""
    named = []
    for obj in scene["objects"]:
        labels = [obj["label"]] if "label" in obj else list(obj.get("labels", {}))
        if any(says_label(text, label) for label in labels):
            named.append(obj["id"])
    return named


def reference_top1(scene: dict, expression: Expression) -> float:
    """Expected top-1 of picking at random among the named objects (among all when none is named)."""
    pool = named_objects(scene, expression.text) or [obj["id"] for obj in scene["objects"]]
    return 1.0 / len(pool) if expression.target in pool else 0.0


@pytest.fixture(scope="module")
def blocks() -> dict[str, tuple[dict[str, dict], list[Outcome]]]:
    out = {}
    for data in FOLDERS:
        scenes = load_scene_dicts(data)
        expressions = load_expressions(data, scenes)
        outcomes = ground_all(data, expressions)
        for name, folder, first, last in BLOCKS:
            if folder == data:
                out[name] = (scenes, [o for o in outcomes if first <= o.expression.line <= last])
    return out


def test_the_reference_reads_labels_as_words_and_plurals():
    scene = {
        "objects": [
            {"id": "cup-1", "label": "cup"},
            {"id": "cup-2", "labels": {"cup": 0.8, "mug": 0.2}},
            {"id": "board-1", "label": "cutting board"},
            {"id": "knife-1", "label": "knife"},
        ]
    }
    assert named_objects(scene, "go to the kitchen and bring me the cups") == ["cup-1", "cup-2"]
    assert named_objects(scene, "the mug by the cutting board") == ["cup-2", "board-1"]
    assert named_objects(scene, "the knives") == ["knife-1"]
    assert named_objects(scene, "the cupboard, the board, a teacup") == []  # words, not letters
    expr = Expression("s", "the cup by the knife", "cup-2", "household", "robot", 1)
    assert reference_top1(scene, expr) == pytest.approx(1 / 3)
    assert reference_top1(scene, Expression("s", "the stool", "knife-1", "household", "robot", 1)) == 0.25


@pytest.mark.parametrize("block", [name for name, *_ in BLOCKS])
def test_grounding_is_never_worse_than_random_among_the_named(blocks, block):
    scenes, outcomes = blocks[block]
    present = [o for o in outcomes if not o.expression.refuse]
    reference = sum(reference_top1(scenes[o.expression.scene], o.expression) for o in present) / len(present)
    top1 = sum(o.correct for o in present) / len(present)
    assert top1 >= reference, f"{block}: top-1 {top1:.3f} < random among the named {reference:.3f}"


@pytest.mark.parametrize("block", [name for name, *_ in BLOCKS])
def test_no_text_naming_a_kind_in_its_scene_is_refused(blocks, block):
    scenes, outcomes = blocks[block]
    refused = [
        o
        for o in outcomes
        if not o.expression.refuse
        and o.refused
        and named_objects(scenes[o.expression.scene], o.expression.text)
    ]
    listed = "\n".join(f"line {o.expression.line}: {o.expression.text!r}: {o.error}" for o in refused)
    assert not refused, f"{block}: {len(refused)} text(s) naming a kind here refused\n{listed}"


def test_the_blocks_cover_every_line():
    for data in FOLDERS:
        lines = {e.line for e in load_expressions(data, load_scene_dicts(data))}
        covered = {n for _, folder, first, last in BLOCKS if folder == data for n in range(first, last + 1)}
        assert lines <= covered, sorted(lines - covered)[:5]


# a row of our own: a blue bowl, a silver kettle, a red and a green cup
ROW = {
    "image": {"width": 900, "height": 400},
    "objects": [
        {"id": f"{label}-{i}", "label": label, "box": [40 + 200 * i, 150, 160 + 200 * i, 300]}
        | {"attributes": {"color": color}}
        for i, (label, color) in enumerate(
            [("bowl", "blue"), ("kettle", "silver"), ("cup", "red"), ("cup", "green")]
        )
    ],
}


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("go fetch me that green cup", "cup-3"),
        ("hey robot, come and get me the kettle thingy", "kettle-1"),
        ("run and grab me that blue bowl", "bowl-0"),
        ("go grab the red cup for me", "cup-2"),
    ],
)
def test_a_verb_of_going_before_the_request_is_no_part_of_the_object(text, expected):
    probs = seeask.ground(seeask.Scene.from_dict(ROW), text)
    assert max(probs, key=probs.get) == expected


@pytest.mark.parametrize(
    "text", ["wander off and snag me that green cup", "yo, nip off then and nab me a cup"]
)
def test_words_the_parse_puts_out_of_the_object_still_name_it(text):
    probs = seeask.ground(seeask.Scene.from_dict(ROW), text)  # refused before: "nothing looks like 'wander'"
    assert max(probs, key=probs.get) in ("cup-2", "cup-3")
    assert probs["cup-2"] + probs["cup-3"] > 0.9


@pytest.mark.parametrize("text", ["the elephant next to the green cup", "go grab me the stapler on the bowl"])
def test_an_absent_thing_said_beside_a_landmark_here_is_still_refused(text):
    with pytest.raises(seeask.InstructionError, match="nothing in the scene looks like"):
        seeask.ground(seeask.Scene.from_dict(ROW), text)
