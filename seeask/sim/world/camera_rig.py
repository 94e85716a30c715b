"""The simulated table's RGB-D camera and robot base as a robot stack knows them: a CameraInfo and a tf.

The world's camera (``seeask.sim.world.tabletop.Camera``) is a pinhole of focal ``FOCAL`` pixels with no
distortion; its ``CameraModel`` puts the optical axis between the two middle pixels (OpenCV's convention:
pixel centres at whole numbers). The robot's base stands at ``ROBOT_BASE`` on the table's near edge,
facing the table (+y): its frame is ROS's (x forward over the table, y to the robot's left, z up), so
``camera_to_base`` is what ``tf2_echo base_link camera_color_optical_frame`` would print on the real rig.
Everything the planner needs from the simulator goes through these two, as on a robot.
"""

from __future__ import annotations

import numpy as np

from seeask.robot.camera import CameraModel
from seeask.robot.transform import RigidTransform
from seeask.sim.world.tabletop import CAMERA_POSITION, FOCAL, IMAGE_H, IMAGE_W, Camera

ROBOT_BASE = np.array([0.0, 0.08, 0.0])  # on the table's near edge, under the camera, facing +y
WORLD_TO_BASE = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # base x = world y
OPTICAL_FRAME = "camera_color_optical_frame"
BASE_FRAME = "base_link"


def camera_model(depth_scale: float | None = None) -> CameraModel:
    """The world camera's model, as its CameraInfo would give it."""
    return CameraModel(
        IMAGE_W,
        IMAGE_H,
        FOCAL,
        FOCAL,
        IMAGE_W / 2 - 0.5,
        IMAGE_H / 2 - 0.5,
        depth_scale=depth_scale,
        frame_id=OPTICAL_FRAME,
    )


def camera_to_base() -> RigidTransform:
    """The camera's optical frame in the robot's base frame."""
    camera_to_world = Camera().rotation.T  # columns: the optical axes in the world
    rotation = WORLD_TO_BASE @ camera_to_world
    return RigidTransform(rotation, WORLD_TO_BASE @ (CAMERA_POSITION - ROBOT_BASE), BASE_FRAME)


def base_to_world(points) -> np.ndarray:
    """(..., 3) base-frame points in the world frame (x right, y away from the robot, z up)."""
    return np.asarray(points, dtype=float) @ WORLD_TO_BASE + ROBOT_BASE


def world_to_base(points) -> np.ndarray:
    return (np.asarray(points, dtype=float) - ROBOT_BASE) @ WORLD_TO_BASE.T
