"""A Gymnasium environment over the benchmark's episodes, for training and comparing learned policies.

``reset()`` draws the next episode (world, user, target, instruction kind) exactly as the benchmark does
and returns the instruction with the belief SeeAsk's perception and grounding give it. ``step(action)``
takes one of a fixed layout of discrete actions, asks or grasps through the same Agent, and returns the
simulated user's answer, the reward (-1 per question, +10 / -10 for the grasp) and termination. The
environment is the only source of truth: the policy sees the belief and the texts, never the target.

Action layout (``MAX_OBJECTS`` = 16 slots; ``info["action_mask"]`` marks the ones valid now):

| range | action |
|---|---|
| 0 .. 15 | grasp object slot k |
| 16 .. 31 | point at object slot k |
| 32 .. 47 | "Do you mean <object k>?" |
| 48, 49 | "What colour is it?", "Where is it on the table?" |
| 50 .. 62 | "Is it <colour c>?" |
| 63 .. 75 | "Is it <region r>?" |
| 76 .. 91 | "Where is it relative to <object k>?" |
| 92 .. 155 | "Is it <relation d> of <object k>?" (d major: left, right, front, behind) |
"""

from __future__ import annotations

from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from seeask.agent import Action, Agent
from seeask.errors import AnswerError, InstructionError
from seeask.sim.bench.episode import PROFILE_BY_NAME, EpisodeSpec, gesture_of, perception_of, world_of
from seeask.sim.bench.methods import BY_NAME
from seeask.sim.bench.protocol import protocol_episodes
from seeask.sim.users.simulated_user import SimulatedUser
from seeask.vocabulary import COLORS, REGIONS, RELATIONS

MAX_OBJECTS = 16
GRASP, POINT, MEAN = 0, MAX_OBJECTS, 2 * MAX_OBJECTS
WHAT_COLOR, WHERE = 3 * MAX_OBJECTS, 3 * MAX_OBJECTS + 1
IS_COLOR = WHERE + 1
IS_LOCATION = IS_COLOR + len(COLORS)
WHERE_RELATIVE = IS_LOCATION + len(REGIONS)
IS_RELATIVE = WHERE_RELATIVE + MAX_OBJECTS
N_ACTIONS = IS_RELATIVE + len(RELATIONS) * MAX_OBJECTS
TEXT = 512


def _slot(question) -> int | None:
    """The fixed action index of one of the agent's questions (None: its object has no slot)."""
    kind = question.kind
    for index in (question.target, question.reference):
        if index is not None and index >= MAX_OBJECTS:
            return None
    if kind == "point":
        return POINT + question.target
    if kind == "do_you_mean":
        return MEAN + question.target
    if kind == "what_color":
        return WHAT_COLOR
    if kind == "where":
        return WHERE
    if kind == "is_color":
        return IS_COLOR + COLORS.index(question.color)
    if kind == "is_location":
        return IS_LOCATION + list(REGIONS).index(question.region)
    if kind == "where_relative":
        return WHERE_RELATIVE + question.reference
    return IS_RELATIVE + RELATIONS.index(question.relation) * MAX_OBJECTS + question.reference


