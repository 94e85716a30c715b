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
]
