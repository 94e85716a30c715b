"""Where a parallel hand takes an object, planned from what an RGB-D camera sees of it and nothing else.

Inputs: the depth frame (``RGBDFrame``: depth in metres, the camera model, the camera-to-base transform)
and the detection (its box, or its mask where there is one). The object's points come from the one
segmentation SeeAsk places objects with (``seeask.robot.object_depth.measure``), its shape from them
(``seeask.robot.footprint``); no catalogue of object sizes, no simulator constant. The kinds of grasp:

* ``rim``: an object whose top is open (depth sees its middle well below its rim: a cup, a bowl, a
  plate, a ring such as a donut) by the wall nearest the robot, one finger inside, the fingers
  straddling the wall as thick as depth shows it; failing that, at four more places round the rim;
* ``side``: a tall thing (over ``SIDE_GRASP_HEIGHT``) from the robot's side at 60% of its height, when
  taking it from above fails (from above, the arm stays over its neighbours);
* ``crown``: what stands within reach of the fingertips below the top, taken from above under the
  highest points, for a thing too wide to span (a dome narrower at the top) or whose detector label
  says it is held by its head (a teddy bear);
* ``top``: everything else from above, closing across the footprint's narrow side at its thickest part
  along the long axis (a knife's handle, not its flat blade), fingertips 2.5 cm below its top.

Top, crown and side grasps are centred on what the fingers close across (the points in the slab between
them), so a bottle's neck seen off the middle of its footprint is still taken in the middle.

Each grasp also comes tilted away from the robot (25 and 45 degrees: reaching farther than straight down
can) and with the fingers either way round. Options whose hand (fingers, palm and the path down to the
grasp) would meet a depth point that is not the target's are ranked after every clear one. The hand
opens to what it must span plus ``OPENING_MARGIN_M`` a side. Anything wider than the hand's stroke
across every way it could be taken gets no grasp, with the width as the reason.

The hand is the Franka Hand's (80 mm stroke, Franka Emika's datasheet); its fingers and palm are boxes
in the grasp frame, a little larger than the real parts.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from seeask.robot.footprint import Footprint, footprint
from seeask.robot.grasp_plan import GraspOption, GraspPlan, GraspPoses
from seeask.robot.object_depth import measure
from seeask.robot.rgbd import RGBDFrame, table_frame_of
from seeask.robot.table_plane import TableFrame
from seeask.scene import Scene

PLANNER = "depth footprint: rim, side, crown and top grasps"
STROKE_M = 0.08  # the Franka Hand opens 80 mm
FINGERTIP_BELOW_TCP = 0.011  # the pads' lowest point under the grasp frame
TABLE_CLEARANCE = 0.003
GRIP_DEPTH_M = 0.025  # fingertips this far below the top (half the height for a low thing)
RIM_DEPTH_M = 0.02
RIM_TURNS = (0, 45, -45, 90, -90)  # degrees round a rim from the wall nearest the robot
SIDE_GRASP_HEIGHT = 0.15  # taller than this: take it from the side
SIDE_AT = 0.6  # of its height
TILTS = (0.0, 25.0, 45.0)  # degrees from straight down, away from the robot
PRE_GRASP_M, SIDE_PRE_GRASP_M = 0.10, 0.12  # the pre-grasp pose stands this far back along the approach
OPENING_MARGIN_M = 0.015
SPAN_MARGIN_M = 0.005  # what the hand spans must be this much under its stroke
HEADED = frozenset({"teddy bear"})  # taken by the head first, as a person picks up a teddy bear
# an open top: its middle this far below its rim (share of the height and metres); with a hole, less
OPEN_SHARE, OPEN_MIN_M = 0.4, 0.01
HOLLOW_SHARE, HOLLOW_MIN_M = 0.15, 0.005
# the hand as boxes in the grasp frame (x: its thickness, y: the closing direction, z: the approach)
HAND_HALF_LENGTH, HAND_HALF_DEPTH = 0.105, 0.035
FINGER_LENGTH, FINGER_WIDTH, FINGER_HALF_DEPTH = 0.035, 0.012, 0.012  # the palm starts 3.5 cm up
HAND_REACH = 0.25  # from the grasp back along the approach: the palm's height and the way down
HAND_MARGIN_M = 0.01
FOREARM_HALF_M, FOREARM_M = 0.06, 0.20  # the wrist and forearm behind the palm
MIN_IN_THE_WAY = 5  # depth points inside the hand that make a grasp blocked (fewer: noise)
SPAN_BAND_M = 0.012  # half-thickness of the slab of points across which the fingers close
KEPT_OPTIONS = 8  # options a scene keeps of each object's plan


@dataclass(frozen=True)
class Grasp:
    """One grasp in the table frame: the point between the fingertips, the way the hand comes in, the
    way the fingers close, and how far apart they must start."""

    kind: str
    position: np.ndarray
    approach: np.ndarray
    closing: np.ndarray
    opening: float = STROKE_M

    @property
    def rotation(self) -> np.ndarray:
        """Hand axes as columns: x = y cross z, y along the closing direction, z along the approach."""
        z = self.approach / np.linalg.norm(self.approach)
        y = self.closing - z * (self.closing @ z)
        y /= np.linalg.norm(y)
        return np.stack([np.cross(y, z), y, z], axis=1)

    @property
    def tilt_deg(self) -> float:
        return float(np.degrees(np.arccos(np.clip(-self.approach[2] / np.linalg.norm(self.approach), -1, 1))))

    def variants(self, outward: np.ndarray):
        """This grasp, then tilted away from the robot, each with the fingers either way round."""
        for tilt in TILTS if self.kind != "side" else (0.0,):
            a = np.radians(tilt)
            approach = self.approach * np.cos(a) + outward * np.sin(a)
            yield Grasp(self.kind, self.position, approach, self.closing, self.opening)
            yield Grasp(self.kind, self.position, approach, -self.closing, self.opening)


class GraspPlanner:
    """Plans grasps on one RGB-D frame; the table frame is the scene's (``locate_objects``) or fitted here
    outside the scene's detections."""

    def __init__(self, frame: RGBDFrame, scene: Scene, stroke_m: float = STROKE_M):
        self.frame = frame
        self.scene = scene
        self.stroke = stroke_m
        recorded = scene.to_dict().get("table_frame")
        self.table: TableFrame = table_frame_of(scene) if recorded else frame.table(scene)
        self.points = self.table.to_table(frame.points)
        flat = self.points.reshape(-1, 3)
        self.obstacles = flat[np.isfinite(flat[:, 2]) & (flat[:, 2] > self.table.band)]

    def plan(self, target_id: str) -> GraspPlan:
        """The ranked grasps of ``target_id`` (module docstring), or why there is none."""
        obj = self.scene.objects[self.scene.index(target_id)]
        found = measure(self.points, obj.box, self.table, self.frame.mask(target_id))
        if found.status != "measured":
            return GraspPlan.refused(target_id, f"its depth is {found.status}: {found.reason}", PLANNER)
        fp = footprint(found)
        seen = f"seen {fp.length * 100:.1f} x {fp.width * 100:.1f} cm, {fp.height * 100:.1f} cm high" + (
            ", open at the top" if is_open(fp) else ""
        )
        headed = max(obj.labels, key=obj.labels.get) in HEADED if obj.labels else obj.label in HEADED
        sized = (self._sized(g, found.points) for g in candidate_grasps(fp, headed, self.stroke))
        grasps = [g for g in sized if g is not None]
        if not grasps:
            reason = (
                f"too wide: {fp.width * 100:.1f} cm across its narrow side, the hand opens "
                f"{self.stroke * 100:.0f} cm"
            )
            return GraspPlan.refused(target_id, reason, PLANNER, seen)
        outward = _outward(fp.centre)
        tries = [v for g in grasps for v in g.variants(outward)]
        clear = [hand_is_clear(v, fp, self.obstacles) for v in tries]
        ranked = [v for v, ok in zip(tries, clear, strict=True) if ok]
        ranked += [v for v, ok in zip(tries, clear, strict=True) if not ok]
        n_clear = sum(clear)
        options = tuple(
            self._option(g, k < n_clear, 1.0 - 0.5 * k / len(ranked)) for k, g in enumerate(ranked)
        )
        return GraspPlan(target_id, options, None, PLANNER, seen)

    def _sized(self, grasp: Grasp, points: np.ndarray) -> Grasp | None:
        """The grasp moved to the middle of what the fingers close across, opening that wide plus the
        margins (a rim's: its wall, as planned); None where that is wider than the hand can span."""
        if grasp.kind == "rim":
            return grasp
        rotation = grasp.rotation
        local = (points - grasp.position) @ rotation
        slab = (np.abs(local[:, 0]) < SPAN_BAND_M) & (local[:, 2] > -FINGER_LENGTH) & (local[:, 2] < 0.0)
        if np.count_nonzero(slab) < 5:
            slab = np.abs(local[:, 0]) < SPAN_BAND_M
        if np.count_nonzero(slab) < 5:
            return None
        lo, hi = np.percentile(local[slab, 1], [2, 98])
        if hi - lo > self.stroke - SPAN_MARGIN_M:
            return None
        middle = grasp.position + rotation[:, 1] * (lo + hi) / 2
        return replace(
            grasp, position=middle, opening=float(min(self.stroke, hi - lo + 2 * OPENING_MARGIN_M))
        )

    def _option(self, grasp: Grasp, clear: bool, score: float) -> GraspOption:
        table, to_base = self.table, self.frame.camera_to_base
        back = SIDE_PRE_GRASP_M if grasp.kind == "side" else PRE_GRASP_M
        position = table.to_camera(grasp.position)
        rotation = table.rotation @ grasp.rotation
        camera = GraspPoses.of(self.frame.camera.frame_id, position, rotation, back)
        base = None
        if to_base is not None:
            base = GraspPoses.of(
                to_base.target_frame, to_base.apply(position), to_base.rotation @ rotation, back
            )
        return GraspOption(grasp.kind, camera, base, round(grasp.opening, 4), round(score, 4), clear)


