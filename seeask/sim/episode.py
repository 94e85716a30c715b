"""One episode: a world, a user with a target and an instruction, a method; run to the grasp.

The harness (not the user) may read the agent's belief, to measure the information each answer gave.
Everything a method sees comes from simulated perception; everything the user says comes from ground
truth and the robot's words.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from functools import lru_cache

import numpy as np

from seeask.agent import Agent
from seeask.errors import AnswerError, InstructionError
from seeask.scene import Scene
from seeask.sim.methods import Method
from seeask.sim.perception import perceive
from seeask.sim.users import PROFILES, SimulatedUser
from seeask.sim.world import World, generate_world

PROFILE_BY_NAME = {p.name: p for p in PROFILES}
RETRIES = 2  # a user rephrases an answer the robot could not use this many times, then says "not sure"


@dataclass(frozen=True)
class EpisodeSpec:
    index: int
    world_seed: int
    profile: str
    target: str
    kind: str  # "self" | "relational"
    seed: int


@dataclass
class EpisodeResult:
    method: str
    index: int
    world_seed: int
    profile: str
    kind: str
    target: str
    instruction: str
    grasped: str | None
    success: bool
    questions: int
    reward: float
    info_gain_bits: list[float] = field(default_factory=list)
    decision_ms: list[float] = field(default_factory=list)
    unusable_answers: int = 0
    failure: str | None = None
    transcript: list[tuple[str, str]] = field(default_factory=list)

    def row(self) -> dict:
        """A flat CSV row."""
        d = asdict(self)
        d["info_gain_bits"] = float(np.mean(self.info_gain_bits)) if self.info_gain_bits else float("nan")
        d["decision_ms"] = float(np.median(self.decision_ms)) if self.decision_ms else float("nan")
        d["transcript"] = " | ".join(f"{who}: {text}" for who, text in self.transcript)
        return d


def paper_episodes(n_episodes: int = 200, seed: int = 0, n_users: int = len(PROFILES)) -> list[EpisodeSpec]:
    """Scenes x users x {self-referential, relational}, in that order, cut to ``n_episodes``."""
    specs: list[EpisodeSpec] = []
    scene = 0
    while len(specs) < n_episodes:
        world = world_for_seed(seed * 1000 + scene)
        rng = np.random.default_rng([seed, scene])
        for u in range(n_users):
            target = str(rng.choice(world.ambiguous_ids))
            for kind in ("self", "relational"):
                specs.append(
                    EpisodeSpec(len(specs), world.seed, PROFILES[u % len(PROFILES)].name, target, kind, seed)
                )
        scene += 1
    return specs[:n_episodes]


@lru_cache(maxsize=64)
def world_for_seed(seed: int) -> World:
    """The world of a seed, generated once per process."""
    return generate_world(seed)


@lru_cache(maxsize=128)
def _perceived(world_seed: int, noise: str, closed: bool, seed: int) -> Scene:
    return perceive(world_for_seed(world_seed), noise, seed=seed, closed_vocabulary=closed)


def perceived_scene(spec: EpisodeSpec, noise: str, closed_vocabulary: bool) -> Scene:
    """What the robot sees in this episode: each episode looks afresh (its own detection noise), and every
    method with the same vocabulary sees exactly the same."""
    return _perceived(spec.world_seed, noise, closed_vocabulary, spec.seed * 100_003 + spec.index)


def _entropy_bits(p: np.ndarray) -> float:
    p = p[p > 0]
    return float(-(p * np.log2(p)).sum())


def run_episode(
    spec: EpisodeSpec,
    method: Method,
    noise: str = "paper",
    user_error: float | None = None,
    max_questions: int = 5,
) -> EpisodeResult:
    world = world_for_seed(spec.world_seed)
    profile = PROFILE_BY_NAME[spec.profile]
    instruction = SimulatedUser(world, spec.target, profile, seed=spec.seed).instruction(spec.kind)
    user = SimulatedUser(world, spec.target, profile, seed=spec.seed + 1, error_rate=user_error)
    scene = perceived_scene(spec, noise, method.closed_vocabulary)
    config = method.config.model_copy(update={"max_questions": max_questions})
    agent = Agent(scene, config)
    result = EpisodeResult(
        method.name,
        spec.index,
        spec.world_seed,
        spec.profile,
        spec.kind,
        spec.target,
        instruction,
        None,
        False,
        0,
        0.0,
        transcript=[("user", instruction)],
    )
    start = time.perf_counter()
    try:
        action = agent.instruct(instruction)
    except InstructionError as exc:  # e.g. a closed-set detector reported nothing of the kind named
        result.failure = f"instruction not grounded: {exc}"
        result.reward = -10.0
        return result
    result.decision_ms.append((time.perf_counter() - start) * 1000)
    while action.kind != "grasp":
        result.transcript.append(("robot", action.text))
        before = agent.belief_vector
        asked = action
        reply = user.reply(asked)
        for attempt in range(RETRIES + 1):
            start = time.perf_counter()
            try:
                action = agent.answer(reply)
                break
            except AnswerError:  # the robot says it did not understand; the user says it again
                result.unusable_answers += 1
                result.transcript.append(("user", reply))
                reply = user.reply(asked) if attempt + 1 < RETRIES else "I'm not sure"
        result.decision_ms.append((time.perf_counter() - start) * 1000)
        result.transcript.append(("user", reply))
        result.info_gain_bits.append(_entropy_bits(before) - _entropy_bits(agent.belief_vector))
    result.transcript.append(("robot", action.text))
    result.grasped = action.target
    result.success = action.target == spec.target
    result.questions = agent.questions_asked
    result.reward = (10.0 if result.success else -10.0) - result.questions
    return result
