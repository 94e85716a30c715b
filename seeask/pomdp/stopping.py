"""Why a grasp ends the dialogue, and how the robot says it.

A grasp at ``AgentConfig.sure_belief`` or above is sure. One below it is a try, and the robot says why
it asks no more: it may not ask, it has used up its questions, no question left tells the candidates
apart, or the planner's look-ahead expects no question to gain more than it costs (it weighs a
question's cost against the wrong grasps it would prevent). ``Action.args["stop"]`` names the reason.
Under ``AgentConfig.max_wrong_grasp`` (or ``stop_belief``) the robot grasps as soon as its belief reaches
the rule's ("rule_met" below ``sure_belief``); a grasp below it is not made but offered (``offer``: "shall
I try it anyway?"), and made ("asked_to_try") only on the user's yes.
"""

from __future__ import annotations

import numpy as np

from seeask.action import Action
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
    "asked_to_try": "All right, I'll try {it} ({odds}).",
    "rule_met": "I'm sure enough for the risk I may take; I'll take {it} ({odds}).",
}
# AgentConfig.max_wrong_grasp withholds the grasp the belief does not support: the robot asks instead
OFFER_WORDS = {
    "no_asking": "I'm not sure; shall I try {it} anyway?",
    "questions_spent": "I've used up my questions and I'm still not sure; shall I try {it} anyway?",
    "no_useful_question": "I'm still not sure, and no question I could ask would tell them apart; "
    "shall I try {it} anyway?",
}
DECLINED = "All right, I won't grasp anything. Tell me again which one you mean."


def stop_reason(confidence: float, config: AgentConfig, asked: int, last_plan: Plan | None) -> str:
    """Why the robot grasps now (a key of STOP_WORDS), after ``asked`` questions, the belief in the
    object grasped being ``confidence`` and ``last_plan`` the planner's last decision."""
    if confidence >= config.sure_belief:
        return "sure"
    ruled = config.max_wrong_grasp is not None or config.stop_belief is not None
    return "rule_met" if ruled else why_no_more(config, asked, last_plan)


def why_no_more(config: AgentConfig, asked: int, last_plan: Plan | None) -> str:
    """Why the robot asks nothing more, whatever its belief (a key of STOP_WORDS but "sure")."""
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


def offer(stop: str, expression: str, target: str) -> Action:
    """ "Shall I try {it} anyway?": the grasp the risk rule withheld, offered with why no question is left."""
    text = OFFER_WORDS[stop].format(it=expression)
    return Action("ask", text, question="try_anyway", target=target, args={"options": ["yes", "no"]})


def declined() -> Action:
    """After a no to the offer: nothing is grasped, and the robot waits for the instruction again."""
    return Action("ask", DECLINED, question="instruction", args={"options": []})