def with_grasp_plans(scene: Scene, frame: RGBDFrame, keep: int = KEPT_OPTIONS) -> Scene:
    """``scene`` carrying every object's GraspPlan (best ``keep`` options) under ``grasp_plans``, so a
    robot can be handed one later without the depth frame (a photo session keeps its scene, not its
    depth)."""
    planner = GraspPlanner(frame, scene)
    plans = {}
    for obj in scene.objects:
        plan = planner.plan(obj.id)
        plans[obj.id] = replace(plan, options=plan.options[:keep]).to_dict()
    return Scene.from_dict({**scene.to_dict(), "grasp_plans": plans})


def stored_plan(scene: Scene, target_id: str) -> GraspPlan | None:
    """The GraspPlan ``with_grasp_plans`` stored for ``target_id`` (None: the scene has none)."""
    plans = scene.to_dict().get("grasp_plans")
    if not isinstance(plans, dict) or target_id not in plans:
        return None
    return GraspPlan.from_dict(plans[target_id])


def plan_grasp(scene: Scene, frame: RGBDFrame, target_id: str, stroke_m: float = STROKE_M) -> GraspPlan:
    """The GraspPlan of ``target_id`` on ``frame`` (one object; a GraspPlanner plans many on one frame)."""
    return GraspPlanner(frame, scene, stroke_m).plan(target_id)