class SeeAskEnv(gym.Env):
    """Episodes of the paper's protocol as a Gymnasium environment."""

    metadata: ClassVar[dict] = {"render_modes": ["ansi"]}

    def __init__(
        self,
        episodes: list[EpisodeSpec] | None = None,
        noise: str = "paper",
        user_error: float | None = None,
        max_questions: int = 5,
        perception: str = "SeeAsk",
        render_mode: str | None = None,
    ):
        self.episodes = episodes if episodes is not None else protocol_episodes("paper")
        self.noise = noise
        self.user_error = user_error
        self.max_questions = max_questions
        self.method = BY_NAME[perception]  # whose perception (open or closed vocabulary) the agent gets
        self.render_mode = render_mode
        self.action_space = spaces.Discrete(N_ACTIONS)
        self.observation_space = spaces.Dict(
            {
                "belief": spaces.Box(0.0, 1.0, (MAX_OBJECTS,), dtype=np.float64),
                "objects": spaces.MultiBinary(MAX_OBJECTS),
                "questions_left": spaces.Discrete(max_questions + 1),
                "instruction": spaces.Text(TEXT),
                "answer": spaces.Text(TEXT),
            }
        )
        self._next = 0
        self.agent: Agent | None = None

    # -- gymnasium API --------------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options and "episode" in options:
            self._next = int(options["episode"])
        elif seed is not None:
            self._next = int(self.np_random.integers(len(self.episodes)))
        self.spec_now = self.episodes[self._next % len(self.episodes)]
        self._next += 1
        spec = self.spec_now
        world = world_of(spec)
        profile = PROFILE_BY_NAME[spec.profile]
        self.instruction = SimulatedUser(world, spec.target, profile, seed=spec.seed).instruction(spec.kind)
        self.user = SimulatedUser(world, spec.target, profile, seed=spec.seed + 1, error_rate=self.user_error)
        self.seen = perception_of(spec, self.noise, self.method.closed_vocabulary)
        self.agent = Agent(self.seen.scene, self.method.agent_config(self.max_questions))
        self.answer_text = ""
        slots = ((_slot(q), i) for i, q in enumerate(self.agent.questions))
        self._slots = {slot: i for slot, i in slots if slot is not None}
        try:
            self.agent.listen(self.instruction)
        except InstructionError:  # perception saw nothing of the kind named: only "some object" is known
            self.agent.listen("something")
        return self._observation(), self._info()

    def step(self, action: int):
        agent = self.agent
        if agent is None:
            raise RuntimeError("call reset() before step()")
        action = int(action)
        if not self._info()["action_mask"][action]:
            raise ValueError(f"action {action} is not valid now; see info['action_mask']")
        if action < POINT:
            done = agent.grasp(action)
            grasped = self.seen.truth[done.target]  # the world object (None: a spurious detection)
            success = grasped == self.spec_now.target
            self.answer_text = ""
            return (
                self._observation(),
                (10.0 if success else -10.0),
                True,
                False,
                {**self._info(), "success": success, "grasped": grasped},
            )
        asked: Action = agent.ask(self._slots[action])
        reply = self.user.reply(asked, gesture_of(asked, agent.scene))
        try:
            agent.observe(reply)
        except AnswerError:
            reply = f"{reply} (not understood)"
        self.answer_text = reply
        return self._observation(), -1.0, False, False, {**self._info(), "question": asked.text}

    def render(self):
        if self.agent is None:
            return ""
        return "\n".join(f"{t.speaker}: {t.text}" for t in self.agent.history)

    # -- helpers --------------------------------------------------------------------------------------

    def _observation(self) -> dict[str, Any]:
        n = len(self.agent.scene)
        belief = np.zeros(MAX_OBJECTS)
        belief[: min(n, MAX_OBJECTS)] = self.agent.belief_vector[:MAX_OBJECTS]
        objects = np.zeros(MAX_OBJECTS, dtype=np.int8)
        objects[: min(n, MAX_OBJECTS)] = 1
        return {
            "belief": belief,
            "objects": objects,
            "questions_left": self.max_questions - self.agent.questions_asked,
            "instruction": self.instruction[:TEXT],
            "answer": self.answer_text[:TEXT],
        }

    def _info(self) -> dict[str, Any]:
        mask = np.zeros(N_ACTIONS, dtype=bool)
        n = min(len(self.agent.scene), MAX_OBJECTS)
        mask[GRASP : GRASP + n] = True
        if self.agent.questions_asked < self.max_questions and not self.agent.finished:
            asked = set(self.agent.asked)
            for slot, index in self._slots.items():
                if index not in asked:
                    mask[slot] = True
        if self.agent.finished:
            mask[:] = False
        return {"action_mask": mask, "object_ids": self.agent.scene.ids, "episode": self.spec_now.index}
