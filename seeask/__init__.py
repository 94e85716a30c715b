"""SeeAsk: open-world interactive disambiguation for robotic grasping.

The robot sees the table, grounds the instruction into a belief over objects, and when unsure asks the
question worth most, reads the free-form answer, and asks again or grasps. See docs/design.md.

The names below are loaded on first use (PEP 562): ``import seeask`` loads none of them, so a command's
``--help`` or a script that only needs ``seeask.Scene`` does not wait for spaCy and torch, which
``seeask.Agent`` and ``seeask.ground`` bring in.
"""

from __future__ import annotations

from importlib import import_module
from importlib.util import find_spec
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # what type checkers and editors see; at run time __getattr__ loads each on first use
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

_HOMES = {  # each exported name and the module that defines it
    "Action": "seeask.action",
    "Agent": "seeask.agent",
    "AgentConfig": "seeask.config",
    "Answer": "seeask.language.answer",
    "AnswerError": "seeask.errors",
    "DialogueError": "seeask.errors",
    "Grounder": "seeask.grounding",
    "InstructionError": "seeask.errors",
    "ModelNotFoundError": "seeask.errors",
    "Scene": "seeask.scene",
    "SceneError": "seeask.errors",
    "SceneObject": "seeask.scene",
    "SceneWarning": "seeask.errors",
    "SeeAskError": "seeask.errors",
    "ground": "seeask.grounding",
    "parse_answer": "seeask.language.answer",
}


def perceive(
    image,
    instruction: str | None = None,
    *,
    depth=None,
    camera=None,
    camera_to_base=None,
    depth_scale: float | str | None = None,
    **options,
) -> Scene:
    """The Scene of a photo (``seeask.perception.pipeline.perceive``): OWLv2 + CLIP when their weights are
    there, else the packaged COCO detector and colours from pixels. With ``depth`` (a depth image or
    array registered to the photo) and ``camera`` (a CameraInfo-shaped dict or file,
    ``seeask.robot.camera``), every object also gets its position and size in metres
    (``seeask.robot.rgbd``); ``camera_to_base`` places them in the robot's base frame too. Imported on
    first use, since the vision models' libraries take seconds to load and the language-only API never
    needs them."""
    if depth is None:
        from seeask.perception.pipeline import perceive as perceive_photo

        return perceive_photo(image, instruction, **options)
    from seeask.perception.pipeline import Perceiver
    from seeask.robot.camera import CameraModelError, load_camera
    from seeask.robot.rgbd import RGBDFrame, perceive_rgbd
    from seeask.robot.transform import load_transform

    if camera is None:
        raise CameraModelError("depth needs the camera model (camera=): its K, size and depth scale")
    model = load_camera(camera, depth_scale)
    transform = None if camera_to_base is None else load_transform(camera_to_base)
    frame = RGBDFrame.read(depth, model, transform)
    return perceive_rgbd(Perceiver(**options), image, frame, instruction).scene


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


if not TYPE_CHECKING:  # hidden from type checkers, so that a misspelt ``seeask.Agnet`` is an error there

    def __getattr__(name: str) -> Any:
        """An exported name from its module, or a submodule (``seeask.scene``), loaded on first use."""
        home = _HOMES.get(name)
        if home is not None:
            value = getattr(import_module(home), name)
        elif find_spec(f"{__name__}.{name}") is not None:
            value = import_module(f"{__name__}.{name}")
        else:
            raise AttributeError(f"module 'seeask' has no attribute {name!r}")
        globals()[name] = value  # loaded once: later look-ups find it without coming here
        return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
