"""The robot's questions (paper, Table I) and pointing, each with its observation model.

A question's observation model is a (K, N) matrix: P(answer k | the target is object n), built from the
scene's concepts and mixed with the user-error rate (a user says the wrong yes/no, or a wrong option,
with probability ``user_error``; to "Is it this one?" while pointing, with ``point_error``;
``seeask bench calibrate`` fits both to logged dialogues). Columns sum to 1. The planner sees only these
matrices; the agent uses the same ones to update its belief from a parsed response, so planning and
updating agree.

Location answers are modelled as coarse: a person asked where an object is judges the table's thirds by
eye and names the neighbouring third with probability ``location_confusion`` per axis (more often for an
object in the middle third, which has two neighbours). Without this the grid cells, known exactly from
the boxes, made "Where is it on the table?" look like a near-perfect 9-way split and the planner opened
with it even where colour tells the candidates apart at a glance; it also "confirmed" 94%-sure objects.

| kind            | text                                   | answers                          |
|-----------------|----------------------------------------|----------------------------------|
| what_color      | What colour is it?                     | the 13 colours                   |
| is_color        | Is it red?                             | yes / no                         |
| where           | Where is it?                           | the 9 grid cells                 |
| is_location     | Is it on the left?                     | yes / no                         |
| where_relative  | Where is it relative to the bowl?      | left / right / front / behind / itself |
| is_relative     | Is it to the left of the bowl?         | yes / no                         |
| do_you_mean     | Do you mean the red mug on the left?   | yes / no                         |
| point           | (points) Is it this one?               | yes / no                         |
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from seeask.action import Action
from seeask.config import AgentConfig
from seeask.perception.concepts import SceneConcepts, region_probabilities
from seeask.pomdp.referring import ReferringExpressionGenerator
from seeask.scene import Scene
from seeask.vocabulary import CELL_REGIONS, COLORS, REGIONS, RELATION_PHRASES, RELATIONS

YES_NO = ("yes", "no")
RESTATEMENT_TOLERANCE = 0.1  # a description this close to the question's own yes/no model adds nothing
RELATIVE_OPTIONS = (*RELATIONS, "itself")


@dataclass(frozen=True, eq=False)
class Question:
    """One askable question (or pointing gesture) with its observation model."""

    kind: str  # a QUESTION_TYPES entry, or "point"
    text: str
    outcomes: tuple[str, ...]
    likelihood: np.ndarray  # (K, N) P(outcome | target)
    cost: float
    color: str | None = None
    region: str | None = None
    relation: str | None = None
    reference: int | None = None  # landmark object index of relational questions
    target: int | None = None  # object asked about by do_you_mean / pointed at

    @property
    def key(self) -> tuple:
        """Identity for "never ask the same question twice"."""
        return (self.kind, self.color, self.region, self.relation, self.reference, self.target)


def _yes_no(p: np.ndarray, error: float) -> np.ndarray:
    yes = (1 - error) * p + error * (1 - p)
    return np.stack([yes, 1 - yes])


def _options(p: np.ndarray, error: float) -> np.ndarray:
    """(K, N) from a (N, K) distribution over options: the right option, or a uniform slip."""
    p = p / p.sum(axis=1, keepdims=True)
    return ((1 - error) * p + error / p.shape[1]).T


def perceived_cells(cells: np.ndarray, confusion: float) -> np.ndarray:
    """(N, 3, 3) the cell a person would name: ``cells`` blurred into neighbouring thirds on each axis."""
    c = confusion
    thirds = np.array([[1 - c, c, 0.0], [c, 1 - 2 * c, c], [0.0, c, 1 - c]])  # P(named third | true third)
    return np.einsum("ri,nij,cj->nrc", thirds, cells, thirds)


def build_questions(
    concepts: SceneConcepts, referring: ReferringExpressionGenerator, config: AgentConfig
) -> list[Question]:
    """Every question the configuration allows in this scene.

    The order breaks ties between equally valuable questions: the plainest to answer comes first.
    """
    eps, cost = config.user_error, config.ask_cost
    enabled = set(config.enabled_questions)
    n = concepts.n
    named_cells = perceived_cells(concepts.cells, config.location_confusion)
    out: list[Question] = []
    if "what_color" in enabled:
        out.append(Question("what_color", "What colour is it?", COLORS, _options(concepts.color, eps), cost))
    if "is_color" in enabled:
        for c, color in enumerate(COLORS):
            out.append(
                Question(
                    "is_color",
                    f"Is it {color}?",
                    YES_NO,
                    _yes_no(concepts.color_yes[:, c], eps),
                    cost,
                    color=color,
                )
            )
    if "where" in enabled:
        cells = named_cells.reshape(n, 9)
        out.append(Question("where", "Where is it on the table?", CELL_REGIONS, _options(cells, eps), cost))
    if "is_location" in enabled:
        regions = region_probabilities(named_cells)
        for r, (name, (phrase, _)) in enumerate(REGIONS.items()):
            out.append(
                Question(
                    "is_location",
                    f"Is it {phrase}?",
                    YES_NO,
                    _yes_no(regions[:, r], eps),
                    cost,
                    region=name,
                )
            )
    if "do_you_mean" in enabled:
        for x in range(n):
            expression = referring.describe(x)
            out.append(
                Question(
                    "do_you_mean",
                    f"Do you mean {expression.text}?",
                    YES_NO,
                    _yes_no(expression.fit, eps),
                    cost,
                    target=x,
                )
            )
    for ref, (ref_name, _) in referring.landmarks.items():
        if "where_relative" in enabled:
            out.append(
                Question(
                    "where_relative",
                    f"Where is it relative to {ref_name}?",
                    RELATIVE_OPTIONS,
                    _options(concepts.relation[:, ref, :], eps),
                    cost,
                    reference=ref,
                )
            )
        if "is_relative" in enabled:
            for d, rel in enumerate(RELATIONS):
                out.append(
                    Question(
                        "is_relative",
                        f"Is it {RELATION_PHRASES[rel]} {ref_name}?",
                        YES_NO,
                        _yes_no(concepts.relation[:, ref, d], eps),
                        cost,
                        relation=rel,
                        reference=ref,
                    )
                )
    if config.pointing and config.interaction:
        for x in range(n):
            out.append(
                Question(
                    "point",
                    "Is it this one?",
                    YES_NO,
                    _yes_no(np.arange(n) == x, config.point_error),
                    config.point_cost,
                    target=x,
                )
            )
    return out


def restates(fit: np.ndarray, question: Question, eps: float) -> bool:
    """True when a description only says the yes or no again ("no, it's not blue" to "Is it blue?").

    Counting it as well would square one observation, and a wrong "no" could then hardly be taken back.
    """
    if question.outcomes != YES_NO:
        return False
    asked = (question.likelihood[0] - eps) / (1 - 2 * eps)  # P(yes | x) before the user-error mix
    return min(np.abs(fit - asked).max(), np.abs(fit - (1 - asked)).max()) < RESTATEMENT_TOLERANCE


def question_action(question: Question, scene: Scene) -> Action:
    """The Action that asks ``question``: its words and structured fields (options, colour, place...)."""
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


def named_by(question: Question) -> int | None:
    """The object a question names to the user: a relational question's landmark, the object asked
    about or pointed at; None for questions about colour or place."""
    return question.reference if question.reference is not None else question.target
