"""A pointing gesture on the simulated table: can the Panda hold the pose, and does it hide the object?

``show_pointing(world, pose)`` takes a hand pose in the robot's base frame (``seeask.robot.pointing``:
``~/point_pose``), solves the Panda's IK for it (``seeask.sim.arm.kinematics``), puts the arm there on a
table of the world's objects, and looks through the robot's camera: which pixels of each object it still
sees with the arm in the way. The hand's position and pointing direction are read back from the arm's
forward kinematics, so a check measures the gesture the arm makes, not the one asked for.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from seeask.robot.transform import Pose, matrix_to_quaternion
from seeask.sim.arm.kinematics import Kinematics, load_panda
from seeask.sim.world.camera_rig import WORLD_TO_BASE, base_to_world
from seeask.sim.world.render import _pybullet, add_objects, camera_image, table_body
from seeask.sim.world.tabletop import World


@dataclass(frozen=True)
class PointingView:
    reached: bool
    hand: np.ndarray | None  # the hand's position (world frame) as the arm holds it
    aim: np.ndarray | None  # the hand's z axis: the way it points
    visible: dict[str, int]  # object id -> pixels the camera sees of it with the arm posed


def show_pointing(world: World, pose: Pose) -> PointingView:
    pb = _pybullet()
    position = base_to_world(pose.position)
    rotation = WORLD_TO_BASE.T @ pose.rotation  # base -> world
    twin = Kinematics(pb)
    try:
        joints = twin.reach(position, list(matrix_to_quaternion(rotation)))
        hand, aim = (None, None)
        if joints is not None:
            twin.set(joints)
            hand, frame = twin.hand()
            aim = frame[:, 2]
    finally:
        twin.close()
    client = pb.connect(pb.DIRECT)
    try:
        table_body(pb, client)
        bodies = add_objects(pb, client, world)
        if joints is not None:
            robot = load_panda(pb, client)
            for j, v in enumerate(joints):
                pb.resetJointState(robot, j, float(v), physicsClientId=client)
        _, _, seg = camera_image(pb, client)
    finally:
        pb.disconnect(client)
    visible = {oid: int((seg == body).sum()) for body, oid in bodies.items()}
    return PointingView(joints is not None, hand, aim, visible)
