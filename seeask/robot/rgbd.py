"""A robot's RGB-D frame to a Scene in metres: colour for the detector, depth and the camera model for 3D.

``RGBDFrame`` is one frame as a robot has it: the depth image in metres (``read_depth``), the camera
model (``CameraModel``, as a ROS CameraInfo gives it), the optional camera-to-base transform, and masks
where the detector gives them. ``locate_objects`` adds to every object of a Scene (whose boxes are in
the colour image, registered with the depth) what the depth inside its detection measures
(``seeask.robot.object_depth``):

* ``position``: footprint centre x, y and the height of its base, metres, in the table frame
  (``seeask.robot.table_plane``: z up from the table, y away from the robot, x to its right);
* ``extent``: its size along the table's x and y, and its height, metres;
* ``geometry``: ``depth`` (``measured``, ``flat`` when nothing in its box stands above the table, or
  ``unknown`` when the box has no valid depth), the number of pixels with depth, the middle of the
  object in the camera's optical frame (``centre_camera``) and in the base frame (``centre_base``, with
  a transform), and the ``reason`` when depth is flat or unknown.

An object whose depth is unknown gets no position (a position it already had is dropped): the Scene's
relations then come from the image boxes of every object, never from a made-up place on the table.
The scene also records the camera model (``camera``), the table frame in camera coordinates
(``table_frame``) and the transform (``camera_to_base``), so a grasp can be planned from it later.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from seeask.errors import ImageError
from seeask.perception.pipeline import Perceiver, Perception
from seeask.perception.simulated import SimulatedScorer
from seeask.robot.camera import CameraModel
from seeask.robot.depth_image import median_filtered, read_depth
from seeask.robot.object_depth import ObjectDepth, measure
from seeask.robot.table_plane import TableFrame, fit_table
from seeask.robot.transform import RigidTransform
from seeask.scene import Scene


@dataclass(frozen=True)
class RGBDFrame:
    """Depth in metres (NaN: none) with the camera that took it; masks are object id -> (H, W) bool."""

    depth: np.ndarray
    camera: CameraModel
    camera_to_base: RigidTransform | None = None
    masks: dict[str, np.ndarray] | None = None

    def __post_init__(self):
        for object_id, mask in (self.masks or {}).items():
            if np.shape(mask) != self.depth.shape:
                raise ImageError(
                    f"the mask of {object_id} is {np.shape(mask)}, the depth image {self.depth.shape}: "
                    "masks are pixels of the same registered image"
                )

    @classmethod
    def read(cls, depth, camera: CameraModel, camera_to_base=None, masks=None) -> RGBDFrame:
        """A frame from a depth file or array in any format ``read_depth`` takes."""
        return cls(read_depth(depth, camera), camera, camera_to_base, masks)

    def resized(self, width: int, height: int) -> RGBDFrame:
        """The frame for its colour image resized to ``width`` x ``height``: depth by nearest neighbour
        (never averaging across an object's edge), the camera scaled with it."""
        if (width, height) == self.camera.size:
            return self
        if abs(width / height - self.camera.width / self.camera.height) > 0.01 * width / height:
            raise ImageError(
                f"the colour image is {width} x {height} but the depth and camera {self.camera.width} x "
                f"{self.camera.height}: another shape (turned by EXIF?), so they are not registered"
            )
        import cv2

        depth = cv2.resize(self.depth, (width, height), interpolation=cv2.INTER_NEAREST)
        masks = None
        if self.masks is not None:
            masks = {
                k: cv2.resize(m.astype(np.uint8), (width, height), interpolation=cv2.INTER_NEAREST) > 0
                for k, m in self.masks.items()
            }
        return RGBDFrame(depth, self.camera.scaled(width, height), self.camera_to_base, masks)

    @cached_property
    def points(self) -> np.ndarray:
        """(H, W, 3) camera-frame points of every pixel (NaN where there is no depth), from the depth
        after a 3x3 median (``median_filtered``: a camera's scatter out, objects' edges kept)."""
        return self.camera.rays * median_filtered(self.depth)[..., None]

    def mask(self, object_id: str) -> np.ndarray | None:
        return None if self.masks is None else self.masks.get(object_id)

    def table(self, scene: Scene) -> TableFrame:
        """The table frame, fitted to the depth outside every detection of ``scene``."""
        outside = np.ones(self.depth.shape, dtype=bool)
        for obj, box in zip(scene.objects, scene.boxes, strict=True):
            x0, y0, x1, y1 = np.floor(box[:2]).astype(int).tolist() + np.ceil(box[2:]).astype(int).tolist()
            outside[max(y0, 0) : y1, max(x0, 0) : x1] = False
            mask = self.mask(obj.id)
            if mask is not None:
                outside &= ~mask
        return fit_table(self.points, outside, self.camera_to_base)


def locate_objects(scene: Scene, frame: RGBDFrame) -> Scene:
    """``scene`` with every object's position, extent and geometry from ``frame`` (module docstring)."""
    _check_size(scene, frame.camera)
    table = frame.table(scene)
    table_points = table.to_table(frame.points)
    data = scene.to_dict()
    for obj, box, out in zip(scene.objects, scene.boxes, data["objects"], strict=True):
        found = measure(table_points, box, table, frame.mask(obj.id))
        out.pop("position", None)
        out.pop("extent", None)
        out["geometry"] = _geometry(found, table, frame.camera_to_base)
        if found.status != "unknown":
            out["position"] = _rounded(found.position)
            out["extent"] = _rounded(found.extent)
    data["camera"] = frame.camera.to_dict()
    data["table_frame"] = table.to_dict()
    if frame.camera_to_base is not None:
        data["camera_to_base"] = frame.camera_to_base.to_dict()
    return Scene.from_dict(data)


def perceive_rgbd(perceiver: Perceiver, rgb, frame: RGBDFrame, instruction: str | None = None) -> Perception:
    """Detect the objects of the colour image and what stands out of the table that no detection
    found (``Perceiver.perceive(depth=...)``), then place them in 3D with the frame's depth."""
    perception = perceiver.perceive(rgb, instruction, depth=frame.depth)
    scene = locate_objects(perception.scene, frame)
    scorer = perception.scorer  # CLIP's scorer keeps its image features; the annotation scorer is rebuilt
    rebuilt = SimulatedScorer(scene) if isinstance(scorer, SimulatedScorer) else scorer.for_scene(scene)
    return Perception(scene, rebuilt)


def table_frame_of(scene: Scene) -> TableFrame:
    """The table frame ``locate_objects`` recorded in a scene."""
    data = scene.to_dict().get("table_frame")
    if not isinstance(data, dict):
        raise ImageError("the scene has no table frame: place its objects with locate_objects first")
    return TableFrame.from_dict(data)


def _geometry(found: ObjectDepth, table: TableFrame, camera_to_base: RigidTransform | None) -> dict[str, Any]:
    out: dict[str, Any] = {"depth": found.status, "pixels": found.pixels}
    if found.status != "unknown":
        centre = table.to_camera(found.centre)
        out["centre_camera"] = _rounded(centre)
        if camera_to_base is not None:
            out["centre_base"] = _rounded(camera_to_base.apply(centre))
    if found.reason:
        out["reason"] = found.reason
    return out


def _check_size(scene: Scene, camera: CameraModel) -> None:
    if scene.image is not None and (scene.image.width, scene.image.height) != camera.size:
        raise ImageError(
            f"the colour image is {scene.image.width} x {scene.image.height} pixels but the camera model is "
            f"{camera.width} x {camera.height}: boxes and depth must be in the same registered image"
        )


def _rounded(values) -> list[float]:
    return [round(float(v), 4) for v in values]
