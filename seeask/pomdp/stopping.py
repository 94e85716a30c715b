"""Why a grasp ends the dialogue, and how the robot says it.

A grasp at ``AgentConfig.sure_belief`` or above is sure. One below it is a try, and the robot says why
it asks no more: it may not ask, it has used up its questions, no question left tells the candidates
apart, or the planner's look-ahead expects no question to gain more than it costs (it weighs a
question's cost against the wrong grasps it would prevent). ``Action.args["stop"]`` names the reason.
"""

from __future__ import annotations

import numpy as np

from seeask.config import AgentConfig
from seeask.pomdp.planner import Plan
from seeask.probability import percent

STOP_WORDS = {
    "sure": "Grasping {it}.",
    "no_asking": "I'm not sure; I'll try {it} ({odds}).",
    "questions_spent": "I've used up my questions and I'm not sure; I'll try {it} ({odds}).",
    "no_useful_question": "I'm not sure, and no question I could ask would tell them apart; "
    "I'll try {it} ({odds}).",
    "not_worth_asking": "I'm not sure, but another question is unlikely to help enough; "
    "I'll try {it} ({odds}).",
}


def stop_reason(confidence: float, config: AgentConfig, asked: int, last_plan: Plan | None) -> str:
    """Why the robot grasps now (a key of STOP_WORDS), after ``asked`` questions, the belief in the
    object grasped being ``confidence`` and ``last_plan`` the planner's last decision."""
    if confidence >= config.sure_belief:
        return "sure"
    if not config.interaction or config.max_questions == 0:
        return "no_asking"
    if asked >= config.max_questions:
        return "questions_spent"
    if last_plan is not None and not np.isfinite(last_plan.question_values).any():
        return "no_useful_question"  # every question left is asked, odd now, or the same for all
    return "not_worth_asking"  # the planner's look-ahead: no question gains more than it costs


def grasp_words(stop: str, expression: str, confidence: float) -> str:
    """A sure grasp says so plainly; an unsure one says it is a try, how likely it is right and why the
    robot asks no more, so a grasp below ``sure_belief`` never sounds as sure as one the belief supports,
    nor like one the robot could have avoided by asking."""
    return STOP_WORDS[stop].format(it=expression, odds=percent(confidence))
