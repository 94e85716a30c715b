"""GraspPlan: what a robot is handed to pick up the chosen object, in the camera's frame and its base's.

A plan is plain data (JSON-ready, ``to_dict`` / ``from_dict``), so a robot stack can execute it however
it moves: the grasp pose (position and quaternion) in the camera's optical frame and, when the
camera-to-base transform is known, in the base frame; the direction the hand approaches along; the
pre-grasp pose (backed off along the approach, where the hand goes first); how far the gripper opens;
a score in [0, 1]; and, when nothing is graspable, the reason instead of poses.

A planner ranks several ways to take an object (by the rim, from the side, tilted to reach further):
the best is the plan's own grasp, and the rest follow as ``alternatives``, best first, for an arm
that cannot reach the first (inverse kinematics is the robot's, not the planner's). ``chosen(k)`` is
the plan of the option an arm carried out.

The hand frame follows the Franka hand's convention (and most parallel grippers'): z points from the
hand towards the object along the approach, the fingers close along y, x = y cross z.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from seeask.robot.transform import Pose


@dataclass(frozen=True)
class GraspPoses:
    """One grasp expressed in one frame."""

    grasp: Pose
    pre_grasp: Pose
    approach: tuple[float, float, float]  # unit vector: the way the hand moves to reach the grasp

    def to_dict(self) -> dict[str, Any]:
        return {
            "grasp": self.grasp.to_dict(),
            "pre_grasp": self.pre_grasp.to_dict(),
            "approach": list(self.approach),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> GraspPoses:
        return cls(_pose(data["grasp"]), _pose(data["pre_grasp"]), tuple(data["approach"]))

    @classmethod
    def of(cls, frame_id: str, position, rotation, pre_grasp_m: float) -> GraspPoses:
        """The grasp at ``position`` with hand axes ``rotation`` (columns x, y, z; z the approach)."""
        rotation = np.asarray(rotation, dtype=float)
        approach = rotation[:, 2]
        pre = np.asarray(position, dtype=float) - approach * pre_grasp_m
        return cls(
            Pose.from_matrix(frame_id, position, rotation),
            Pose.from_matrix(frame_id, pre, rotation),
            tuple(round(float(v), 6) for v in approach),  # type: ignore[arg-type]
        )


@dataclass(frozen=True)
class GraspOption:
    """One way to take the object: the grasp in the camera's frame (and the base's), how wide the hand
    opens for it, its score, and whether the hand keeps clear of everything else depth shows."""

    kind: str  # top | crown | rim | side
    camera: GraspPoses
    base: GraspPoses | None
    gripper_opening_m: float
    score: float
    clear: bool = True

    def __post_init__(self):
        if not self.gripper_opening_m > 0:
            raise ValueError("a grasp plan has a camera-frame grasp and a positive gripper opening")
        if not 0.0 < self.score <= 1.0:
            raise ValueError(f"a grasp plan's score is in (0, 1], got {self.score}")

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "camera": self.camera.to_dict(),
            "base": None if self.base is None else self.base.to_dict(),
            "gripper_opening_m": self.gripper_opening_m,
            "score": float(self.score),
            "clear": self.clear,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> GraspOption:
        return cls(
            data["kind"],
            GraspPoses.from_dict(data["camera"]),
            None if data.get("base") is None else GraspPoses.from_dict(data["base"]),
            data["gripper_opening_m"],
            float(data["score"]),
            bool(data.get("clear", True)),
        )


@dataclass(frozen=True)
class GraspPlan:
    """Grasps for ``target_id``, best first, or the reason there is none (then ``options`` is empty)."""

    target_id: str
    options: tuple[GraspOption, ...]
    reason: str | None
    planner: str  # which planner made it
    detail: str = ""  # one line for a person: what it saw and chose

    def __post_init__(self):
        if self.reason is None and not self.options:
            raise ValueError("a grasp plan has a camera-frame grasp and a positive gripper opening")
        if self.reason is not None and (self.options or not self.reason.strip()):
            raise ValueError("a plan with nothing to grasp has a reason and no poses")

    @property
    def graspable(self) -> bool:
        return self.reason is None

    @property
    def best(self) -> GraspOption | None:
        return self.options[0] if self.options else None

    @property
    def camera(self) -> GraspPoses | None:
        return None if self.best is None else self.best.camera

    @property
    def base(self) -> GraspPoses | None:
        return None if self.best is None else self.best.base

    @property
    def gripper_opening_m(self) -> float | None:
        return None if self.best is None else self.best.gripper_opening_m

    @property
    def score(self) -> float:
        return 0.0 if self.best is None else self.best.score

    def chosen(self, k: int, detail: str | None = None) -> GraspPlan:
        """The plan of option ``k`` alone: what an arm that carried it out executed."""
        return replace(self, options=(self.options[k],), detail=self.detail if detail is None else detail)

    @classmethod
    def refused(cls, target_id: str, reason: str, planner: str, detail: str = "") -> GraspPlan:
        return cls(target_id, (), reason, planner, detail)

    def to_dict(self) -> dict[str, Any]:
        best = self.best
        return {
            "target_id": self.target_id,
            "graspable": self.graspable,
            "kind": None if best is None else best.kind,
            "camera": None if best is None else best.camera.to_dict(),
            "base": None if best is None else None if best.base is None else best.base.to_dict(),
            "gripper_opening_m": self.gripper_opening_m,
            "score": float(self.score),
            "clear": None if best is None else best.clear,
            "reason": self.reason,
            "planner": self.planner,
            "detail": self.detail,
            "alternatives": [option.to_dict() for option in self.options[1:]],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> GraspPlan:
        options = []
        if data.get("camera") is not None:
            options.append(GraspOption.from_dict(data))
        options += [GraspOption.from_dict(o) for o in data.get("alternatives", [])]
        return cls(
            data["target_id"], tuple(options), data.get("reason"), data["planner"], data.get("detail", "")
        )


def _pose(data: dict[str, Any]) -> Pose:
    return Pose(data["frame_id"], tuple(data["position"]), tuple(data["orientation"]))