def is_open(fp: Footprint) -> bool:
    """Whether depth sees into its top: the middle well below the rim, or (where the middle shows no
    surface at all, a ring's hole) somewhat below it."""
    deep = fp.opening_m >= max(OPEN_SHARE * fp.height, OPEN_MIN_M)
    holed = fp.hole and fp.opening_m >= max(HOLLOW_SHARE * fp.height, HOLLOW_MIN_M)
    return bool(deep or holed)


def candidate_grasps(fp: Footprint, headed: bool = False, stroke: float = STROKE_M) -> list[Grasp]:
    """The grasps for this footprint, best first (the module docstring), before tilts and flips."""
    down = np.array([0.0, 0.0, -1.0])
    centre = np.array([*fp.centre, 0.0])
    outward = _outward(fp.centre)
    lowest = fp.base + FINGERTIP_BELOW_TCP + TABLE_CLEARANCE
    if is_open(fp):
        radius = fp.width / 2
        floor = fp.base + min(fp.wall_m, fp.height / 3)
        grasps = []
        for turn in np.radians(RIM_TURNS):  # the wall nearest the robot first, then round the rim
            c, s = np.cos(turn), np.sin(turn)
            toward = np.array([c * outward[0] - s * outward[1], s * outward[0] + c * outward[1], 0.0])
            rim = centre - toward * (radius - fp.wall_m / 2)
            rim[2] = max(fp.top - RIM_DEPTH_M, floor + FINGERTIP_BELOW_TCP + TABLE_CLEARANCE)
            opening = min(stroke, fp.wall_m + 2 * OPENING_MARGIN_M)
            grasps.append(Grasp("rim", rim, down, toward, opening))
        return grasps
    along, across = (np.array([*axis, 0.0]) for axis in fp.axes)
    too_wide = fp.width > stroke - SPAN_MARGIN_M
    grasps = []
    if (too_wide or headed) and fp.apex is not None and fp.crown_width <= stroke - SPAN_MARGIN_M:
        crown = np.array([*fp.apex, fp.top - min(GRIP_DEPTH_M, fp.height / 2)])
        grasps.append(Grasp("crown", crown, down, across))
    if too_wide:
        return grasps
    grip = centre + along * fp.ridge  # its thickest part
    grip[2] = max(fp.ridge_top - min(GRIP_DEPTH_M, (fp.ridge_top - fp.base) / 2), lowest)
    grasps.append(Grasp("top", grip, down, across))
    if fp.height > SIDE_GRASP_HEIGHT:  # from the side too: after the top, which keeps the arm above the rest
        side = centre.copy()
        side[2] = fp.base + SIDE_AT * fp.height
        grasps.append(Grasp("side", side, outward, np.cross([0.0, 0.0, 1.0], outward)))
    return grasps


