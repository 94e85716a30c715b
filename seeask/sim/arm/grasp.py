"""A simulated Franka Panda that grasps what the dialogue chose, and says honestly what happened.

``PandaExecutor(world).execute(scene, target_id)`` builds the world on a physics table
(``seeask.sim.arm.physics``), looks at the target through the robot's depth camera
(``seeask.sim.arm.footprint``: the grasp is planned from the scene's box and position and the depth
image, never from the world's ground truth), picks a grasp (``seeask.sim.arm.grasp_planning``), and runs
it with pybullet IK and joint position control: approach above (or beside) the object, descend, close,
lift 10 cm, hold.

An object with no grasp that fits the hand is reported ``too_wide`` untried, a target the arm cannot
reach with the hand pointing as planned (IK from the pose facing it and 8 more) ``unreachable``. Success
is the target at least 5 cm above where it stood after the hold and touching both fingers; a neighbour
in the hand instead is ``picked_neighbour`` with its id.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from seeask.errors import SceneError
from seeask.robot.executor import LIFT_FOR_SUCCESS_M, GraspResult
from seeask.scene import Scene
from seeask.sim.arm.footprint import ABOVE_TABLE_M, depth_points, observe
from seeask.sim.arm.grasp_planning import (
    PANDA_BASE,
    STROKE,
    Grasp,
    hand_is_clear,
    plan_grasps,
    plausible_label,
    rotation,
)
from seeask.sim.arm.physics import TIME_STEP, PhysicsTable, build_table
from seeask.sim.world.render import camera_image
from seeask.sim.world.tabletop import World

HOME = (0.0, -0.6, 0.0, -2.4, 0.0, 1.8, 0.785)
ARM, FINGERS, TCP = tuple(range(7)), (9, 10), 11
ARM_FORCES = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)  # N m, the Panda's joint torque limits
FINGER_FORCE = 40.0  # N per finger; the Franka hand holds 70 N continuously
FINGER_FRICTION = 1.2  # rubber pads
LIFT_M = 0.10
REACH_TOLERANCE_M = 0.01
IK_ROUNDS = 6  # IK restarts from its own last answer: pybullet's damped least squares creeps
WAYPOINTS = np.linspace(0.25, 1.0, 4)  # of the descent and of the lift
IK_SEEDS = 8  # further arm poses to start IK from when the one facing the target finds no solution
SETTLED_RAD = 0.002  # the hand closes once every joint is this near its target (a robot waits too)
SETTLE_MAX_S = 0.5
MOVED_M = 0.02  # a neighbour displaced this much, or tipped by TIPPED radians, was disturbed
TIPPED = 0.35
CONTACT_EVERY = 4  # physics steps between looks at what the robot touches
OBSERVER_EYE, OBSERVER_TARGET = (1.05, -0.15, 0.85), (0.0, 0.5, 0.05)  # where the animation is seen from


class PandaExecutor:
    """The GraspExecutor of the simulated table; up to ``frames`` images of the motion, evenly spaced, come
    back with the result (0: none, and no time spent rendering them). ``on_frame`` sees every image as
    it is rendered, so a page can show the arm moving while the grasp is still running."""

    def __init__(
        self,
        world: World,
        frames: int = 0,
        frame_size=(400, 300),
        hold_s: float = 1.0,
        on_frame: Callable[[np.ndarray], None] | None = None,
    ):
        self.world = world
        self.frames = frames
        self.frame_size = frame_size
        self.hold_s = hold_s
        self.on_frame = on_frame
        self._rig: _Rig | None = None

    def execute(self, scene: Scene, target_id: str) -> GraspResult:
        ids = [o.id for o in scene.objects]
        if target_id not in ids:
            raise SceneError(f"no object {target_id!r} in the scene to grasp (objects: {', '.join(ids)})")
        if self._rig is None:
            self._rig = _Rig.build(self.world)
        self._rig.reset()
        return _Attempt(self._rig, self).run(scene.objects[ids.index(target_id)], target_id)

    def close(self) -> None:
        """Let go of the physics clients (they are kept between grasps of one world)."""
        if self._rig is not None:
            self._rig.close()
            self._rig = None

    def __enter__(self) -> PandaExecutor:
        return self

    def __exit__(self, *_) -> None:
        self.close()


@dataclass
class _Rig:
    """The settled physics table with the Panda beside it, a kinematic twin of the Panda for IK (so
    planning never teleports the real one), and the depth camera's view of the table taken before the
    arm came into view. Every grasp starts from the same saved state, so a world is built once."""

    table: PhysicsTable
    robot: int
    twin: int
    twin_robot: int
    limits: list[tuple[float, float]]
    points: np.ndarray
    state: int

    @property
    def obstacles(self) -> np.ndarray:
        """(N, 3) the depth points above the table: what the hand must keep clear of."""
        flat = self.points.reshape(-1, 3)
        return flat[flat[:, 2] > ABOVE_TABLE_M]

    @classmethod
    def build(cls, world: World) -> _Rig:
        import pybullet_data

        table = build_table(world)
        pb, client = table.pb, table.client
        _, depth, _ = camera_image(pb, client)
        points = depth_points(depth, world.camera)
        base_orn = pb.getQuaternionFromEuler([0, 0, np.pi / 2])
        pb.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
        robot = pb.loadURDF(
            "franka_panda/panda.urdf",
            PANDA_BASE,
            base_orn,
            useFixedBase=True,
            flags=pb.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT,
            physicsClientId=client,
        )
        for j, q in zip(ARM, HOME, strict=True):
            pb.resetJointState(robot, j, q, physicsClientId=client)
        for f in FINGERS:
            pb.resetJointState(robot, f, STROKE / 2, physicsClientId=client)
            pb.changeDynamics(robot, f, lateralFriction=FINGER_FRICTION, physicsClientId=client)
        twin = pb.connect(pb.DIRECT)
        pb.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=twin)
        twin_robot = pb.loadURDF(
            "franka_panda/panda.urdf", PANDA_BASE, base_orn, useFixedBase=True, physicsClientId=twin
        )
        limits = [pb.getJointInfo(robot, j, physicsClientId=client)[8:10] for j in ARM]
        return cls(table, robot, twin, twin_robot, limits, points, pb.saveState(physicsClientId=client))

    def reset(self) -> None:
        """Back to the settled table, the arm at home holding still, the hand open."""
        pb, client = self.table.pb, self.table.client
        pb.restoreState(self.state, physicsClientId=client)
        pb.setJointMotorControlArray(
            self.robot,
            list(ARM),
            pb.POSITION_CONTROL,
            targetPositions=list(HOME),
            forces=list(ARM_FORCES),
            physicsClientId=client,
        )
        pb.setJointMotorControlArray(
            self.robot,
            list(FINGERS),
            pb.POSITION_CONTROL,
            targetPositions=[STROKE / 2] * 2,
            forces=[FINGER_FORCE] * 2,
            physicsClientId=client,
        )

    def close(self) -> None:
        self.table.pb.disconnect(self.twin)
        self.table.close()


class _Attempt:
    """One grasp on one physics table: planning, motion, and the verdict."""

    def __init__(self, rig: _Rig, executor: PandaExecutor):
        self.table, self.pb, self.client = rig.table, rig.table.pb, rig.table.client
        self.robot, self.twin, self.twin_robot, self.limits = rig.robot, rig.twin, rig.twin_robot, rig.limits
        self.points = rig.points
        self.obstacles = rig.obstacles
        self.executor = executor
        self.images: list[np.ndarray] = []
        self.arm_hit: set[str] = set()
        self.touched: set[str] = set()
        self.steps = 0

    def run(self, detected, target_id: str) -> GraspResult:
        near_xy = detected.position[:2] if detected.position is not None else None
        points = self.points
        if near_xy is None:  # a photo's box with no position: the middle of the box, on the depth map
            x0, y0, x1, y1 = detected.box
            near_xy = points[int((y0 + y1) / 2), int((x0 + x1) / 2), :2]
        stands_at = detected.position[2] if detected.position is not None else None
        fp = observe(points, detected.box, near_xy, stands_at)
        start = {oid: self.table.pose(oid) for oid in self.table.bodies}
        if fp is None:
            return self._verdict(target_id, start, "missed", "nothing above the table inside the box")
        label = plausible_label(detected.labels or {detected.label: 1.0}, fp)
        grasps = plan_grasps(label, fp)
        if not grasps:
            detail = f"{fp.width * 100:.1f} cm across its narrow side; the hand opens {STROKE * 100:.0f} cm"
            return self._verdict(target_id, start, "too_wide", detail)
        # grasps whose hand would meet something depth shows first; the others only if none of those works
        tries = [v for g in grasps for v in g.variants()]
        clear = [hand_is_clear(v, fp, self.obstacles) for v in tries]
        ordered = [v for v, ok in zip(tries, clear, strict=True) if ok]
        ordered += [v for v, ok in zip(tries, clear, strict=True) if not ok]
        chosen = next(((g, plan) for g in ordered if (plan := self._plan(g))), None)
        if chosen is None:
            return self._verdict(target_id, start, "unreachable", grasps[0].describe(fp))
        grasp, (pre, path, lift) = chosen
        self._fingers(STROKE / 2)
        self._move(pre, 1.2)
        for q in path:
            self._move(q, 0.8 / len(path), watch=True)
        self._settle(path[-1])
        self._fingers(0.0)
        self._wait(0.5)
        for q in lift:
            self._move(q, 1.0 / len(lift))
        self._wait(self.executor.hold_s)
        return self._verdict(target_id, start, None, grasp.describe(fp))

    # --- planning: IK on a kinematic twin, so the physics table is never teleported -------------------

    def _solve(self, position, orientation, seed) -> np.ndarray | None:
        pb, twin, r = self.pb, self.twin, self.twin_robot
        q = list(seed)
        for _ in range(IK_ROUNDS):
            for j, v in zip(ARM, q, strict=True):
                pb.resetJointState(r, j, v, physicsClientId=twin)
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
                physicsClientId=twin,
            )
            q = [float(np.clip(v, lo, hi)) for v, (lo, hi) in zip(sol[:7], self.limits, strict=True)]
        for j, v in zip(ARM, q, strict=True):
            pb.resetJointState(r, j, v, physicsClientId=twin)
        reached = np.array(pb.getLinkState(r, TCP, computeForwardKinematics=True, physicsClientId=twin)[4])
        return np.array(q) if np.linalg.norm(reached - position) < REACH_TOLERANCE_M else None

    def _follow(self, positions, orientation, start, fallbacks) -> list[np.ndarray] | None:
        """Joint poses along a straight line of hand positions, each solved from the pose before it; where
        that creeps off, from the nearest of ``fallbacks`` (poses already found near this line: the
        descent's, for the lift, so the hand can at least go back the way it came)."""
        poses, last = [], start
        for position in positions:
            q = self._solve(position, orientation, last)
            if q is None:
                near = sorted(fallbacks, key=lambda f: np.abs(f - last).max())
                found = (self._solve(position, orientation, f) for f in near)
                q = next((v for v in found if v is not None), None)
            if q is None:
                return None
            poses.append(q)
            last = q
        return poses

    def _plan(self, grasp: Grasp):
        orn = grasp.orientation
        standoff = 0.12 if grasp.kind == "side" else 0.10
        pre_pos = grasp.position - grasp.approach * standoff
        offset = pre_pos - np.array(PANDA_BASE)
        facing = float(np.arctan2(-offset[0], offset[1]))  # the base's x axis looks along the table's +y
        seeds = [(facing, *HOME[1:]), *_ik_seeds(self.limits)]
        pre = next((q for seed in seeds if (q := self._solve(pre_pos, orn, seed)) is not None), None)
        if pre is None:
            return None
        path = self._follow([pre_pos + (grasp.position - pre_pos) * t for t in WAYPOINTS], orn, pre, [])
        if path is None:
            return None
        up = [grasp.position + np.array([0, 0, LIFT_M * t]) for t in WAYPOINTS]
        lift = self._follow(up, orn, path[-1], [*reversed(path), pre])
        if lift is None:
            return None
        return pre, path, lift

    # --- motion ------------------------------------------------------------------------------------------

    def _fingers(self, opening: float) -> None:
        self.finger_target = opening
        self.pb.setJointMotorControlArray(
            self.robot,
            list(FINGERS),
            self.pb.POSITION_CONTROL,
            targetPositions=[opening, opening],
            forces=[FINGER_FORCE, FINGER_FORCE],
            physicsClientId=self.client,
        )

    def _joints(self) -> np.ndarray:
        states = self.pb.getJointStates(self.robot, list(ARM), physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def _move(self, target: np.ndarray, seconds: float, watch: bool = False) -> None:
        start = self._joints()
        n = max(int(seconds / TIME_STEP), 1)
        for k in range(1, n + 1):
            s = k / n
            s = s * s * (3 - 2 * s)  # smooth start and stop
            self.pb.setJointMotorControlArray(
                self.robot,
                list(ARM),
                self.pb.POSITION_CONTROL,
                targetPositions=list(start + (target - start) * s),
                forces=list(ARM_FORCES),
                physicsClientId=self.client,
            )
            self._step(watch)

    def _settle(self, target: np.ndarray) -> None:
        """Hold still until the arm has caught up with its last target (it lags behind a fast move)."""
        for _ in range(int(SETTLE_MAX_S / TIME_STEP)):
            if np.abs(self._joints() - target).max() < SETTLED_RAD:
                return
            self._step(True)

    def _wait(self, seconds: float) -> None:
        for _ in range(int(seconds / TIME_STEP)):
            self._step(False)

    def _step(self, watch: bool) -> None:
        self.pb.stepSimulation(physicsClientId=self.client)
        self.steps += 1
        if self.steps % CONTACT_EVERY == 0:
            for c in self.pb.getContactPoints(bodyA=self.robot, physicsClientId=self.client):
                if c[2] in self.by_body:
                    self.touched.add(self.by_body[c[2]])
                    if watch and c[3] not in FINGERS:  # arm, hand or wrist on an object while reaching
                        self.arm_hit.add(self.by_body[c[2]])
        if self.executor.frames and self.steps % FRAME_EVERY == 0:
            self.images.append(self._frame())
            if self.executor.on_frame is not None:
                self.executor.on_frame(self.images[-1])

    @property
    def by_body(self) -> dict[int, str]:
        return {b: oid for oid, b in self.table.bodies.items()}

    def _frame(self) -> np.ndarray:
        pb = self.pb
        w, h = self.executor.frame_size
        view = pb.computeViewMatrix(OBSERVER_EYE, OBSERVER_TARGET, [0, 0, 1])
        proj = pb.computeProjectionMatrixFOV(50, w / h, 0.05, 5.0)
        _, _, rgb, _, _ = pb.getCameraImage(
            w, h, view, proj, renderer=pb.ER_TINY_RENDERER, shadow=0, physicsClientId=self.client
        )
        return np.asarray(rgb, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()

    # --- verdict -----------------------------------------------------------------------------------------

    def _held(self) -> set[str]:
        """Objects touching both fingers."""
        touching = []
        for f in FINGERS:
            contacts = self.pb.getContactPoints(bodyA=self.robot, linkIndexA=f, physicsClientId=self.client)
            touching.append({self.by_body[c[2]] for c in contacts if c[2] in self.by_body})
        return touching[0] & touching[1]

    def _verdict(self, target_id: str, start: dict, reason: str | None, detail: str) -> GraspResult:
        table = self.table
        if self.executor.frames and not self.images:  # nothing moved: the animation shows the arm waiting
            self.images = [self._frame()] * STILL_FRAMES
        now = {oid: table.pose(oid) for oid in start}
        rise = {oid: float(now[oid][0][2] - start[oid][0][2]) for oid in start}
        held = self._held()
        lifted_held = sorted((oid for oid in held if rise[oid] >= LIFT_FOR_SUCCESS_M), key=lambda o: -rise[o])
        in_world = target_id in table.bodies
        lifted = rise.get(target_id, 0.0)
        picked = (
            target_id if in_world and target_id in lifted_held else (lifted_held[0] if lifted_held else None)
        )
        if reason is None:
            if picked == target_id:
                reason = "lifted"
            elif picked is not None:
                reason = "picked_neighbour"
            elif self.arm_hit:
                reason = "collision"
            elif in_world and (target_id in held or lifted > 0.01):
                reason = "slipped"
            else:
                reason = "missed"
        disturbed = sorted(
            oid
            for oid in start
            if oid not in (target_id, picked)
            and (
                np.linalg.norm(now[oid][0] - start[oid][0]) > MOVED_M
                or _tilt(start[oid][1], now[oid][1]) > TIPPED
            )
        )
        if self.arm_hit and reason != "lifted":
            detail += f"; the arm hit {', '.join(sorted(self.arm_hit))}"
        keep = np.linspace(0, len(self.images) - 1, min(self.executor.frames, len(self.images))).round()
        return GraspResult(
            success=reason == "lifted",
            lifted_m=lifted,
            picked_id=picked,
            disturbed_ids=disturbed,
            reason=reason,
            frames=[self.images[int(k)] for k in keep] if self.images else [],
            detail=detail,
        )


def _ik_seeds(limits) -> list[list[float]]:
    """IK_SEEDS arm poses spread over the joint ranges, the same every time (a fixed random stream)."""
    rng = np.random.default_rng(0)
    return [[float(rng.uniform(lo, hi)) for lo, hi in limits] for _ in range(IK_SEEDS)]


STILL_FRAMES = 5
FRAME_EVERY = 24  # physics steps between animation frames (10 a simulated second)


def _tilt(before, after) -> float:
    """Angle (radians) between an object's up axis before and after."""
    up = [rotation(q)[:, 2] for q in (before, after)]
    return float(np.arccos(np.clip(up[0] @ up[1], -1.0, 1.0)))
