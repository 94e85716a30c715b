"""AgentConfig: every knob of the agent in one validated place, so baselines are configurations.

The defaults are SeeAsk as in the paper: all seven question types of Table I and pointing, rewards
+10 / -10 / -1, a depth-3 search, at most five questions. Ablations and baselines switch parts off
(``interaction=False`` grounds and grasps, ``pointing=False``, ``relations=False``...).
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

QUESTION_TYPES: tuple[str, ...] = (
    "what_color",
    "is_color",
    "where",
    "is_location",
    "where_relative",
    "is_relative",
    "do_you_mean",
)
RELATIONAL_QUESTIONS = frozenset({"where_relative", "is_relative"})


class AgentConfig(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    # greedy: "Do you mean <the most likely>?" until a yes; conformal: KnowNo's rule (seeask.pomdp.conformal)
    policy: Literal["pomdp", "greedy", "conformal"] = "pomdp"
    greedy_confidence: float = Field(1.0, gt=0.0, le=1.0)  # greedy grasps unasked once this sure
    # conformal: objects at least this likely (1 - q̂) form the prediction set; it asks while it holds two
    conformal_threshold: float = Field(0.05, gt=0.0, le=1.0)
    grounding_location: bool = True  # False: grounding ignores the location part (ReCLIP)
    question_types: tuple[str, ...] = QUESTION_TYPES
    pointing: bool = True  # may point at an object and ask "this one?"
    relations: bool = True  # relational questions and relational referring expressions
    interaction: bool = True  # False: ground the instruction and grasp without asking
    max_questions: int = Field(5, ge=0)
    # the robot calls a grasp sure at this belief; below it (budget spent, or no asking) it says it is unsure
    sure_belief: float = Field(0.9, gt=0.0, le=1.0)
    # at most this share of dialogues ends in a wrong grasp (seeask.pomdp.risk): stop_belief is calibrated
    # for it; None: the planner alone decides when to grasp
    max_wrong_grasp: float | None = Field(None, gt=0.0, lt=1.0)
    # the robot grasps its most likely object as soon as that reaches this belief, and never below it but on
    # the user's yes to trying anyway; the planner picks the questions until then (the rule `seeask bench
    # risk` replays, set directly; max_wrong_grasp sets it from the calibration)
    stop_belief: float | None = Field(None, gt=0.0, le=1.0)
    depth: int = Field(3, ge=1, le=5)
    reward_correct: float = 10.0
    reward_wrong: float = -10.0
    ask_cost: float = Field(1.0, ge=0.0)  # the paper's -1 per question
    point_cost: float = Field(1.2, ge=0.0)  # pointing moves the arm: a spoken question wins a tie
    user_error: float = Field(0.05, ge=0.0, lt=0.5)  # the planner's model of a wrong yes/no or option
    # ... of a wrong yes/no to "Is it this one?" while pointing; docs/calibration.md fits both to dialogues
    point_error: float = Field(0.05, ge=0.0, lt=0.5)
    # P(a person asked where an object is names the neighbouring third of the table), per axis: people
    # judge thirds coarsely, so a location answer carries less information than the 3x3 grid suggests
    location_confusion: float = Field(0.1, ge=0.0, le=1.0 / 3.0)
    # objects at least this likely are candidates for the target: no relational question uses one as its
    # landmark ("where is it relative to the kettle?" is odd while the kettle may be meant), and a place
    # the user said leaves doubt when it fits a candidate only partly (see seeask.pomdp.natural)
    candidate_belief: float = Field(0.05, gt=0.0, le=1.0)
    viewpoint: Literal["robot", "user"] = "robot"
    beam: tuple[int, int] | None = (8, 4)  # actions expanded at the first two levels; None: exact search
    min_outcome_probability: float = Field(1e-3, ge=0.0, lt=1.0)  # answers rarer than this are not searched

    @field_validator("question_types")
    @classmethod
    def _known_types(cls, types: tuple[str, ...]) -> tuple[str, ...]:
        unknown = [t for t in types if t not in QUESTION_TYPES]
        if unknown:
            raise ValueError(f"unknown question types {unknown}; choose from {list(QUESTION_TYPES)}")
        return types

    @model_validator(mode="after")
    def _risk_needs_the_planner(self) -> AgentConfig:
        for name in ("max_wrong_grasp", "stop_belief"):
            if getattr(self, name) is not None and self.policy != "pomdp":
                raise ValueError(
                    f"{name} needs policy 'pomdp' (the planner picks the questions), not {self.policy!r}"
                )
        if self.max_wrong_grasp is not None and self.stop_belief is not None:
            raise ValueError("set max_wrong_grasp or stop_belief, not both: the rate sets the belief")
        return self

    @property
    def enabled_questions(self) -> tuple[str, ...]:
        if not self.interaction:
            return ()
        return tuple(t for t in self.question_types if self.relations or t not in RELATIONAL_QUESTIONS)
