"""Issue 24, the misses a fresh tester found after round 5 (tests/human_phrasing/round6/README.md), each
on a scene and a phrasing written here, not the tester's lines. Every expected object is chosen by
looking at the scene, not by running the grounder."""

from __future__ import annotations

import pytest
from test_phrasings_of_other_tasks import IMAGE, best, scene_of

import seeask
from seeask.grounding import Grounder, NothingMatchesError

# a pantry shelf: a tin, a jar of honey, three plates, a kettle, a sponge, a ladle
PANTRY = scene_of(
    [
        ("tin", "tin", (80, 300, 160, 420), "silver"),
        ("jar", "jar", (220, 280, 300, 420), "yellow"),
        ("plate-1", "plate", (360, 380, 480, 420), "white"),
        ("plate-2", "plate", (520, 380, 640, 420), "white"),
        ("plate-3", "plate", (680, 380, 800, 420), "white"),
        ("kettle", "kettle", (860, 240, 980, 420), "red"),
        ("sponge", "sponge", (1010, 390, 1080, 420), "green"),
        ("ladle", "ladle", (1100, 330, 1180, 420), "silver"),
    ]
)


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ("go to the kettle then fetch me the jar", "jar"),
        ("walk over to the plates, then pass me the ladle", "ladle"),
        ("go to the kettle, then bring me the sponge", "sponge"),
        ("head to the stove, then hand me the tin", "tin"),
        ("bring me the tin then go to the kettle", "tin"),
    ],
)
def test_a_route_joined_by_then_is_context_and_the_last_action_names_the_object(text, meant):
    got, probs = best(PANTRY, text)
    assert got == meant and probs[meant] > 0.9, probs


@pytest.mark.parametrize("text", ["give me the scissors", "pass me the tongs", "the pliers please"])
def test_a_plural_only_noun_keeps_its_form_and_is_refused_when_nothing_is_one(text):
    with pytest.raises(NothingMatchesError, match="I can see: jar, kettle, ladle, plate, sponge, tin"):
        seeask.ground(PANTRY, text)


def test_a_plural_only_noun_names_its_thing_when_it_is_there():
    desk = scene_of(
        [("scissors", "scissors", (100, 100, 200, 140)), ("ruler", "ruler", (400, 100, 700, 130))]
    )
    got, probs = best(desk, "could you hand me the scissors")
    assert got == "scissors" and probs["scissors"] > 0.9


# a hall table: two red mugs, a lamp, a book, a phone
HALL = scene_of(
    [
        ("mug-left", "mug", (100, 300, 180, 420), "red"),
        ("mug-right", "mug", (900, 300, 980, 420), "red"),
        ("lamp", "lamp", (500, 100, 600, 420), "black"),
        ("book", "book", (650, 350, 800, 420), "green"),
        ("pen-black", "pen", (300, 400, 400, 415), "black"),
        ("pen-blue", "pen", (1000, 400, 1100, 415), "blue"),
    ]
)


def asked_about(agent: seeask.Agent, kind: str, target: str) -> seeask.Action:
    index = next(
        i
        for i, q in enumerate(agent.questions)
        if q.kind == kind and q.target is not None and agent.scene.ids[q.target] == target
    )
    return agent.ask(index)


def test_a_no_with_a_noun_nothing_here_is_says_what_is_seen_and_keeps_the_belief():
    agent = seeask.Agent(HALL)
    agent.listen("the mug")
    asked_about(agent, "do_you_mean", "mug-left")
    before = agent.belief
    with pytest.raises(seeask.AnswerError, match=r"looks like 'keyboard'; I can see: book, lamp, mug, pen"):
        agent.answer("no, the keyboard")
    assert agent.belief == before
    agent.answer("no")  # the question is still open
    assert agent.belief["mug-right"] > 0.9


