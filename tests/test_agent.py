import numpy as np
import pytest
from tests_helpers import EXAMPLE_TARGETS
from truthful_user import TruthfulUser, run_dialogue

import seeask
from seeask.config import AgentConfig
from seeask.pomdp.questions import question_action


@pytest.mark.parametrize(("scene_name", "target"), EXAMPLE_TARGETS)
def test_truthful_answers_lead_to_the_target(example_scenes, scene_name, target):
    grasped, asked, transcript = run_dialogue(example_scenes[scene_name], target)
    assert grasped == target, transcript
    assert asked <= 5


@pytest.mark.parametrize(("scene_name", "target"), EXAMPLE_TARGETS[::3])
def test_truthful_answers_succeed_from_a_vague_instruction(example_scenes, scene_name, target, monkeypatch):
    monkeypatch.setattr(TruthfulUser, "instruction", lambda self: "give me the thing")
    grasped, asked, transcript = run_dialogue(example_scenes[scene_name], target)
    assert grasped == target, transcript
    assert asked <= 5


def test_the_loop_of_the_design_doc(three_cups):
    agent = seeask.Agent(three_cups)
    action = agent.instruct("give me the cup")
    assert action.kind in ("ask", "point")
    assert action.text.endswith("?")
    belief = agent.belief
    assert set(belief) == set(three_cups.ids) and abs(sum(belief.values()) - 1) < 1e-9
    before = agent.belief["cup-blue"]
    action = agent.answer("the blue one")
    assert agent.belief["cup-blue"] > before  # the belief moved the right way
    while action.kind != "grasp":
        action = agent.answer("the blue one")
    assert action.target == "cup-blue"
    assert action.text.startswith("Grasping")


def test_a_yes_to_pointing_grasps_the_object_pointed_at(three_cups):
    config = AgentConfig(question_types=())  # pointing only
    agent = seeask.Agent(three_cups, config)
    action = agent.instruct("the cup")
    assert action.kind == "point" and action.question is None
    pointed = action.target
    while action.kind != "grasp":
        action = agent.answer("yes" if action.target == pointed else "no")
    assert action.target == pointed


def test_no_question_is_asked_twice_and_at_most_five(three_cups):
    agent = seeask.Agent(three_cups)
    action = agent.instruct("give me something")
    seen = []
    while action.kind != "grasp":
        key = (action.kind, action.question, action.target, tuple(sorted(action.args.items(), key=str)))
        assert key not in seen
        seen.append(key)
        action = agent.answer("I'm not sure")  # no information: it must still stop
    assert len(seen) <= 5


def test_a_wrong_no_is_recovered_from(three_cups):
    agent = seeask.Agent(three_cups, AgentConfig(question_types=("do_you_mean", "what_color")))
    action = agent.instruct("the cup")
    wrong_once = False
    while action.kind != "grasp":
        if action.question == "do_you_mean" and action.target == "cup-green" and not wrong_once:
            wrong_once = True
            action = agent.answer("no")  # a mistake: the user means the green cup
        elif action.question == "what_color":
            action = agent.answer("green")
        else:
            action = agent.answer("yes" if action.target == "cup-green" else "no")
        assert agent.belief["cup-green"] > 0
    assert action.target == "cup-green"


def test_structured_args_name_what_is_asked(example_scenes):
    agent = seeask.Agent(example_scenes["mugs_and_bowls"])
    for q in agent.questions:
        action = question_action(q, agent.scene)
        assert action.args["options"] == list(q.outcomes)
        if action.question in ("where_relative", "is_relative"):
            assert action.args["reference"] in agent.scene.ids
        if action.question == "is_color":
            assert action.args["color"] in action.text
        if action.question == "do_you_mean":
            assert action.target in agent.scene.ids and action.text.startswith("Do you mean the ")


def test_without_interaction_it_grounds_and_grasps(three_cups):
    agent = seeask.Agent(three_cups, AgentConfig(interaction=False))
    action = agent.instruct("the red cup")
    assert action.kind == "grasp" and action.target == "cup-red" and agent.questions_asked == 0


def test_max_questions_is_respected(three_cups):
    agent = seeask.Agent(three_cups, AgentConfig(max_questions=1))
    action = agent.instruct("the thing")
    if action.kind != "grasp":
        action = agent.answer("I'm not sure")
    assert action.kind == "grasp"


def test_dialogue_errors(three_cups):
    agent = seeask.Agent(three_cups)
    with pytest.raises(seeask.DialogueError, match="call instruct"):
        agent.answer("yes")
    action = agent.instruct("the red cup")
    assert action.kind == "grasp"
    with pytest.raises(seeask.DialogueError, match="dialogue is over"):
        agent.answer("yes")


@pytest.mark.parametrize("reply", ["asdf qwerty", "what time is it", "", "the stapler"])
def test_an_answer_that_fits_no_question_is_an_error_and_changes_nothing(three_cups, reply):
    agent = seeask.Agent(three_cups)
    agent.instruct("the cup")
    before = agent.belief
    with pytest.raises(seeask.AnswerError, match="could not use"):
        agent.answer(reply)
    assert agent.belief == before
    agent.answer("the green one")  # the dialogue goes on
    assert max(agent.belief, key=agent.belief.get) == "cup-green"


