"""Where a gripper stands to point at an object, so an arm can make the gesture the dialogue asks for.

The hand stands ``STANDOFF_M`` from the object's middle, low (``ELEVATION_DEG`` above it) and off to its
side as seen from the robot, towards the middle of the table: an arm reaching there keeps its links to
one side of the camera's line of sight to the object and below it, so it does not hide what it points
at (the camera of a tabletop robot looks down past the arm's base). Where that side is farther than
``REACH_M`` from the robot, the hand comes round towards the robot in 30-degree steps (at most 60)
until it is near enough. Its z axis (the direction a gripper points, as in a GraspPlan's hand frame) runs
through the object's middle. The robot is the table frame's origin (its base, with a camera-to-base
transform). The poses come in the camera's optical frame and, with the transform, in the base frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from seeask.errors import SceneError
from seeask.robot.rgbd import table_frame_of
from seeask.robot.transform import Pose, RigidTransform, load_transform
from seeask.scene import Scene

STANDOFF_M = 0.22
ELEVATION_DEG = 20.0
REACH_M = 0.66  # how far from the robot, along the table, the hand may stand to point (a Panda's 0.85 m
# reach with the hand level and turned sideways)
TOWARDS_ROBOT_DEG = (0.0, 30.0, 60.0)


@dataclass(frozen=True)
class PointingPose:
    target_id: str
    camera: Pose
    base: Pose | None


def point_pose(scene: Scene, target_id: str) -> PointingPose:
    """The pointing pose for ``target_id`` of a scene placed by ``seeask.robot.rgbd.locate_objects``."""
    obj = scene.objects[scene.index(target_id)]
    if obj.position is None or obj.model_extra.get("extent") is None:
        raise SceneError(f"{target_id} has no measured position to point at (its depth is unknown)")
    table = table_frame_of(scene)
    height = float(obj.model_extra["extent"][2])
    middle = np.array(obj.position, dtype=float) + np.array([0.0, 0.0, height / 2])
    away = middle[:2] / max(float(np.linalg.norm(middle[:2])), 1e-9)  # from the robot to the object
    lateral = np.array([-away[1], away[0]])
    if lateral[0] * middle[0] > 0:
        lateral = -lateral  # the side towards the middle of the table
    elevation = np.radians(ELEVATION_DEG)
    for turn in np.radians(TOWARDS_ROBOT_DEG):
        side = lateral * np.cos(turn) - away * np.sin(turn)
        offset = np.array([*(side * np.cos(elevation)), np.sin(elevation)]) * STANDOFF_M
        if np.linalg.norm(middle[:2] + offset[:2]) <= REACH_M:
            break
    hand = middle + offset
    pointing = -offset / STANDOFF_M
    across = np.cross(pointing, [0.0, 0.0, 1.0])
    across /= np.linalg.norm(across)
    rotation_table = np.stack([np.cross(across, pointing), across, pointing], axis=1)
    position = table.to_camera(hand)
    rotation = table.rotation @ rotation_table
    data = scene.to_dict()
    camera = Pose.from_matrix(data["camera"]["header"]["frame_id"], position, rotation)
    transform = data.get("camera_to_base")
    base = None
    if transform is not None:
        to_base: RigidTransform = load_transform(transform)
        base = to_base.pose(position, rotation)
    return PointingPose(target_id, camera, base)
