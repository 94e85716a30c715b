"""A photo upload's depth: the RGB-D frame of ``POST /api/sessions/photo`` with its form fields.

    curl -F image=@rgb.png -F depth=@depth.png -F camera="$(cat camera.json)" \
         -F camera_to_base='[0.05, 0, 0.62, -0.5, 0.5, -0.5, 0.5]' -F depth_scale=mm  .../api/sessions/photo

``depth`` is a depth image registered to the photo (16-bit PNG with the camera's scale, or a 32-bit
float TIFF in metres); ``camera`` the camera model as JSON (``seeask.robot.camera``: a CameraInfo, a
calibration file's fields or fx, fy, cx, cy with the size); ``camera_to_base`` the camera's pose in the
robot's base (a Transform dict, seven numbers or a 4x4 matrix, JSON); ``depth_scale`` overrides the
camera's (a number or mm, tum, m). The server perceives photos at most ``PHOTO_SIDE`` pixels on their
long side: a larger photo is shrunk, and its depth and camera with it (``RGBDFrame.resized``), so boxes,
depth and intrinsics stay registered.
"""

from __future__ import annotations

import io
import json

from PIL import Image, UnidentifiedImageError

from seeask.errors import ImageError, SeeAskError
from seeask.robot.camera import load_camera
from seeask.robot.rgbd import RGBDFrame
from seeask.robot.transform import load_transform


def depth_frame(
    depth: bytes,
    camera: str | None,
    camera_to_base: str | None,
    depth_scale: str | None,
    photo_size: tuple[int, int],
) -> RGBDFrame:
    """The frame of an upload's depth fields, registered to the (possibly shrunk) photo."""
    if camera is None:
        raise SeeAskError("a depth image needs the form field 'camera': the camera model as JSON")
    model = load_camera(_json(camera, "camera"), depth_scale)
    transform = None if camera_to_base is None else load_transform(_json(camera_to_base, "camera_to_base"))
    try:
        picture = Image.open(io.BytesIO(depth))
        picture.load()
    except (UnidentifiedImageError, OSError) as exc:
        raise ImageError(f"depth: not a readable depth image ({exc})") from None
    frame = RGBDFrame.read(picture, model, transform)
    return frame.resized(*photo_size)


def _json(text: str, field: str):
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise SeeAskError(f"{field}: not valid JSON at line {exc.lineno}: {exc.msg}") from None
