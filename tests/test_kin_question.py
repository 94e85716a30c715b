"""Issue 24, the kin question: a noun that is not on the table but has kin there becomes an explicit
question ("I don't see a bear. Do you mean the toy?"), and a yes grasps the kin; a noun with no kin is
refused with what is seen, as before. Scenes and phrasings are our own."""

from __future__ import annotations

import pytest

import seeask
from seeask.config import AgentConfig
from seeask.language.kin import kin_labels, names_kind
from seeask.language.nouns import default_matcher


def table(*objects: tuple[str, str]) -> seeask.Scene:
    """A row of objects (label, colour) from left to right, as a person would annotate them."""
    return seeask.Scene.from_dict(
        {
            "image": {"width": 900, "height": 400},
            "objects": [
                {"id": f"{label}-{i}", "label": label, "box": [40 + 160 * i, 150, 150 + 160 * i, 300]}
                | {"attributes": {"color": color}}
                for i, (label, color) in enumerate(objects)
            ],
        }
    )


@pytest.mark.parametrize(
    ("noun", "labels", "kin"),
    [
        ("bear", ["toy", "cup", "plate"], ["toy"]),  # a teddy bear is a toy: a hypernym of a compound
        ("soldier", ["toy", "bowl"], ["toy"]),  # a toy soldier, likewise
        ("bottle", ["can", "fork"], ["can"]),  # sibling containers
        ("glass", ["cup", "fork"], ["cup"]),  # a WordNet sibling MiniLM puts close
        ("laptop", ["notebook", "pen"], ["notebook"]),  # siblings (portable computers), however close
        ("elephant", ["cup", "plate", "bowl"], []),  # no animals, no toys
        ("elephant", ["toy", "cup"], []),  # WordNet files no toy elephant
        ("stapler", ["cup", "bowl"], []),
    ],
)
def test_kin_by_its_three_rules(noun, labels, kin):
    assert kin_labels(noun, labels, default_matcher()) == kin


@pytest.mark.parametrize(
    ("noun", "label"), [("cup", "cup"), ("mugs", "mug"), ("cpu", "cup"), ("notepad", "notebook")]
)
def test_a_noun_that_names_a_label_has_no_kin_question(noun, label):
    matcher = default_matcher()
    assert names_kind(noun, [label, "fork"], matcher)
    assert kin_labels(noun, [label, "fork"], matcher) == []


def test_the_bear_asks_about_the_toy_and_a_yes_grasps_it():
    agent = seeask.Agent(table(("cup", "red"), ("toy", "brown"), ("plate", "white")))
    first = agent.instruct("give me the bear")
    assert first.text == "I don't see a bear. Do you mean the toy?"
    assert (first.kind, first.question, first.target) == ("ask", "do_you_mean", "toy-1")
    done = agent.answer("yes")
    assert (done.kind, done.target) == ("grasp", "toy-1")


def test_a_no_to_the_kin_goes_on_asking_instead_of_grasping_it():
    agent = seeask.Agent(table(("toy", "brown"), ("cup", "red"), ("toy", "yellow"), ("plate", "white")))
    first = agent.instruct("the bear")
    assert first.text.startswith("I don't see a bear. Do you mean the ") and first.target in (
        "toy-0",
        "toy-2",
    )
    other = {"toy-0": "toy-2", "toy-2": "toy-0"}[first.target]
    action = agent.answer("no")
    for _ in range(4):
        if action.kind == "grasp":
            break
        action = agent.answer("yes" if action.target == other else "the other toy")
    assert (action.kind, action.target) == ("grasp", other)


def test_with_pointing_only_the_kin_question_points():
    config = AgentConfig(question_types=("what_color",), pointing=True)
    first = seeask.Agent(table(("toy", "brown"), ("cup", "red")), config).instruct("the bear")
    assert first.kind == "point" and first.target == "toy-0"
    assert first.text == "I don't see a bear. Is it this one?"


def test_the_elephant_with_no_kin_is_still_refused_with_what_is_seen():
    agent = seeask.Agent(table(("cup", "red"), ("plate", "white"), ("bowl", "blue")))
    with pytest.raises(
        seeask.InstructionError,
        match=r"nothing in the scene looks like 'elephant'; I can see: bowl, cup, plate",
    ):
        agent.instruct("give me the elephant")


def test_a_synonym_of_a_label_is_grounded_at_once_without_a_kin_question():
    agent = seeask.Agent(table(("mug", "red"), ("plate", "white")))
    action = agent.instruct("the mugs")
    assert action.kind == "grasp" and action.target == "mug-0" and "don't see" not in action.text


def test_a_laptop_beside_a_paper_notebook_asks_about_it_and_a_yes_grasps_it():
    agent = seeask.Agent(table(("cup", "white"), ("notebook", "green"), ("pen", "black")))
    first = agent.instruct("could you pass me the laptop")
    assert first.text == "I don't see a laptop. Do you mean the notebook?"
    assert (first.question, first.target) == ("do_you_mean", "notebook-1")
    done = agent.answer("yes")
    assert (done.kind, done.target) == ("grasp", "notebook-1") and agent.belief["notebook-1"] > 0.999


def test_a_yes_to_a_kin_question_naming_one_of_two_settles_on_it():
    agent = seeask.Agent(table(("plate", "white"), ("toy", "green"), ("toy", "red")))
    first = agent.instruct("hand me the soldier")
    assert first.text in (
        "I don't see a soldier. Do you mean the green toy?",
        "I don't see a soldier. Do you mean the red toy?",
    )
    done = agent.answer("yes please")
    assert (done.kind, done.target) == ("grasp", first.target)


def test_a_no_to_the_only_kin_rules_it_out_and_the_rest_of_the_words_count():
    agent = seeask.Agent(table(("bowl", "red"), ("toy", "red"), ("cup", "blue"), ("plate", "red")))
    first = agent.instruct("the blue bear")
    assert first.target == "toy-1"
    after = agent.answer("no")
    assert after.target != "toy-1" and agent.belief["toy-1"] < 1e-3
    assert max(agent.belief, key=agent.belief.get) == "cup-2"  # the blue thing, once the toy is ruled out
