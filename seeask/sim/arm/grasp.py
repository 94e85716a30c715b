"""A simulated Franka Panda that grasps what the dialogue chose, and says honestly what happened.

``PandaExecutor(world).execute(scene, target_id)`` builds the world on a physics table
(``seeask.sim.arm.physics``), takes an RGB-D frame with the robot's camera before the arm comes into view
(the exact depth through a consumer camera's noise, ``seeask.sim.world.depth_noise``, unless
``depth_noise=None``), plans on it with the robot's own planner (``seeask.robot.grasp_planner``: the
scene's box and the depth, nothing of the world's ground truth), and carries out the first option of the
GraspPlan the arm can reach with pybullet IK and joint position control: open the hand as the plan says,
move to the pre-grasp pose, descend along the approach, close, lift 10 cm, hold.

What happened: ``lifted`` (the target at least 5 cm above where it stood after the hold, touching both
fingers, and nothing else moved more than 2 cm or tipped more than 20 degrees), ``disturbed`` (lifted, but
another object moved or tipped that far; they are named in ``disturbed_ids``), ``picked_neighbour`` (with
its id), ``slipped``, ``missed``, ``collision`` (the arm or hand touched an object at any point of the
motion, from the first move to the end of the hold, and nothing was lifted), ``unreachable`` (no option
of the plan has an IK solution) or ``too_wide`` (the plan has no grasp the hand can span: untried).
The GraspResult carries the plan it executed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from seeask.errors import SceneError
from seeask.robot.executor import LIFT_FOR_SUCCESS_M, MOVED_M, TIPPED_DEG, GraspResult
from seeask.robot.grasp_plan import GraspOption, GraspPlan
from seeask.robot.grasp_planner import STROKE_M, GraspPlanner
from seeask.robot.rgbd import RGBDFrame
from seeask.robot.transform import matrix_to_quaternion, quaternion_to_matrix
from seeask.scene import Scene
from seeask.sim.arm.kinematics import ARM, FINGERS, HOME, Kinematics, load_panda
from seeask.sim.arm.physics import TIME_STEP, PhysicsTable, build_table
from seeask.sim.world.camera_rig import WORLD_TO_BASE, base_to_world, camera_model, camera_to_base
from seeask.sim.world.depth_noise import CONSUMER_DEPTH, DepthNoise
from seeask.sim.world.render import camera_image, z_depth
from seeask.sim.world.tabletop import FOCAL, World

ARM_FORCES = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)  # N m, the Panda's joint torque limits
FINGER_FORCE = 40.0  # N per finger; the Franka hand holds 70 N continuously
FINGER_FRICTION = 1.2  # rubber pads
LIFT_M = 0.10
WAYPOINTS = np.linspace(0.25, 1.0, 4)  # of the descent and of the lift
SETTLED_RAD = 0.002  # the hand closes once every joint is this near its target (a robot waits too)
SETTLE_MAX_S = 0.5
TIPPED = np.radians(TIPPED_DEG)
CONTACT_EVERY = 4  # physics steps between looks at what the robot touches
OBSERVER_EYE, OBSERVER_TARGET = (1.05, -0.15, 0.85), (0.0, 0.5, 0.05)  # where the animation is seen from


class PandaExecutor:
    """The GraspExecutor of the simulated table; up to ``frames`` images of the motion, evenly spaced, come
    back with the result (0: none, and no time spent rendering them). ``on_frame`` sees every image as
    it is rendered, so a page can show the arm moving while the grasp is still running. The camera's
    depth passes through ``depth_noise`` (None: exact), drawn from a stream seeded by the world's seed,
    so one world always gives the same frame."""

    def __init__(
        self,
        world: World,
        frames: int = 0,
        frame_size=(400, 300),
        hold_s: float = 1.0,
        depth_noise: DepthNoise | None = CONSUMER_DEPTH,
        on_frame: Callable[[np.ndarray], None] | None = None,
    ):
        self.world = world
        self.frames = frames
        self.frame_size = frame_size
        self.hold_s = hold_s
        self.depth_noise = depth_noise
        self.on_frame = on_frame
        self._rig: _Rig | None = None

    @property
    def frame(self) -> RGBDFrame:
        """The RGB-D frame the robot's camera took of the settled table (what every plan is made on)."""
        return self._built().frame

    def plan(self, scene: Scene, target_id: str) -> GraspPlan:
        """The robot planner's GraspPlan for ``target_id`` on this table's frame."""
        ids = [o.id for o in scene.objects]
        if target_id not in ids:
            raise SceneError(f"no object {target_id!r} in the scene to grasp (objects: {', '.join(ids)})")
        return GraspPlanner(self.frame, scene).plan(target_id)

    def execute(self, scene: Scene, target_id: str) -> GraspResult:
        return self.execute_plan(self.plan(scene, target_id))

    def execute_plan(self, plan: GraspPlan) -> GraspResult:
        """Carry out the first option of ``plan`` the arm can reach (a plan made on ``frame``, here or by
        a robot stack given the same frame) on the target it names."""
        rig = self._built()
        rig.reset()
        return _Attempt(rig, self).run(plan)

    def _built(self) -> _Rig:
        if self._rig is None:
            self._rig = _Rig.build(self.world, self.depth_noise)
        return self._rig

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
    planning never teleports the real one), and the RGB-D frame of the table taken before the arm came
    into view. Every grasp starts from the same saved state, so a world is built once."""

    table: PhysicsTable
    robot: int
    twin: Kinematics
    frame: RGBDFrame
    state: int

    @classmethod
    def build(cls, world: World, depth_noise: DepthNoise | None) -> _Rig:
        table = build_table(world)
        pb, client = table.pb, table.client
        _, buffer, _ = camera_image(pb, client)
        depth = z_depth(buffer)
        if depth_noise is not None:
            depth = depth_noise.apply(depth, FOCAL, np.random.default_rng([world.seed, DEPTH_NOISE_STREAM]))
        frame = RGBDFrame(depth.astype(np.float32), camera_model(), camera_to_base())
        robot = load_panda(pb, client, flags=pb.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT)
        for f in FINGERS:
            pb.resetJointState(robot, f, STROKE_M / 2, physicsClientId=client)
            pb.changeDynamics(robot, f, lateralFriction=FINGER_FRICTION, physicsClientId=client)
        return cls(table, robot, Kinematics(pb), frame, pb.saveState(physicsClientId=client))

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
            targetPositions=[STROKE_M / 2] * 2,
            forces=[FINGER_FORCE] * 2,
            physicsClientId=client,
        )

    def close(self) -> None:
        self.twin.close()
        self.table.close()


@dataclass(frozen=True)
class _Motion:
    """One option of a plan made into arm poses: the pre-grasp pose, the descent and the lift."""

    option: int
    position: np.ndarray  # the grasp, world frame
    pre: np.ndarray
    path: list[np.ndarray]
    lift: list[np.ndarray]


class _Attempt:
    """One grasp on one physics table: motion planning, motion, and the verdict."""

    def __init__(self, rig: _Rig, executor: PandaExecutor):
        self.table, self.pb, self.client = rig.table, rig.table.pb, rig.table.client
        self.robot, self.twin = rig.robot, rig.twin
        self.executor = executor
        self.images: list[np.ndarray] = []
        self.arm_hit: set[str] = set()
        self.touched: set[str] = set()
        self.steps = 0

    def run(self, plan: GraspPlan) -> GraspResult:
        target_id = plan.target_id
        start = {oid: self.table.pose(oid) for oid in self.table.bodies}
        if not plan.graspable:
            reason = "too_wide" if plan.reason.startswith("too wide") else "missed"
            return self._verdict(target_id, start, reason, f"{plan.reason}; {plan.detail}".strip("; "), plan)
        motion = next((m for k, o in enumerate(plan.options) if (m := self._plan(k, o)) is not None), None)
        if motion is None:
            return self._verdict(target_id, start, "unreachable", _describe(plan, 0), plan)
        option = plan.options[motion.option]
        self._fingers(option.gripper_opening_m / 2)
        self._move(motion.pre, 1.2)
        for q in motion.path:
            self._move(q, 0.8 / len(motion.path))
        self._settle(motion.path[-1])
        self._fingers(0.0)
        self._wait(0.5)
        for q in motion.lift:
            self._move(q, 1.0 / len(motion.lift))
        self._wait(self.executor.hold_s)
        detail = _describe(plan, motion.option)
        return self._verdict(target_id, start, None, detail, plan.chosen(motion.option, detail))

    # --- planning: IK on the kinematic twin, so the physics table is never teleported -------------------

    def _follow(self, positions, orientation, start, fallbacks) -> list[np.ndarray] | None:
        """Joint poses along a straight line of hand positions, each solved from the pose before it; where
        that creeps off, from the nearest of ``fallbacks`` (poses already found near this line: the
        descent's, for the lift, so the hand can at least go back the way it came)."""
        poses, last = [], start
        for position in positions:
            q = self.twin.solve(position, orientation, last)
            if q is None:
                near = sorted(fallbacks, key=lambda f: np.abs(f - last).max())
                found = (self.twin.solve(position, orientation, f) for f in near)
                q = next((v for v in found if v is not None), None)
            if q is None:
                return None
            poses.append(q)
            last = q
        return poses

    def _plan(self, k: int, option: GraspOption) -> _Motion | None:
        """IK for option ``k``'s pre-grasp pose, its descent and the lift, or None where the arm cannot."""
        if option.base is None:
            return None  # a plan without the camera-to-base transform: the arm cannot place it
        position = base_to_world(option.base.grasp.position)
        pre_pos = base_to_world(option.base.pre_grasp.position)
        orn = list(
            matrix_to_quaternion(WORLD_TO_BASE.T @ quaternion_to_matrix(option.base.grasp.orientation))
        )
        pre = self.twin.reach(pre_pos, orn)
        if pre is None:
            return None
        path = self._follow([pre_pos + (position - pre_pos) * t for t in WAYPOINTS], orn, pre, [])
        if path is None:
            return None
        up = [position + np.array([0, 0, LIFT_M * t]) for t in WAYPOINTS]
        lift = self._follow(up, orn, path[-1], [*reversed(path), pre])
        if lift is None:
            return None
        return _Motion(k, position, pre, path, lift)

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

    def _move(self, target: np.ndarray, seconds: float) -> None:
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
            self._step()

    def _settle(self, target: np.ndarray) -> None:
        """Hold still until the arm has caught up with its last target (it lags behind a fast move)."""
        for _ in range(int(SETTLE_MAX_S / TIME_STEP)):
            if np.abs(self._joints() - target).max() < SETTLED_RAD:
                return
            self._step()

    def _wait(self, seconds: float) -> None:
        for _ in range(int(seconds / TIME_STEP)):
            self._step()

    def _step(self) -> None:
        """One physics step; every CONTACT_EVERY steps, what the robot touches, over the whole motion."""
        self.pb.stepSimulation(physicsClientId=self.client)
        self.steps += 1
        if self.steps % CONTACT_EVERY == 0:
            for c in self.pb.getContactPoints(bodyA=self.robot, physicsClientId=self.client):
                if c[2] in self.by_body:
                    self.touched.add(self.by_body[c[2]])
                    if c[3] not in FINGERS:  # arm, hand or wrist on an object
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

    def _verdict(
        self, target_id: str, start: dict, reason: str | None, detail: str, plan: GraspPlan
    ) -> GraspResult:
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
        disturbed = sorted(
            oid
            for oid in start
            if oid not in (target_id, picked)
            and (
                np.linalg.norm(now[oid][0] - start[oid][0]) > MOVED_M
                or _tilt(start[oid][1], now[oid][1]) > TIPPED
            )
        )
        if reason is None:
            if picked == target_id:
                reason = "disturbed" if disturbed else "lifted"
            elif picked is not None:
                reason = "picked_neighbour"
            elif self.arm_hit:
                reason = "collision"
            elif in_world and (target_id in held or lifted > 0.01):
                reason = "slipped"
            else:
                reason = "missed"
        if disturbed:
            detail += f"; moved {', '.join(disturbed)}"
        if self.arm_hit - {target_id}:
            detail += f"; the arm touched {', '.join(sorted(self.arm_hit - {target_id}))}"
        keep = np.linspace(0, len(self.images) - 1, min(self.executor.frames, len(self.images))).round()
        return GraspResult(
            success=reason == "lifted",
            lifted_m=lifted,
            picked_id=picked,
            disturbed_ids=disturbed,
            reason=reason,
            frames=[self.images[int(k)] for k in keep] if self.images else [],
            detail=detail,
            plan=plan,
        )


STILL_FRAMES = 5
FRAME_EVERY = 24  # physics steps between animation frames (10 a simulated second)
DEPTH_NOISE_STREAM = 2023  # tags the depth noise's random stream apart from the world's own


def _tilt(before, after) -> float:
    """Angle (radians) between an object's up axis before and after."""
    up = [quaternion_to_matrix(q)[:, 2] for q in (before, after)]
    return float(np.arccos(np.clip(up[0] @ up[1], -1.0, 1.0)))


def _describe(plan: GraspPlan, k: int) -> str:
    """One line for a person: the option's kind, where it grasps (world frame), its tilt, what was seen."""
    option = plan.options[k]
    x, y, z = base_to_world(option.base.grasp.position) if option.base is not None else (np.nan,) * 3
    approach = WORLD_TO_BASE.T @ np.array(option.base.approach if option.base is not None else (0, 0, -1))
    tilt = np.degrees(np.arccos(np.clip(-approach[2], -1.0, 1.0)))
    hand = f", hand tilted {tilt:.0f} deg" if option.kind != "side" and tilt > 1 else ""
    opened = f", opened {option.gripper_opening_m * 100:.1f} cm"
    return f"{option.kind} grasp at ({x:.3f}, {y:.3f}, {z:.3f}) m{hand}{opened}; {plan.detail}"
