"""SeeAsk: open-world interactive disambiguation for robotic grasping.

The robot sees the table, grounds the instruction into a belief over objects, and when unsure asks the
question worth most, reads the free-form answer, and asks again or grasps. See docs/design.md.
"""

from seeask.action import Action
from seeask.agent import Agent
from seeask.config import AgentConfig
from seeask.errors import (
    AnswerError,
    DialogueError,
    InstructionError,
    ModelNotFoundError,
    SceneError,
    SceneWarning,
    SeeAskError,
)
from seeask.grounding import Grounder, ground
from seeask.language.answer import Answer, parse_answer
from seeask.scene import Scene, SceneObject

__version__ = "0.1.0"


def perceive(image, instruction: str | None = None, **options) -> Scene:
    """The Scene of a photo (``seeask.perception.pipeline.perceive``): OWLv2 + CLIP when their weights are
    there, else the packaged COCO detector and colours from pixels. Imported on first use, since the
    vision models' libraries take seconds to load and the language-only API never needs them."""
    from seeask.perception.pipeline import perceive as perceive_photo

    return perceive_photo(image, instruction, **options)


__all__ = [
    "Action",
    "Agent",
    "AgentConfig",
    "Answer",
    "AnswerError",
    "DialogueError",
    "Grounder",
    "InstructionError",
    "ModelNotFoundError",
    "Scene",
    "SceneError",
    "SceneObject",
    "SceneWarning",
    "SeeAskError",
    "ground",
    "parse_answer",
    "perceive",
]
