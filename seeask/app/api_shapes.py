"""The HTTP API's request and response bodies, as /openapi.json shows them, and a session in those shapes.

Objects come both as SeeAsk boxes and as ROS 2 ``vision_msgs/Detection2D`` (centre and size in pixels).
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from seeask.action import Action
from seeask.app.sessions import Session, Step
from seeask.scene import Scene

MAX_TEXT = 2048


class CreateSession(BaseModel):
    model_config = ConfigDict(extra="forbid")

    example: str | None = Field(None, max_length=64, description="name of a bundled example scene")
    scene: dict[str, Any] | None = Field(None, description="a scene JSON (see docs/scene-format.md)")
    seed: int | None = Field(
        None, ge=0, le=2**31 - 1, description="generate a simulated world with this seed"
    )
    max_wrong_grasp: float | None = Field(
        None,
        gt=0.0,
        lt=1.0,
        description="at most this share of dialogues ends in a wrong grasp (0.05: 5 in 100); the robot asks "
        "until it may grasp (seeask chat --risk); a rate the calibration dialogues cannot certify is refused "
        "(400)",
    )


class TextIn(BaseModel):
    model_config = ConfigDict(extra="forbid")

    text: str = Field(..., max_length=MAX_TEXT, description="what the user said")


class ActionOut(BaseModel):
    kind: Literal["ask", "point", "grasp"]
    text: str
    question: str | None
    target: str | None
    args: dict[str, Any]


class Point2D(BaseModel):
    x: float
    y: float


class Pose2D(BaseModel):
    position: Point2D
    theta: float = 0.0


class BoundingBox2D(BaseModel):
    center: Pose2D
    size_x: float
    size_y: float


class Hypothesis(BaseModel):
    class_id: str
    score: float


class ObjectHypothesis(BaseModel):
    hypothesis: Hypothesis


class Detection2D(BaseModel):
    """ROS 2 vision_msgs/Detection2D, as JSON."""

    id: str
    bbox: BoundingBox2D
    results: list[ObjectHypothesis]


class ObjectOut(BaseModel):
    id: str
    label: str
    box: list[float]
    color: str | None


class SessionOut(BaseModel):
    session_id: str
    source: str
    warnings: list[str] = Field(
        default_factory=list,
        description="what in the request was kept but not used (a misspelt key), or how a photo was scaled",
    )
    image: dict[str, Any] | None
    objects: list[ObjectOut]
    detections: list[Detection2D]
    belief: dict[str, float]
    action: ActionOut | None
    history: list[dict[str, str]]
    words: dict[str, list[str]] = Field(
        default_factory=dict, description="words taught so far: {word: ids of the objects it names}"
    )


class StepOut(BaseModel):
    action: ActionOut
    belief: dict[str, float]
    finished: bool
    words: dict[str, list[str]] = Field(
        default_factory=dict, description="words taught so far: {word: ids of the objects it names}"
    )


class TranscriptOut(BaseModel):
    session_id: str
    source: str
    scene: dict[str, Any]
    config: dict[str, Any]
    words: dict[str, list[str]]  # words taught before the session began (kept from earlier sessions)
    turns: list[dict[str, Any]]
    dialogues: list[dict[str, Any]]  # the turns split per instruction, in the JSONL schema
    executions: list[dict[str, Any]]  # each grasp executed or reported, with the turn count it followed


class ExamplesOut(BaseModel):
    examples: list[str]


class KeptWordOut(BaseModel):
    word: str
    label: str  # what the detector called the object the word was taught for
    color: str | None  # and the colour read of it
    learned: float  # when it was first kept (Unix time)


class WordsOut(BaseModel):
    words: list[KeptWordOut]


class ForgotOut(BaseModel):
    word: str
    forgot: int  # how many kept entries were dropped


def action_out(action: Action) -> ActionOut:
    return ActionOut(**action.to_dict())


def step_out(step: Step) -> StepOut:
    words = step.words or {}
    return StepOut(action=action_out(step.action), belief=step.belief, finished=step.finished, words=words)


def objects_out(scene: Scene) -> list[ObjectOut]:
    out = []
    for obj in scene.objects:
        color = obj.attributes.get("color")
        out.append(
            ObjectOut(
                id=obj.id,
                label=obj.name,
                box=list(obj.box),
                color=max(color, key=color.get) if isinstance(color, dict) else None,
            )
        )
    return out


def session_out(session: Session) -> SessionOut:
    scene = session.agent.scene
    objects, detections = objects_out(scene), []
    for obj in scene.objects:
        x0, y0, x1, y1 = obj.box
        detections.append(
            Detection2D(
                id=obj.id,
                bbox=BoundingBox2D(
                    center=Pose2D(position=Point2D(x=(x0 + x1) / 2, y=(y0 + y1) / 2)),
                    size_x=x1 - x0,
                    size_y=y1 - y0,
                ),
                results=[
                    ObjectHypothesis(hypothesis=Hypothesis(class_id=k, score=v))
                    for k, v in obj.label_distribution.items()
                ],
            )
        )
    image = None
    if scene.image is not None:
        image = {
            "width": scene.image.width,
            "height": scene.image.height,
            "url": f"/api/sessions/{session.id}/image" if session.has_image else None,
        }
    return SessionOut(
        session_id=session.id,
        source=session.source,
        image=image,
        objects=objects,
        detections=detections,
        belief=session.agent.belief,
        action=action_out(session.last_action) if session.last_action else None,
        history=[{"speaker": t.speaker, "text": t.text} for t in session.agent.history],
        words=session.agent.words,
    )
