"""The Agent: the instruct / answer loop a robot stack drives.

    agent = Agent(scene)
    action = agent.instruct("give me the cup")
    while action.kind != "grasp":
        action = agent.answer(input(action.text + " "))

``instruct`` grounds the instruction into a belief over objects and plans; ``answer`` parses the reply to
the pending question, updates the belief from its response and its description, and plans again. Every
Action carries structured fields (question type, target, args) so a program can answer without reading
the text, and the belief is always available as {object_id: probability}. A grasp below
``AgentConfig.sure_belief`` says it is a guess, with its odds ("I'm not sure; I'll try the red cup (33%).").
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any, Literal

import numpy as np

from seeask.action import Action
from seeask.config import AgentConfig
from seeask.errors import AnswerError, DialogueError, InstructionError
from seeask.grounding import Grounder, NothingMatchesError
from seeask.language.answer import Answer, parse_answer
from seeask.language.expression import Entity, parse_expression
from seeask.perception.scorer import Scorer
from seeask.pomdp.belief import description_likelihood, update
from seeask.pomdp.greedy import greedy_question
from seeask.pomdp.natural import Said, ruled_out
from seeask.pomdp.planner import Plan, Planner
from seeask.pomdp.questions import YES_NO, Question, build_questions
from seeask.pomdp.referring import ReferringExpressionGenerator
from seeask.pomdp.rephrase import rephrase
from seeask.probability import percent
from seeask.scene import Scene
from seeask.vocabulary import REGIONS

RESTATEMENT_TOLERANCE = 0.1  # a description this close to the question's own yes/no model adds nothing
HEDGED_WEIGHT = 0.5  # share of a response's contrast kept when the user says they are not sure
MAX_REPEATS = 3  # a question said again on request at most this often, then the robot moves on


@dataclass(frozen=True)
class Turn:
    speaker: Literal["user", "robot"]
    text: str


class Agent:
    """SeeAsk's interactive disambiguation for one scene (defaults: the paper's SeeAsk)."""

    def __init__(self, scene: Scene, config: AgentConfig | None = None, scorer: Scorer | None = None):
        self.scene = scene
        self.config = config or AgentConfig()
        self.grounder = Grounder(
            scene, scorer, self.config.viewpoint, use_location=self.config.grounding_location
        )
        self.history: list[Turn] = []
        self._belief: np.ndarray | None = None
        self._asked: list[int] = []
        self._pending: Question | None = None
        self._repeats = 0  # times the pending question was said again on request
        self._grasped: int | None = None
        self.notices: list[str] = []  # what the robot could not find in the last instruction
        self._confirmed: int | None = None  # object the user said yes to when asked or pointed at
        self._said = Said()  # what the user said of the target: questions it answers are not asked
        self.last_plan: Plan | None = None
        self.last_answer: Answer | None = None  # the last answer as parsed, for dialogue logs

    # -- the scene's decision model, built once ---------------------------------------------------------

    @cached_property
    def referring(self) -> ReferringExpressionGenerator:
        return ReferringExpressionGenerator(self.grounder, relations=self.config.relations)

    @cached_property
    def questions(self) -> list[Question]:
        return build_questions(self.grounder.concepts, self.referring, self.config)

    @cached_property
    def planner(self) -> Planner:
        c = self.config
        return Planner(
            self.questions,
            reward_correct=c.reward_correct,
            reward_wrong=c.reward_wrong,
            depth=c.depth,
            beam=c.beam,
            min_outcome_probability=c.min_outcome_probability,
        )

    # -- state ----------------------------------------------------------------------------------------

    @property
    def belief(self) -> dict[str, float]:
        """{object_id: probability}; uniform over the prior before any instruction."""
        return dict(zip(self.scene.ids, self.belief_vector.tolist(), strict=True))

    @property
    def belief_vector(self) -> np.ndarray:
        """The belief as an array indexed like ``scene.objects``."""
        if self._belief is not None:
            return self._belief.copy()
        return self.scene.prior / self.scene.prior.sum()

    @property
    def questions_asked(self) -> int:
        return len(self._asked)

    @property
    def asked(self) -> tuple[int, ...]:
        """Indices into ``questions`` of the questions asked so far, in order."""
        return tuple(self._asked)

    @property
    def finished(self) -> bool:
        return self._grasped is not None

    # -- the loop -------------------------------------------------------------------------------------

    def instruct(self, text: str) -> Action:
        """Start a dialogue with an instruction ("give me the cup"); returns the first action.

        A landmark nothing in the scene looks like ("left of the vase") is left out of the grounding, and
        the first action's text says so ("I can't see a vase. Where is it on the table?").
        """
        self.listen(text)
        action = self._act()
        if self.notices:
            action = replace(action, text=" ".join([*self.notices, action.text]))
            self.history[-1] = Turn("robot", action.text)
        return action

    def answer(self, text: str) -> Action:
        """Reply to the pending question; returns the next action.

        A request to hear the question again ("what?", "sorry?") gets the same question, said more
        explicitly, with the belief untouched and no question counted, as often as a patient person
        would (``MAX_REPEATS``); only after that does the robot move on, as after "I'm not sure".
        """
        parsed = self.observe(text)
        if parsed.clarify and self._repeats < MAX_REPEATS:
            self._repeats += 1
            return self._repeat()
        return self._act()

    # -- the same steps without the planner, for external policies (the Gymnasium environment) --------

    def listen(self, text: str) -> None:
        """Ground an instruction into the belief and start a new dialogue; no action is chosen."""
        if not isinstance(text, str):
            raise InstructionError(f"the instruction must be text, got {type(text).__name__}")
        # a landmark out of sight is left out, and words that say nothing here are ignored: say so
        entity, belief = self.grounder.understand(text)
        self.notices = [f"I can't see {_with_article(p)}." for p in entity.unseen]
        self.notices += [f"I didn't get {' '.join(p.split())!r}." for p in entity.ignored if p.strip()]
        self._said = Said()
        self._said.hear(entity, self.grounder.posterior)
        self.history = [Turn("user", text)]
        self._belief = belief
        self._asked = []
        self._pending = None
        self._grasped = None
        self._confirmed = None

    def observe(self, text: str) -> Answer:
        """Update the belief from an answer to the pending question; no action is chosen.

        Returns the parsed answer; one that is unsure or asks for the question again changes nothing.
        """
        if self._belief is None:
            raise DialogueError("no instruction yet: call instruct() first, e.g. instruct('give me the cup')")
        if self._grasped is not None:
            raise DialogueError(
                f"the dialogue is over (grasped {self.scene.ids[self._grasped]!r}); "
                "call instruct() to start anew"
            )
        if self._pending is None:
            raise DialogueError("no question is pending: the robot has not asked anything to answer")
        question = self._pending
        options = None if question.outcomes == YES_NO else question.outcomes
        parsed = parse_answer(text, options)
        self.last_answer = parsed
        if parsed.unsure or parsed.clarify:
            self.history.append(Turn("user", text))
            return parsed
        described = _described(parsed)
        likelihoods = self._evidence(parsed, question, described)
        self.history.append(Turn("user", text))
        self._belief = update(self._belief, *likelihoods)
        self._hear(question, parsed, described)
        if question.target is not None and parsed.response == "yes":
            self._confirmed = question.target
        return parsed

    def ask(self, index: int) -> Action:
        """Ask ``questions[index]`` (chosen by an outside policy)."""
        if self._belief is None or self._grasped is not None:
            raise DialogueError("ask() needs a dialogue in progress: call listen() or instruct() first")
        if index in self._asked:
            raise DialogueError(f"question {index} ({self.questions[index].text!r}) was already asked")
        question = self.questions[index]
        self._asked.append(index)
        self._pending = question
        self._repeats = 0
        action = _action_for(question, self.scene)
        self.history.append(Turn("robot", action.text))
        return action

    def grasp(self, target: int) -> Action:
        """Grasp object ``target`` (an index into scene.objects), ending the dialogue."""
        self._grasped = target
        self._pending = None
        expression = self.referring.describe(target).text
        confidence = float(self.belief_vector[target])
        action = Action(
            "grasp",
            self._grasp_text(expression, confidence),
            target=self.scene.ids[target],
            args={"expression": expression, "confidence": confidence},
        )
        self.history.append(Turn("robot", action.text))
        return action

    # -- internals ------------------------------------------------------------------------------------

    def _grasp_text(self, expression: str, confidence: float) -> str:
        """A sure grasp says so plainly; an unsure one says it is a try and how likely it is right, so a
        grasp forced by the spent question budget never sounds as confident as one the belief supports."""
        if confidence >= self.config.sure_belief:
            return f"Grasping {expression}."
        spent = self.config.interaction and 0 < self.config.max_questions <= len(self._asked)
        why = "I've used up my questions and " if spent else ""
        return f"{why}I'm not sure; I'll try {expression} ({percent(confidence)})."

    def _evidence(self, parsed: Answer, question: Question, described: Entity | None) -> list[np.ndarray]:
        """Likelihood vectors of the response and the description (``described``, parsed); AnswerError
        when neither is usable."""
        eps = self.config.user_error
        out: list[np.ndarray] = []
        if parsed.response in question.outcomes:
            observed = question.likelihood[question.outcomes.index(parsed.response)]
            if parsed.hedged:  # "I think so but not sure": the same evidence, with less contrast
                observed = HEDGED_WEIGHT * observed + (1 - HEDGED_WEIGHT) * observed.mean()
            out.append(observed)
        elif parsed.response in REGIONS:  # a coarser place than the cell asked for, e.g. "on the left"
            region = list(REGIONS).index(parsed.response)
            out.append(description_likelihood(self.grounder.concepts.regions[:, region], eps))
        problem = None
        if described is not None:
            antecedent = self._antecedent(question)
            try:
                fit = self.grounder.likelihood(described, antecedent, context=self._belief)
                if not (out and _restates(fit, question, eps)):
                    out.append(description_likelihood(fit, eps))
            except NothingMatchesError as exc:
                problem = str(exc)
            except InstructionError:
                problem = None
        if not out:
            expected = "yes or no" if question.outcomes == YES_NO else ", ".join(question.outcomes)
            why = f" ({problem})" if problem else ""
            raise AnswerError(
                f"could not use {parsed.text.strip()!r} as an answer to {question.text!r}{why}: "
                f"answer {expected}, or describe the object you mean"
            )
        return out

    def _hear(self, question: Question, parsed: Answer, described: Entity | None) -> None:
        """Keep what an answer said of the target, so no later question asks it again."""
        self._said.hear_response(question, parsed.response, len(self.scene))
        if described is None:
            return
        antecedent = self._antecedent(question)
        self._said.hear(described, lambda landmark: self.grounder.posterior(landmark, antecedent))

    def _antecedent(self, question: Question) -> int | None:
        """The object "it" and "the other one" refer to: the one this question names, else the last named."""
        for q in (question, *(self.questions[i] for i in reversed(self._asked))):
            named = q.target if q.target is not None else q.reference
            if named is not None:
                return named
        return None

    def _repeat(self) -> Action:
        """The pending question again, said more explicitly (seeask.pomdp.rephrase)."""
        question = self._pending
        text = rephrase(question, self.scene, self.grounder.concepts, self.referring, self._belief)
        action = replace(_action_for(question, self.scene), text=text)
        self.history.append(Turn("robot", action.text))
        return action

    def _act(self) -> Action:
        remaining = self.config.max_questions - len(self._asked)
        depth = min(self.config.depth, remaining) if self.config.interaction else 0
        if self.config.policy == "greedy":
            self.last_plan = None
            choice = (
                None
                if depth == 0
                else greedy_question(
                    self._belief, self.questions, self._asked, self._confirmed, self.config.greedy_confidence
                )
            )
            if choice is None:
                return self.grasp(
                    self._confirmed if self._confirmed is not None else int(np.argmax(self._belief))
                )
            return self.ask(choice)
        cells, candidate = self.grounder.concepts.cells, self.config.candidate_belief
        odd = ruled_out(self.questions, self._belief, self._said, cells, candidate)
        plan = self.planner.plan(self._belief, self._asked, depth=depth, excluded=odd)
        self.last_plan = plan
        return self.grasp(plan.grasp) if plan.question is None else self.ask(plan.question)


def _described(parsed: Answer) -> Entity | None:
    """The answer's description, parsed once for both the belief update and what was said; None when
    there is none or it describes nothing."""
    if parsed.description is None:
        return None
    try:
        return parse_expression(parsed.description, allow_anaphora=True)
    except InstructionError:
        return None


def _restates(fit: np.ndarray, question: Question, eps: float) -> bool:
    """True when a description only says the yes or no again ("no, it's not blue" to "Is it blue?").

    Counting it as well would square one observation, and a wrong "no" could then hardly be taken back.
    """
    if question.outcomes != YES_NO:
        return False
    asked = (question.likelihood[0] - eps) / (1 - 2 * eps)  # P(yes | x) before the user-error mix
    return min(np.abs(fit - asked).max(), np.abs(fit - (1 - asked)).max()) < RESTATEMENT_TOLERANCE


def _with_article(phrase: str) -> str:
    return f"{'an' if phrase[:1] in 'aeiou' else 'a'} {phrase}"


def _action_for(question: Question, scene: Scene) -> Action:
    args: dict[str, Any] = {"options": list(question.outcomes)}
    if question.color is not None:
        args["color"] = question.color
    if question.region is not None:
        args["location"] = question.region
    if question.relation is not None:
        args["relation"] = question.relation
    if question.reference is not None:
        args["reference"] = scene.ids[question.reference]
    target = scene.ids[question.target] if question.target is not None else None
    if question.kind == "point":
        return Action("point", question.text, question=None, target=target, args=args)
    return Action("ask", question.text, question=question.kind, target=target, args=args)