@pytest.mark.parametrize("instruction", ["", "   ", "hello there", "give me the stapler", "xyzzy"])
def test_bad_instructions_raise_instruction_errors(three_cups, instruction):
    with pytest.raises(seeask.InstructionError):
        seeask.Agent(three_cups).instruct(instruction)


def test_user_viewpoint_is_configurable(three_cups):
    agent = seeask.Agent(three_cups, AgentConfig(viewpoint="user"))
    agent.instruct("the cup on the left")
    assert max(agent.belief, key=agent.belief.get) == "cup-green"
    assert np.isclose(sum(agent.belief.values()), 1)


def test_a_landmark_out_of_sight_is_dropped_and_said(three_cups):
    agent = seeask.Agent(three_cups)
    action = agent.instruct("give me the cup next to the stapler")
    assert action.text.startswith("I can't see a stapler.")
    assert agent.notices == ["I can't see a stapler."]
    cups = [agent.belief[k] for k in ("cup-red", "cup-blue", "cup-green")]
    assert max(cups) - min(cups) < 0.02  # the rest of the instruction still counts
    with pytest.raises(seeask.InstructionError, match="stapler"):
        agent.instruct("give me the stapler")  # the target itself must be there


@pytest.mark.parametrize(("scene_name", "target"), EXAMPLE_TARGETS)
def test_dialogues_ask_nothing_odd(example_scenes, scene_name, target):
    """Over every bundled dialogue: no landmark that may be the target, nothing the user already said."""
    scene = example_scenes[scene_name]
    user = TruthfulUser(scene, target)
    agent = seeask.Agent(scene)
    color = user.color()
    instruction = f"give me the {color} {scene.objects[scene.index(target)].name}" if color else None
    action = agent.instruct(instruction or user.instruction())
    said_colour, said_place = color is not None, False
    while action.kind != "grasp":
        if action.question in ("where_relative", "is_relative"):
            assert agent.belief[action.args["reference"]] < 0.05, action.text
        if said_colour:
            assert action.question not in ("what_color", "is_color"), action.text
        if said_place:
            assert action.question != "where", action.text
        said_colour |= action.question == "what_color"
        said_place |= action.question == "where"
        action = agent.answer(user.reply(action))
    assert action.target == target


def test_a_grasp_forced_by_the_spent_budget_says_it_is_unsure(three_cups):
    agent = seeask.Agent(three_cups, AgentConfig(max_questions=1))
    action = agent.instruct("give me the cup")
    assert action.kind in ("ask", "point")
    action = agent.answer("I don't know")  # no help: three cups stay equally likely
    assert action.kind == "grasp"
    p = agent.belief[action.target]
    assert p < 0.5
    assert not action.text.startswith("Grasping")
    assert "not sure" in action.text and f"({int(p * 100)}%)" in action.text
    assert "used up my questions" in action.text
    assert action.args["confidence"] == pytest.approx(p)


def test_a_sure_grasp_sounds_sure_and_no_asking_admits_doubt(three_cups):
    agent = seeask.Agent(three_cups)
    action = agent.instruct("give me the blue cup")
    while action.kind != "grasp":
        action = agent.answer("yes" if action.target in (None, "cup-blue") else "no")
    assert action.text.startswith("Grasping") and "not sure" not in action.text
    reclip = seeask.Agent(three_cups, AgentConfig(interaction=False)).instruct("the cup")
    assert reclip.text.startswith("I'm not sure; I'll try")  # doubt, but no budget to blame


def test_a_grasp_with_questions_left_says_why_it_asks_no_more(three_cups):
    """When a question costs more than the wrong grasp it might prevent, the robot stops unsure with all
    its questions left, and says that it is the cost, not a spent budget."""
    assert seeask.Agent(three_cups).instruct("give me the cup").kind == "ask"  # at the usual cost it asks
    agent = seeask.Agent(three_cups, AgentConfig(ask_cost=15, point_cost=15))
    action = agent.instruct("give me the cup")
    assert action.kind == "grasp" and agent.questions_asked == 0
    assert action.args["stop"] == "not_worth_asking"
    assert action.text.startswith(
        "I'm not sure, but another question is unlikely to help enough; I'll try the"
    )
    assert action.text.endswith("(33%).")


def test_a_grasp_no_question_can_help_says_so():
    """Two red cups in one place, and no pointing: no question can tell them apart, and the robot says so."""
    cups = [{"id": f"cup-{k}", "label": "cup", "box": [100, 100, 200, 200], "color": "red"} for k in "ab"]
    agent = seeask.Agent(seeask.Scene.from_dict({"objects": cups}), AgentConfig(pointing=False))
    action = agent.instruct("give me the cup")
    assert action.kind == "grasp" and agent.questions_asked == 0
    assert action.args["stop"] == "no_useful_question"
    assert (
        action.text
        == "I'm not sure, and no question I could ask would tell them apart; I'll try the cup (50%)."
    )