def hand_is_clear(grasp: Grasp, fp: Footprint, points: np.ndarray) -> bool:
    """Whether the hand, at the grasp and on its way down to it, keeps clear of every depth point but the
    target's own (those over its footprint, up to its top): a can beside a mug is in the way of the hand
    whose long side points at it."""
    rel = points[:, :2] - fp.centre
    along, across = fp.axes
    own = (
        (np.abs(rel @ along) < fp.length / 2 + HAND_MARGIN_M)
        & (np.abs(rel @ across) < fp.width / 2 + HAND_MARGIN_M)
        & (points[:, 2] < fp.top + HAND_MARGIN_M)
    )
    local = (points[~own] - grasp.position) @ grasp.rotation
    x, y, z = np.abs(local[:, 0]), np.abs(local[:, 1]), local[:, 2]
    fingers = (x < FINGER_HALF_DEPTH) & (y < grasp.opening / 2 + FINGER_WIDTH) & (z > -FINGER_LENGTH)
    fingers &= z < FINGERTIP_BELOW_TCP
    hand = (x < HAND_HALF_DEPTH) & (y < HAND_HALF_LENGTH) & (z <= -FINGER_LENGTH) & (z > -HAND_REACH)
    # the wrist and forearm behind the palm; a hand coming in level has them the whole way from the robot
    reach = float(np.linalg.norm(grasp.position[:2])) if grasp.kind == "side" else HAND_REACH + FOREARM_M
    hand |= (x < FOREARM_HALF_M) & (y < FOREARM_HALF_M) & (z <= -FINGER_LENGTH) & (z > -reach)
    return int(np.count_nonzero(fingers | hand)) < MIN_IN_THE_WAY


def _outward(xy) -> np.ndarray:
    """The unit direction along the table from the robot (the table frame's origin) to ``xy``."""
    out = np.array([xy[0], xy[1], 0.0])
    return out / max(float(np.linalg.norm(out)), 1e-9)
