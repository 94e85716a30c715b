import numpy as np
import pytest

import seeask
from seeask.config import QUESTION_TYPES, AgentConfig


@pytest.fixture(scope="module")
def agent(example_scenes):
    return seeask.Agent(example_scenes["mugs_and_bowls"])


def test_every_question_type_of_table_one_and_pointing_is_offered(agent):
    kinds = {q.kind for q in agent.questions}
    assert kinds == {*QUESTION_TYPES, "point"}


def test_observation_models_are_distributions_over_answers(agent):
    for q in agent.questions:
        assert q.likelihood.shape == (len(q.outcomes), len(agent.scene))
        assert np.allclose(q.likelihood.sum(axis=0), 1.0)
        assert np.all(q.likelihood > 0)  # a user can always err


def test_pointing_is_exact_up_to_its_own_error_rate(example_scenes):
    config = AgentConfig(user_error=0.05, point_error=0.2)
    agent = seeask.Agent(example_scenes["mugs_and_bowls"], config)
    point = next(q for q in agent.questions if q.kind == "point" and q.target == 2)
    yes = point.likelihood[0]
    assert yes[2] == pytest.approx(0.8) and np.allclose(np.delete(yes, 2), 0.2)
    spoken = next(q for q in agent.questions if q.kind == "do_you_mean")
    assert spoken.likelihood[0].max() <= 0.95 + 1e-9  # spoken yes/no questions keep user_error


def test_referring_expressions_single_out_their_object(example_scenes):
    agent = seeask.Agent(example_scenes["three_cups"])
    texts = {agent.scene.ids[x]: agent.referring.describe(x) for x in range(len(agent.scene))}
    assert texts["cup-red"].text == "the red cup"  # colour is said before place when either would do
    for expression in texts.values():
        assert expression.share > 0.8
        assert len(expression.attributives) <= 3
        assert all(set(words.split()) <= set(expression.text.split()) for words in expression.attributives)


def test_without_relations_no_relational_question_or_expression(example_scenes):
    agent = seeask.Agent(example_scenes["kitchen_utensils"], AgentConfig(relations=False))
    assert not any(q.kind in ("where_relative", "is_relative") for q in agent.questions)
    for x in range(len(agent.scene)):
        text = agent.referring.describe(x).text
        assert not any(w in text for w in ("left of", "right of", "in front of", "behind"))


def test_relational_questions_name_their_landmark(example_scenes):
    agent = seeask.Agent(example_scenes["three_cups"])
    landmark_questions = [q for q in agent.questions if q.kind == "is_relative"]
    assert landmark_questions
    for q in landmark_questions:
        assert agent.referring.landmarks[q.reference][0] in q.text
