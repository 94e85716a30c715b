"""The Agent: the instruct / answer loop a robot stack drives.

    agent = Agent(scene)
    action = agent.instruct("give me the cup")
    while action.kind != "grasp":
        action = agent.answer(input(action.text + " "))

``instruct`` grounds the instruction into a belief over objects and plans; ``answer`` parses the reply to
the pending question, updates the belief from its response and its description, and plans again. Every
Action carries structured fields (question type, target, args) so a program can answer without reading
the text, and the belief is always available as {object_id: probability}. A grasp below
``AgentConfig.sure_belief`` says it is a guess, with its odds and why the robot asks no more ("I've used
up my questions and I'm not sure; I'll try the red cup (33%)."); ``args["stop"]`` names that reason
(``pomdp.stopping``). ``max_wrong_grasp`` sets the belief at which the robot grasps, asking the planner's
questions until then and grasping as soon as it is reached (``pomdp.risk``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Literal

import numpy as np

from seeask.action import Action
from seeask.config import AgentConfig
from seeask.errors import AnswerError, DialogueError, InstructionError
from seeask.grounding import Grounder, NothingMatchesError
from seeask.language.answer import Answer, parse_answer
from seeask.language.expression import Entity, parse_description
from seeask.language.replies import Naming, denies_seeing, naming, rejection
from seeask.perception.scorer import Scorer
from seeask.pomdp.belief import description_likelihood, update
from seeask.pomdp.conformal import conformal_question
from seeask.pomdp.greedy import greedy_question
from seeask.pomdp.natural import Said, ruled_out
from seeask.pomdp.planner import Plan, Planner
from seeask.pomdp.questions import YES_NO, Question, build_questions, named_by, question_action, restates
from seeask.pomdp.referring import ReferringExpressionGenerator
from seeask.pomdp.repairs import called_for, leaning_on, lowered, not_followed, unseen_colours
from seeask.pomdp.rephrase import rephrase
from seeask.pomdp.risk import stop_belief
from seeask.pomdp.stopping import declined, grasp_words, offer, stop_reason, why_no_more
from seeask.pomdp.teaching import Nouns
from seeask.scene import Scene
from seeask.vocabulary import COLORS, REGIONS

HEDGED_WEIGHT = 0.5  # share of a response's contrast kept when the user says they are not sure
MAX_REPEATS = 3  # a question said again on request at most this often, then the robot moves on


@dataclass(frozen=True)
class Turn:
    speaker: Literal["user", "robot"]
    text: str


class Agent:
    """SeeAsk's interactive disambiguation for one scene (defaults: the paper's SeeAsk).

    ``words`` are words taught before (``{"pencil": ["scissors-1"]}``, e.g. a kept lexicon's): each
    names its objects from the start, as a word taught in this dialogue does.
    """

    def __init__(
        self,
        scene: Scene,
        config: AgentConfig | None = None,
        scorer: Scorer | None = None,
        words: Mapping[str, Sequence[str]] | None = None,
    ):
        self.scene = scene
        self.config = config or AgentConfig()
        self._stop_at = stop_belief(self.config)  # a rate the calibration cannot certify fails here, at once
        self.grounder = Grounder(
            scene, scorer, self.config.viewpoint, use_location=self.config.grounding_location
        )
        for word, ids in (words or {}).items():
            self.grounder.taught[word] = frozenset(scene.index(i) for i in ids)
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
        self.last_move: Literal["instruct", "answer", "correct"] = "instruct"  # what the last turn was
        self.nouns = Nouns(self.grounder)  # the target's noun: kin asked about, words being learned
        self._lowered: set[int] = set()  # detections the user said are not there
        self._remarks: list[str] = []  # what the robot says before its next action
        self._offered: int | None = None  # what it asked to try anyway (max_wrong_grasp, budget spent)
        self._declined = False  # the user said no to trying it: the next words are the instruction again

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

    @property
    def words(self) -> dict[str, list[str]]:
        """The words taught so far, in this dialogue or before: {word: ids of the objects it names}."""
        ids = self.scene.ids
        return {w: [ids[i] for i in sorted(xs)] for w, xs in sorted(self.grounder.taught.items()) if xs}

    # -- the loop -------------------------------------------------------------------------------------

    def instruct(self, text: str) -> Action:
        """Start a dialogue with an instruction ("give me the cup"); returns the first action.

        A landmark nothing in the scene looks like ("left of the vase") is left out of the grounding, and
        the first action's text says so ("I can't see a vase. Where is it on the table?"). A noun that is
        not here but has kin here asks about the kin ("I don't see a bear. Do you mean the toy?"); one
        that may name a thing the detector has no name for points ("I don't know what a pencil looks
        like. Is it this one?"). After a grasp, words rejecting it ("no wait, the other one") correct it.
        """
        if self.finished and isinstance(text, str) and (rest := rejection(text)) is not None:
            return self.correct(text, rest)
        self.listen(text)
        self.last_move = "instruct"
        return self._said_with(self._act(), self.notices)

    def answer(self, text: str) -> Action:
        """Reply to the pending question; returns the next action.

        A request to hear the question again ("what?", "sorry?") gets the same question, said more
        explicitly, with the belief untouched and no question counted, as often as a patient person
        would (``MAX_REPEATS``); only after that does the robot move on, as after "I'm not sure".
        After a grasp, only words that reject it are an answer (``correct``).
        """
        if self.finished and isinstance(text, str) and (rest := rejection(text)) is not None:
            return self.correct(text, rest)
        if self._declined or self._offered is not None:  # "shall I try it anyway?" asked, or declined
            return self.instruct(text) if self._declined else self._try_anyway(text)
        parsed = self.observe(text)
        self.last_move = "answer"
        if parsed.clarify and self._repeats < MAX_REPEATS:
            self._repeats += 1
            return self._repeat()
        return self._said_with(self._act(), self._remarks)

    def correct(self, text: str, rest: str = "") -> Action:
        """After a grasp the user rejected ("not that one"), go on from the belief the grasp was made on,
        with the grasped object ruled out and what else the words say (``rest``: "the other one", "the
        red one") as evidence; a word taught for the grasped object in this dialogue is taken back. A
        description naming another kind ("no, the banana") grounds afresh instead."""
        if self._grasped is None:
            raise DialogueError("nothing was grasped yet: there is no grasp to correct")
        grasped = self._grasped
        entity = parse_description(rest)
        fresh = entity is not None and entity.phrase is not None and not self._fits(entity.phrase, grasped)
        if fresh:
            belief, notices = self._grounded(entity)
        else:
            belief, notices = self._belief, []
            if entity is not None:
                fit = self.grounder.likelihood(entity, grasped, context=belief)
                belief = update(belief, description_likelihood(fit, self.config.user_error))
        self.nouns.take_back(grasped)
        if fresh:
            self._start(entity, text)
        else:
            self.history.append(Turn("user", text))
        self._belief = update(belief, np.arange(len(self.scene)) != grasped)
        self._grasped = self._pending = self._confirmed = None
        self.last_move = "correct"
        return self._said_with(self._act(), ["Sorry.", *notices])

    # -- the same steps without the planner, for external policies (the Gymnasium environment) --------

    def listen(self, text: str) -> None:
        """Ground an instruction into the belief and start a new dialogue; no action is chosen."""
        if not isinstance(text, str):
            raise InstructionError(f"the instruction must be text, got {type(text).__name__}")
        entity = self.grounder.read(text)  # raises InstructionError when no word names an object here
        belief, self.notices = self._grounded(entity, text)
        self._start(entity, text)
        self._belief = belief

    def observe(self, text: str) -> Answer:
        """Update the belief from an answer to the pending question; no action is chosen.

        Returns the parsed answer; one that is unsure or asks for the question again changes nothing.
        "I don't see that" of the object the question names lowers that detection; "that's a stapler"
        teaches a word for the object under discussion (see ``_teach``).
        """
        if self._belief is None:
            raise DialogueError(
                "no instruction yet: call instruct() first, e.g. instruct('give me the cup')", "not_started"
            )
        if self._grasped is not None:
            grasped = self.scene.ids[self._grasped]
            raise DialogueError(
                f"the dialogue is over (grasped {grasped!r}); call instruct() to start anew",
                "finished",
                grasped,
            )
        if self._pending is None:
            raise DialogueError("no question is pending: the robot has not asked anything to answer")
        question = self._pending
        self._remarks = []
        named = named_by(question)
        if named is not None and isinstance(text, str) and denies_seeing(text):
            return self._not_there(text, named)
        taught = naming(text) if isinstance(text, str) else None
        if taught is not None and self.nouns.is_new_word(taught.word):
            return self._teach(text, taught, question)
        options = None if question.outcomes == YES_NO else question.outcomes
        parsed = parse_answer(text, options)
        self.last_answer = parsed
        if parsed.unsure or parsed.clarify:
            self.history.append(Turn("user", text))
            return parsed
        described = parse_description(parsed.description)
        likelihoods = self._evidence(parsed, question, described)
        self.history.append(Turn("user", text))
        said = [t.color for t in (described.colors if described is not None else []) if not t.negated]
        said += [parsed.response] if question.kind == "what_color" and parsed.response in COLORS else []
        color_yes, candidate = self.grounder.concepts.color_yes, self.config.candidate_belief
        heard = self.nouns.hear(question, parsed.response, self._belief)  # the kin, the word ruled out
        self._remarks += not_followed(described) + unseen_colours(said, color_yes, heard, candidate)
        self._belief = update(heard, *likelihoods)
        self._hear(question, parsed, described)
        if question.target is not None and parsed.response == "yes":
            self._confirmed = question.target
            if self.nouns.learning is not None:  # the word now names it, as it will the next time
                self.nouns.bind(self.nouns.learning, question.target)
                named = np.arange(len(self.scene)) == question.target
                self._belief = update(self._belief, np.where(named, 1.0, self.config.user_error))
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
        action = question_action(question, self.scene)
        self.history.append(Turn("robot", action.text))
        return action

    def grasp(self, target: int, stop: str | None = None) -> Action:
        """Grasp object ``target`` (an index into scene.objects), ending the dialogue; ``stop``: why."""
        self._grasped = target
        self._pending = self._offered = None
        expression = self._expression(target)
        confidence = float(self.belief_vector[target])
        stop = stop or stop_reason(confidence, self.config, len(self._asked), self.last_plan)
        action = Action(
            "grasp",
            grasp_words(stop, expression, confidence),
            target=self.scene.ids[target],
            args={"expression": expression, "confidence": confidence, "stop": stop},
        )
        self.history.append(Turn("robot", action.text))
        return action

    # -- internals ------------------------------------------------------------------------------------

    def _grounded(self, entity: Entity, text: str | None = None) -> tuple[np.ndarray, list[str]]:
        """The belief an instruction gives and what to say of it first (``Nouns.ground``); detections
        the user said are not there stay unlikely."""
        belief, notices = self.nouns.ground(entity, text)
        return update(belief, lowered(len(self.scene), self._lowered, self.config.user_error)), notices

    def _start(self, entity: Entity, text: str) -> None:
        """A new dialogue about ``entity`` (the instruction said as ``text``)."""
        self.nouns.start(entity)
        self._said = Said()
        self._said.hear(entity, self.grounder.posterior)
        self.history = [Turn("user", text)]
        self._asked, self._declined = [], False
        self._pending = self._grasped = self._confirmed = self._offered = None
        self._remarks = []

    def _teach(self, text: str, named: Naming, question: Question) -> Answer:
        """ "that's a stapler", "the pencil is the long black one": a word taught (``Nouns.teach``)."""
        c = self.config
        antecedent = self._antecedent(question)
        reading = self.nouns.teach(named, question, self._belief, antecedent, c.user_error)
        if reading.response == "yes" and question.target is not None:
            self._confirmed = question.target
        self.last_answer = Answer(text, reading.response, named.description)
        self.history.append(Turn("user", text))
        self._belief = update(self._belief, *reading.likelihoods)
        return self.last_answer

    def _not_there(self, text: str, detection: int) -> Answer:
        """The user does not see the object the question named: a false detection. It becomes unlikely
        as the target and is no landmark of any later question; the robot says so and moves on."""
        self._lowered.add(detection)
        self._belief = update(self._belief, lowered(len(self.scene), {detection}, self.config.user_error))
        name = self.referring.landmarks.get(detection, (self.referring.describe(detection).text,))[0]
        self._remarks.append(f"Sorry, I'll leave {name} out.")
        self.last_answer = Answer(text, None, None)
        self.history.append(Turn("user", text))
        return self.last_answer

    def _fits(self, phrase: str, x: int) -> bool:
        """True when object ``x`` is of the kind ``phrase`` names ("the other cup" after a cup)."""
        try:
            fit = self.grounder.likelihood(Entity(phrase=phrase))
        except NothingMatchesError:
            return False
        return bool(fit[x] >= 0.5 * fit.max())

    def _said_with(self, action: Action, lines: Sequence[str]) -> Action:
        """The action, its text led by what the robot must say first (notices, remarks)."""
        if not lines:
            return action
        action = replace(action, text=" ".join([*lines, action.text]))
        self.history[-1] = Turn("robot", action.text)
        return action

    def _evidence(self, parsed: Answer, question: Question, described: Entity | None) -> list[np.ndarray]:
        """Likelihood vectors of the response and the description (``described``, parsed); AnswerError
        when neither is usable, or the description names nothing here ("no, the keyboard": not used)."""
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
                if not (out and restates(fit, question, eps)):
                    out.append(description_likelihood(fit, eps))
            except NothingMatchesError as exc:  # what the yes or no was said of is not seen
                problem, out = str(exc), []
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

    def _antecedent(self, question: Question | None) -> int | None:
        """The object "it" and "the other one" refer to: the one this question names, else the last named."""
        asked = (self.questions[i] for i in reversed(self._asked))
        for q in (question, *asked) if question is not None else asked:
            named = q.target if q.target is not None else q.reference
            if named is not None:
                return named
        return None

    def _repeat(self) -> Action:
        """The pending question again, said more explicitly (seeask.pomdp.rephrase)."""
        question = self._pending
        text = rephrase(question, self.scene, self.grounder.concepts, self.referring, self._belief)
        action = replace(question_action(question, self.scene), text=text)
        self.history.append(Turn("robot", action.text))
        return action

    def _rule_question(self) -> int | None:
        """The question a baseline's rule asks next (None: grasp): greedy or conformal (KnowNo)."""
        if self.config.policy == "conformal":
            return conformal_question(
                self._belief, self.questions, self._asked, self.config.conformal_threshold
            )
        return greedy_question(
            self._belief, self.questions, self._asked, self._confirmed, self.config.greedy_confidence
        )

    def _act(self) -> Action:
        if self._stop_at is not None and self._belief.max() >= self._stop_at:  # the rule: grasp now
            return self.grasp(int(np.argmax(self._belief)))
        if self.config.interaction and len(self._asked) < self.config.max_questions:
            nouns = self.nouns
            called = called_for(
                self.questions, self._asked, self._belief, nouns.kin, nouns.learning is not None
            )
            if called is not None:
                return self.ask(called)
        remaining = self.config.max_questions - len(self._asked)
        depth = min(self.config.depth, remaining) if self.config.interaction else 0
        if self.config.policy in ("greedy", "conformal"):
            self.last_plan = None
            choice = None if depth == 0 else self._rule_question()
            if choice is None:
                return self.grasp(
                    self._confirmed if self._confirmed is not None else int(np.argmax(self._belief))
                )
            return self.ask(choice)
        cells, candidate = self.grounder.concepts.cells, self.config.candidate_belief
        odd = ruled_out(self.questions, self._belief, self._said, cells, candidate)
        odd += sorted(leaning_on(self.questions, self.referring, self._lowered)) if self._lowered else []
        plan = self.planner.plan(self._belief, self._asked, depth=depth, excluded=odd)
        self.last_plan = plan
        if plan.question is None and self._stop_at is not None:  # below the rule's belief: no grasp yet
            return self._held_back(plan)
        return self.grasp(plan.grasp) if plan.question is None else self.ask(plan.question)

    def _expression(self, x: int) -> str:
        taught = self.nouns.name_of(x)
        return f"the {taught}" if taught else self.referring.describe(x).text

    def _held_back(self, plan: Plan) -> Action:
        """The planner would grasp, the risk rule forbids it: the planner's best question instead, or with
        none left (budget spent, none useful) the robot says so and asks whether to try anyway."""
        if np.isfinite(plan.question_values).any():
            return self.ask(int(np.argmax(plan.question_values)))
        self._offered = x = plan.grasp
        stop = why_no_more(self.config, len(self._asked), plan)
        action = offer(stop, self._expression(x), self.scene.ids[x])
        self.history.append(Turn("robot", action.text))
        return action

    def _try_anyway(self, text: str) -> Action:
        """The answer to "shall I try it anyway?": a yes grasps it, a no grasps nothing and waits for the
        instruction said again (``instruct``)."""
        parsed = parse_answer(text, None)
        if parsed.response not in YES_NO:
            raise AnswerError(f"answer yes or no: shall I try it anyway? (got {text.strip()!r})")
        self.history.append(Turn("user", text))
        self.last_answer, self.last_move = parsed, "answer"
        if parsed.response == "yes":
            return self.grasp(self._offered, stop="asked_to_try")
        self._offered, self._declined = None, True
        self.history.append(Turn("robot", declined().text))
        return declined()
