"""The Panda's inverse kinematics on a kinematic twin: joint poses for a hand pose, never moving the real arm.

``Kinematics`` holds a second pybullet client with the same Panda at the same base, so solving IK
(which teleports joints) never disturbs the physics table. ``solve`` restarts pybullet's damped least
squares from its own answer (it creeps) and accepts a pose whose hand is within ``REACH_TOLERANCE_M``;
``reach`` tries the arm turned to face the target first, then ``IK_SEEDS`` fixed poses spread over the
joint ranges.
"""

from __future__ import annotations

import numpy as np

from seeask.robot.transform import quaternion_to_matrix
from seeask.sim.world.camera_rig import ROBOT_BASE

URDF = "franka_panda/panda.urdf"
HOME = (0.0, -0.6, 0.0, -2.4, 0.0, 1.8, 0.785)
ARM, FINGERS, TCP = tuple(range(7)), (9, 10), 11
REACH_TOLERANCE_M = 0.01
IK_ROUNDS = 6
IK_SEEDS = 8


def load_panda(pb, client: int, **options) -> int:
    """The Panda on its base at the table's near edge, facing the table (+y), at home."""
    import pybullet_data

    pb.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
    orientation = pb.getQuaternionFromEuler([0, 0, np.pi / 2])
    robot = pb.loadURDF(
        URDF, list(ROBOT_BASE), orientation, useFixedBase=True, physicsClientId=client, **options
    )
    for j, q in zip(ARM, HOME, strict=True):
        pb.resetJointState(robot, j, q, physicsClientId=client)
    return robot


class Kinematics:
    def __init__(self, pb):
        self.pb = pb
        self.client = pb.connect(pb.DIRECT)
        self.robot = load_panda(pb, self.client)
        self.limits = [pb.getJointInfo(self.robot, j, physicsClientId=self.client)[8:10] for j in ARM]
        rng = np.random.default_rng(0)  # the same spread of starting poses every time
        self.seeds = [[float(rng.uniform(lo, hi)) for lo, hi in self.limits] for _ in range(IK_SEEDS)]

    def solve(self, position, orientation, seed) -> np.ndarray | None:
        """Joint angles putting the hand at ``position`` (world) with ``orientation`` (x, y, z, w), from
        ``seed``; None where the hand ends more than REACH_TOLERANCE_M away."""
        pb, client, r = self.pb, self.client, self.robot
        q = list(seed)
        for _ in range(IK_ROUNDS):
            self.set(q)
            sol = pb.calculateInverseKinematics(
                r,
                TCP,
                list(position),
                list(orientation),
                lowerLimits=[lo for lo, _ in self.limits],
                upperLimits=[hi for _, hi in self.limits],
                jointRanges=[hi - lo for lo, hi in self.limits],
                restPoses=list(seed),
                maxNumIterations=200,
                residualThreshold=1e-5,
                physicsClientId=client,
            )
            q = [float(np.clip(v, lo, hi)) for v, (lo, hi) in zip(sol[:7], self.limits, strict=True)]
        self.set(q)
        reached, _ = self.hand()
        return np.array(q) if np.linalg.norm(reached - position) < REACH_TOLERANCE_M else None

    def reach(self, position, orientation) -> np.ndarray | None:
        """``solve`` from the arm facing ``position``, else from each of the fixed seeds."""
        offset = np.asarray(position) - ROBOT_BASE
        facing = float(np.arctan2(-offset[0], offset[1]))  # the base's x axis looks along the table's +y
        seeds = [(facing, *HOME[1:]), *self.seeds]
        return next((q for seed in seeds if (q := self.solve(position, orientation, seed)) is not None), None)

    def set(self, joints) -> None:
        for j, v in zip(ARM, joints, strict=True):
            self.pb.resetJointState(self.robot, j, v, physicsClientId=self.client)

    def hand(self) -> tuple[np.ndarray, np.ndarray]:
        """The twin's hand (TCP) position and rotation matrix, world frame, as its joints stand."""
        state = self.pb.getLinkState(
            self.robot, TCP, computeForwardKinematics=True, physicsClientId=self.client
        )
        return np.array(state[4]), quaternion_to_matrix(state[5])

    def close(self) -> None:
        self.pb.disconnect(self.client)