def test_a_no_with_a_noun_that_is_here_still_counts():
    agent = seeask.Agent(HALL)
    agent.listen("the pen")
    asked_about(agent, "point", "pen-black")
    agent.answer("no, the blue pen")
    assert max(agent.belief, key=agent.belief.get) == "pen-blue"


def test_a_shape_word_nothing_scores_gives_no_evidence_and_the_colour_still_does():
    agent = seeask.Agent(HALL)
    agent.listen("the pen")
    asked_about(agent, "point", "pen-blue")
    action = agent.answer("the skinny black one")
    assert "I didn't get 'skinny'." in action.text
    assert max(agent.belief, key=agent.belief.get) == "pen-black"


def test_an_instruction_of_a_shape_word_and_a_colour_grounds_the_colour_and_says_the_rest():
    entity, probs = Grounder(HALL).understand("the lanky green one")
    assert HALL.ids[int(probs.argmax())] == "book" and entity.ignored == ["lanky"]
    action = seeask.Agent(HALL).instruct("the lanky green one")
    assert action.text.startswith("I didn't get 'lanky'.")


# a bedroom corner: an umbrella, a sneaker, a TV remote, two lamps, a side table, a mug
BEDROOM = scene_of(
    [
        ("umbrella", "umbrella", (100, 300, 180, 520)),
        ("sneaker", "sneaker", (300, 600, 380, 650)),
        ("remote", "remote", (500, 400, 580, 420)),
        ("lamp-big", "lamp", (700, 100, 800, 420)),
        ("lamp-small", "lamp", (850, 300, 900, 420)),
        ("side-table", "side table", (950, 500, 1150, 780)),
        ("mug", "mug", (400, 300, 450, 360)),
    ]
)


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ("hand me my parasol", "umbrella"),
        ("fetch the trainers", "sneaker"),
        ("wipe the nightstand", "side-table"),
    ],
)
def test_a_kind_the_table_shows_under_another_name_is_grounded_to_it(text, meant):
    got, probs = best(BEDROOM, text)
    assert got == meant, probs


def test_a_word_that_is_only_kin_asks_about_its_kin():
    action = seeask.Agent(BEDROOM).instruct("pass me the controller")
    assert action.text == "I don't see a controller. Do you mean the remote?"
    lamp = seeask.Agent(BEDROOM).instruct("switch on the light")
    assert lamp.text.startswith("I don't see a light. Do you mean the lamp")


def test_a_rarer_sense_of_a_word_makes_no_false_kin():
    """ "light" is also WordNet's lighter, a device as a remote is; a person saying "light" means a lamp."""
    probs = seeask.ground(BEDROOM, "the light")
    assert probs["remote"] <= probs["mug"] + 1e-9 < probs["lamp-small"]


# a detector-style desk: label distributions, and one detection no class explains well
DETECTED = seeask.Scene.from_dict(
    {
        "image": IMAGE,
        "objects": [
            {"id": "mug", "labels": {"mug": 0.85, "cup": 0.15}, "box": [100, 300, 180, 420]},
            {"id": "blob", "labels": {"unknown": 0.7, "box": 0.3}, "box": [400, 300, 520, 420]},
            {"id": "book", "labels": {"book": 0.75, "laptop": 0.25}, "box": [700, 300, 900, 420]},
            {"id": "phone", "labels": {"cell phone": 0.6, "remote": 0.4}, "box": [1000, 380, 1080, 420]},
        ],
    }
)


def test_a_no_to_pointing_while_learning_a_word_moves_the_belief_off_the_object():
    agent = seeask.Agent(DETECTED)
    first = agent.instruct("could you pass me the eraser")
    assert first.kind == "point" and first.target == "blob"
    after = agent.answer("no")
    assert agent.belief["blob"] < 0.05
    assert after.target != "blob"
    seen = [after.target]
    while seen[-1] != "phone":  # the person wants the phone: no to the others, yes to it
        seen.append(agent.answer("no").target)
    assert "blob" not in seen
    grasp = agent.answer("yes")
    assert grasp.kind == "grasp" and grasp.target == "phone"
