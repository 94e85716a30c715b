"""One episode: a world, a user with a target and an instruction, a method; run to the grasp.

The harness (not the user) may read the agent's belief, to measure what each answer was worth: the drop
in the entropy of the agent's own belief, and the drop in its cross-entropy on the true target
(-log2 b(target) before minus after), which counts an overconfident wrong update as negative.
Everything a method sees comes from simulated perception; everything the user says comes from ground
truth and the robot's words, passed to the user exactly as the robot said them.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from functools import lru_cache

import numpy as np

from seeask.action import Action
from seeask.agent import Agent
from seeask.dialogue_log import Dialogue, dialogues
from seeask.errors import AnswerError, InstructionError, SceneError
from seeask.scene import Scene
from seeask.sim.bench.methods import Method
from seeask.sim.bench.simulated_perception import Perceived, perceive
from seeask.sim.users.simulated_user import SimulatedUser
from seeask.sim.users.user_pointing import PUBLISHED_ERROR_DEG, Gesture
from seeask.sim.users.user_profiles import PROFILES
from seeask.sim.world.tabletop import World, generate_world

PROFILE_BY_NAME = {p.name: p for p in PROFILES}
RETRIES = 2  # a user rephrases an answer the robot could not use this many times, then says "not sure"


@dataclass(frozen=True)
class EpisodeSpec:
    index: int
    world_seed: int
    profile: str
    target: str
    kind: str  # an instruction kind the users know: "self", "relational", ...
    seed: int
    world_style: str = "easy"


@dataclass
class EpisodeResult:
    method: str
    seed: int
    index: int
    world_seed: int
    profile: str
    kind: str
    target: str
    instruction: str
    fitting_objects: int  # true objects of the target's category: how many the bare name fits
    grasped: str | None = None  # the world object grasped (None: a spurious detection, or nothing)
    grasped_detection: str | None = None  # the detection the robot chose
    success: bool = False
    grasp_belief: float | None = None  # the agent's belief in the detection it grasped, as it grasped
    questions: int = 0
    reward: float = 0.0
    first_entropy_bits: float = float("nan")  # entropy of the belief after the instruction alone
    first_target_belief: float = 0.0  # the belief on the target then (0: missed, or not grounded)
    entropy_drop_bits: list[float] = field(default_factory=list)  # per answer, of the agent's belief
    truth_gain_bits: list[float] = field(default_factory=list)  # per answer, on the true target
    question_types: list[str] = field(default_factory=list)  # each question asked (or "point"), in order
    decision_ms: list[float] = field(default_factory=list)
    unusable_answers: int = 0
    failure: str | None = None
    transcript: list[tuple[str, str]] = field(default_factory=list)
    dialogue: str | None = None  # the dialogue as a seeask.dialogue/1 JSON line, when logged
    # after the instruction and each answer: the top belief, whether that object is the target, questions
    # so far (the stop rule's calibration, seeask.pomdp.risk)
    trajectory: list[tuple[float, bool, int]] = field(default_factory=list)

    def row(self) -> dict:
        """A flat CSV row (per-answer lists become their episode mean)."""
        d = asdict(self)
        del d["dialogue"], d["trajectory"]
        for key in ("entropy_drop_bits", "truth_gain_bits"):
            d[key] = _mean(getattr(self, key))
        d["decision_ms"] = float(np.median(self.decision_ms)) if self.decision_ms else float("nan")
        d["question_types"] = " ".join(self.question_types)
        d["transcript"] = " | ".join(f"{who}: {text}" for who, text in self.transcript)
        return d


def _mean(values: list[float]) -> float:
    finite = [v for v in values if np.isfinite(v)]
    return float(np.mean(finite)) if finite else float("nan")


@lru_cache(maxsize=256)
def world_for_seed(seed: int, style: str = "easy") -> World:
    """The world of a seed and style, generated once per process."""
    return generate_world(seed, style=style)


def world_of(spec: EpisodeSpec) -> World:
    return world_for_seed(spec.world_seed, spec.world_style)


@lru_cache(maxsize=128)
def _perceived(world_seed: int, style: str, noise: str, closed: bool, seed: int) -> Perceived:
    return perceive(world_for_seed(world_seed, style), noise, seed=seed, closed_vocabulary=closed)


def perception_of(spec: EpisodeSpec, noise: str, closed_vocabulary: bool) -> Perceived:
    """What the robot sees in this episode, and which detection is which object (for the harness): each
    episode looks afresh (its own detection noise and ids), and every method sees exactly the same draw
    (closed vocabularies name fewer of the objects)."""
    return _perceived(
        spec.world_seed, spec.world_style, noise, closed_vocabulary, spec.seed * 100_003 + spec.index
    )


def perceived_scene(spec: EpisodeSpec, noise: str, closed_vocabulary: bool) -> Scene:
    """The Scene of ``perception_of``: all that the robot is given."""
    return perception_of(spec, noise, closed_vocabulary).scene


def gesture_of(action: Action, scene: Scene) -> Gesture | None:
    """What the user sees when the robot points: the gripper pointing from its pointing origin toward the
    pointed detection's 3D position (the user reads the direction against the real table; a false
    detection on the bare table points at nothing there). None for a spoken question."""
    if action.kind != "point" or action.target not in scene.ids:
        return None
    position = scene.objects[scene.ids.index(action.target)].position
    if position is None:
        raise SceneError(f"{action.target} has no 3D position for the robot to point at")
    x, y, z = (float(v) for v in position)
    return Gesture((x, y, max(z, 0.0)))  # a height measured under the tabletop is pointed at on it


def entropy_bits(p: np.ndarray) -> float:
    p = p[p > 0]
    return float(-(p * np.log2(p)).sum())


def truth_gain_bits(before: np.ndarray, after: np.ndarray, target: int | None) -> float:
    """Drop in cross-entropy on the true target, -log2 b(t) before minus after; NaN when perception
    missed the target (no belief can hold it)."""
    if target is None:
        return float("nan")
    return float(np.log2(after[target]) - np.log2(before[target]))


def _step(agent: Agent, seen: Perceived, target: str, asked: int) -> tuple[float, bool, int]:
    """The top belief now, whether its object is the target (the harness's truth), and ``asked``: the
    questions asked before the robot's next decision (a grasp now would have asked no more)."""
    belief = agent.belief_vector
    top = int(np.argmax(belief))
    return float(belief[top]), seen.truth[agent.scene.ids[top]] == target, asked


def run_episode(
    spec: EpisodeSpec,
    method: Method,
    noise: str = "paper",
    user_error: float | None = None,
    max_questions: int = 5,
    log: bool = False,
    gesture_error: float = PUBLISHED_ERROR_DEG,
) -> EpisodeResult:
    """One method on one episode; with ``log`` the result carries the dialogue as a JSONL line.
    ``gesture_error`` is the user's error in reading the robot's pointing, in degrees (0: exact)."""
    world = world_of(spec)
    profile = PROFILE_BY_NAME[spec.profile]
    instruction = SimulatedUser(world, spec.target, profile, seed=spec.seed).instruction(spec.kind)
    user = SimulatedUser(
        world, spec.target, profile, seed=spec.seed + 1, error_rate=user_error, gesture_error=gesture_error
    )
    seen = perception_of(spec, noise, method.closed_vocabulary)
    scene = seen.scene
    target = seen.index_of(spec.target)
    config = method.agent_config(max_questions)
    dialogue = Dialogue(scene, config)
    agent = dialogue.agent
    category = world.objects[world.index(spec.target)].category.name
    result = EpisodeResult(
        method.name,
        spec.seed,
        spec.index,
        spec.world_seed,
        spec.profile,
        spec.kind,
        spec.target,
        instruction,
        sum(o.category.name == category for o in world.objects),
        transcript=[("user", instruction)],
    )
    start = time.perf_counter()
    try:
        action = dialogue.say("instruct", instruction)
    except InstructionError as exc:  # e.g. a closed-set detector reported nothing of the kind named
        result.failure = f"instruction not grounded: {exc}"
        result.reward = -10.0
        return result
    result.decision_ms.append((time.perf_counter() - start) * 1000)
    result.first_entropy_bits = entropy_bits(agent.belief_vector)
    if target is not None:
        result.first_target_belief = float(agent.belief_vector[target])
    result.trajectory.append(_step(agent, seen, spec.target, 0))
    while action.kind != "grasp" and action.question != "try_anyway":
        result.transcript.append(("robot", action.text))
        before, answered = agent.belief_vector, agent.questions_asked
        asked = action
        gesture = gesture_of(asked, scene)
        reply = user.reply(asked, gesture)  # the robot's whole utterance, notices included, as heard
        for attempt in range(RETRIES + 1):
            start = time.perf_counter()
            try:
                action = dialogue.say("answer", reply)
                break
            except AnswerError:  # the robot says it did not understand; the user says it again
                result.unusable_answers += 1
                result.transcript.append(("user", reply))
                reply = user.reply(asked, gesture) if attempt + 1 < RETRIES else "I'm not sure"
        result.decision_ms.append((time.perf_counter() - start) * 1000)
        result.transcript.append(("user", reply))
        after = agent.belief_vector
        result.entropy_drop_bits.append(entropy_bits(before) - entropy_bits(after))
        result.truth_gain_bits.append(truth_gain_bits(before, after, target))
        result.trajectory.append(_step(agent, seen, spec.target, answered))
    result.transcript.append(("robot", action.text))
    result.questions = agent.questions_asked
    result.question_types = [agent.questions[i].kind for i in agent.asked]  # a repeated question counts once
    if action.kind == "grasp":
        result.grasped = seen.truth[action.target]
        result.grasped_detection = action.target
        result.success = result.grasped == spec.target
        result.grasp_belief = float(action.args["confidence"])
        result.reward = (10.0 if result.success else -10.0) - result.questions
    else:  # "shall I try it anyway?": the stop rule allowed no grasp, and the episode ends unanswered
        result.failure = "no grasp the stop rule allows: offered to try anyway"
        result.reward = -float(result.questions)
    if log:
        source = f"bench {method.name} seed {spec.seed} episode {spec.index} ({spec.profile}, {spec.kind})"
        record = dialogues(
            f"{method.name}/{spec.seed}/{spec.index}",
            source,
            scene.to_dict(),
            config.model_dump(mode="json"),
            dialogue.turns,
            target=seen.detection_of(spec.target),
        )[0]
        result.dialogue = record.to_json()
    return result
