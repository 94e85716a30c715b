"""The camera model a robot's RGB-D camera comes with, in the shape of a ROS ``sensor_msgs/CameraInfo``.

A model is the image size, the intrinsic matrix K (fx, fy, cx, cy in OpenCV's convention: pixel (0, 0)
is the *centre* of the first pixel), the distortion model and its coefficients, and the depth scale:
how many metres one unit of an integer depth image is. The scale is never guessed from the pixel values
(a TUM RGB-D frame at 5000 units per metre would come out five times too far under a millimetre guess):
it is given with the camera (``depth_scale`` in the file, or the ``--depth-scale`` option), and reading
a 16-bit depth image without it is an error.

Accepted as a dict, a JSON file or a YAML file, in any of three shapes:

* a CameraInfo message as ROS tools dump it (``width``, ``height``, ``k``, ``d``, ``distortion_model``,
  optionally ``header.frame_id``; ROS 1's capitalised ``K``/``D`` too);
* the calibration file of ``camera_calibration_parsers`` (``image_width``, ``image_height``,
  ``camera_matrix.data``, ``distortion_model``, ``distortion_coefficients.data``), as ``cameracalibrator``
  writes it;
* the short form ``fx``, ``fy``, ``cx``, ``cy`` with ``width`` and ``height``.

Each may carry ``depth_scale`` (metres per unit, 0.001 for millimetres as RealSense writes them), or
``depth_units_per_metre`` (5000 for TUM RGB-D). ``rays`` holds every pixel's viewing ray through the
undistorted lens, computed once, so back-projecting a depth image is one multiplication.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from seeask.errors import SeeAskError

# distortion models of ROS's sensor_msgs/distortion_models.hpp that OpenCV can undo, and their lengths
DISTORTION_MODELS = {"plumb_bob": (5,), "rational_polynomial": (8, 12, 14), "equidistant": (4,)}
NO_DISTORTION = ("", "none")
DEPTH_SCALES = {"mm": 0.001, "tum": 1 / 5000, "m": 1.0}  # named scales: RealSense millimetres, TUM, metres
MAX_SIDE = 16384


class CameraModelError(SeeAskError, ValueError):
    """A camera model (CameraInfo, calibration file, intrinsics) is malformed; the message names the field."""


@dataclass(frozen=True)
class CameraModel:
    """A pinhole camera with lens distortion; depth images are z-depth along the optical axis (REP 118)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    distortion_model: str = "none"
    distortion: tuple[float, ...] = ()
    depth_scale: float | None = None  # metres per unit of an integer depth image; None: not given
    frame_id: str = "camera_color_optical_frame"  # the optical frame: x right, y down, z forward

    def __post_init__(self):
        for name in ("width", "height"):
            value = getattr(self, name)
            if not isinstance(value, int | np.integer) or not 0 < value <= MAX_SIDE:
                raise CameraModelError(f"camera {name} must be a whole number of pixels, 1-{MAX_SIDE}")
        for name in ("fx", "fy"):
            if not np.isfinite(getattr(self, name)) or getattr(self, name) <= 0:
                raise CameraModelError(f"camera {name} must be a positive focal length in pixels")
        for name in ("cx", "cy"):
            if not np.isfinite(getattr(self, name)):
                raise CameraModelError(f"camera {name} must be a finite number of pixels")
        model = self.distortion_model
        if model not in DISTORTION_MODELS and model not in NO_DISTORTION:
            names = ", ".join([*DISTORTION_MODELS, "none"])
            raise CameraModelError(f"distortion_model {model!r} is not one of {names}")
        if model in DISTORTION_MODELS and len(self.distortion) not in DISTORTION_MODELS[model]:
            counts = " or ".join(str(n) for n in DISTORTION_MODELS[model])
            raise CameraModelError(
                f"distortion model {model} takes {counts} coefficients, got {len(self.distortion)}"
            )
        if model in NO_DISTORTION and any(self.distortion):
            raise CameraModelError("distortion coefficients are given without a distortion_model")
        if not all(np.isfinite(self.distortion)):
            raise CameraModelError("distortion coefficients must be finite numbers")
        if self.depth_scale is not None and not (np.isfinite(self.depth_scale) and self.depth_scale > 0):
            raise CameraModelError(f"depth_scale must be positive metres per unit, got {self.depth_scale}")

    @property
    def size(self) -> tuple[int, int]:
        return self.width, self.height

    @property
    def k(self) -> list[float]:
        """K row-major, as CameraInfo carries it."""
        return [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]

    def scaled(self, width: int, height: int) -> CameraModel:
        """The same camera for its image resized to ``width`` x ``height`` (the focal lengths and centre
        scale with the pixels; distortion, in normalised coordinates, stays)."""
        sx, sy = width / self.width, height / self.height
        return CameraModel(
            **{
                **self._fields(),
                "width": int(width),
                "height": int(height),
                "fx": self.fx * sx,
                "fy": self.fy * sy,
                "cx": (self.cx + 0.5) * sx - 0.5,  # pixel centres at whole numbers, before and after
                "cy": (self.cy + 0.5) * sy - 0.5,
            }
        )

    def with_depth_scale(self, depth_scale: float | str | None) -> CameraModel:
        """The same camera with another depth scale (a number, or ``mm``, ``tum``, ``m``)."""
        return CameraModel(**{**self._fields(), "depth_scale": parse_depth_scale(depth_scale)})

    @cached_property
    def rays(self) -> np.ndarray:
        """(H, W, 3) every pixel's ray (x/z, y/z, 1): the point at depth d is ``d * ray`` (computed once)."""
        vs, us = np.mgrid[0 : self.height, 0 : self.width].astype(np.float64)
        pixels = np.stack([us.ravel(), vs.ravel()], axis=1)
        xy = self.undistort(pixels).reshape(self.height, self.width, 2)
        return np.concatenate([xy, np.ones((self.height, self.width, 1))], axis=-1)

    def undistort(self, pixels: np.ndarray) -> np.ndarray:
        """(N, 2) pixel coordinates -> (N, 2) normalised ray coordinates x/z, y/z through the lens."""
        pixels = np.asarray(pixels, dtype=np.float64).reshape(-1, 2)
        if self.distortion_model in NO_DISTORTION or not any(self.distortion):
            return np.stack([(pixels[:, 0] - self.cx) / self.fx, (pixels[:, 1] - self.cy) / self.fy], axis=1)
        import cv2

        k = np.array(self.k, dtype=np.float64).reshape(3, 3)
        d = np.array(self.distortion, dtype=np.float64)
        src = pixels.reshape(-1, 1, 2)
        if self.distortion_model == "equidistant":
            out = cv2.fisheye.undistortPoints(src, k, d)
        else:
            out = cv2.undistortPoints(
                src, k, d, criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 20, 1e-9)
            )
        return out.reshape(-1, 2)

    def project(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) camera-frame points -> (N, 2) pixels, through the lens."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if self.distortion_model in NO_DISTORTION or not any(self.distortion):
            z = points[:, 2]
            return np.stack(
                [self.fx * points[:, 0] / z + self.cx, self.fy * points[:, 1] / z + self.cy], axis=1
            )
        import cv2

        k = np.array(self.k, dtype=np.float64).reshape(3, 3)
        d = np.array(self.distortion, dtype=np.float64)
        zero = np.zeros(3)
        if self.distortion_model == "equidistant":
            out, _ = cv2.fisheye.projectPoints(points.reshape(-1, 1, 3), zero, zero, k, d)
        else:
            out, _ = cv2.projectPoints(points, zero, zero, k, d)
        return out.reshape(-1, 2)

    def to_dict(self) -> dict[str, Any]:
        """The CameraInfo shape (with ``depth_scale`` beside it), as ``load_camera`` reads it back."""
        out: dict[str, Any] = {
            "header": {"frame_id": self.frame_id},
            "width": self.width,
            "height": self.height,
            "distortion_model": self.distortion_model,
            "d": list(self.distortion),
            "k": self.k,
        }
        if self.depth_scale is not None:
            out["depth_scale"] = self.depth_scale
        return out

    def _fields(self) -> dict[str, Any]:
        names = ("width", "height", "fx", "fy", "cx", "cy", "distortion_model", "distortion", "frame_id")
        return {name: getattr(self, name) for name in names} | {"depth_scale": self.depth_scale}


def parse_depth_scale(value: float | str | None) -> float | None:
    """Metres per depth unit from a number or a name (``mm`` 0.001, ``tum`` 1/5000, ``m`` 1)."""
    if value is None or isinstance(value, int | float):
        return None if value is None else float(value)
    text = str(value).strip().lower()
    if text in DEPTH_SCALES:
        return DEPTH_SCALES[text]
    try:
        return float(text)
    except ValueError:
        raise CameraModelError(
            f"depth scale {value!r}: give metres per unit (0.001 for millimetres) or one of "
            f"{', '.join(DEPTH_SCALES)}"
        ) from None


def from_intrinsics(
    text: str, width: int, height: int, depth_scale: float | str | None = None
) -> CameraModel:
    """The short form ``fx,fy,cx,cy`` (no distortion) for an image of ``width`` x ``height``."""
    try:
        fx, fy, cx, cy = (float(v) for v in text.split(","))
    except ValueError:
        raise CameraModelError(f"intrinsics must be fx,fy,cx,cy, got {text!r}") from None
    return CameraModel(width, height, fx, fy, cx, cy, depth_scale=parse_depth_scale(depth_scale))


def load_camera(source: str | Path | dict[str, Any], depth_scale: float | str | None = None) -> CameraModel:
    """A camera model from a CameraInfo-shaped dict, JSON or YAML file (see the module docstring).

    ``depth_scale``, when given, overrides the one the file carries (the ``--depth-scale`` flag)."""
    where = "camera"
    if isinstance(source, str | Path):
        where = str(source)
        data = _read_file(Path(source))
    else:
        data = source
    if not isinstance(data, dict):
        raise CameraModelError(f"{where}: a camera model must be a mapping, got {type(data).__name__}")
    try:
        camera = _from_mapping(data)
    except CameraModelError as exc:
        raise CameraModelError(f"{where}: {exc}") from None
    return camera if depth_scale is None else camera.with_depth_scale(depth_scale)


def _read_file(path: Path) -> Any:
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise CameraModelError(f"{path}: no such camera file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CameraModelError(f"{path}: cannot read camera file ({exc})") from None
    if path.suffix.lower() == ".json":
        try:
            return json.loads(text)
        except json.JSONDecodeError as exc:
            raise CameraModelError(f"{path}: not valid JSON at line {exc.lineno}: {exc.msg}") from None
    import yaml

    try:
        return yaml.safe_load(text)  # YAML is a superset of JSON: any other suffix is read as YAML
    except yaml.YAMLError as exc:
        raise CameraModelError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None


def _from_mapping(data: dict[str, Any]) -> CameraModel:
    width = _whole(data, ("width", "image_width"))
    height = _whole(data, ("height", "image_height"))
    if any(key in data for key in ("k", "K", "camera_matrix")):
        k = _numbers(data, ("k", "K", "camera_matrix"), 9)
        if [k[1], k[3], *k[6:]] != [0.0, 0.0, 0.0, 0.0, 1.0]:
            raise CameraModelError("K must be [fx, 0, cx, 0, fy, cy, 0, 0, 1] (no skew)")
        fx, fy, cx, cy = k[0], k[4], k[2], k[5]
    elif all(key in data for key in ("fx", "fy", "cx", "cy")):
        fx, fy, cx, cy = (_number(data[key], key) for key in ("fx", "fy", "cx", "cy"))
    else:
        raise CameraModelError("needs K (k, K or camera_matrix) or fx, fy, cx, cy")
    model = str(data.get("distortion_model") or "none")
    keys = ("d", "D", "distortion_coefficients")
    distortion = _numbers(data, keys, None) if any(key in data for key in keys) else []
    if model in NO_DISTORTION and not any(distortion):
        distortion = []  # CameraInfo often carries five zeros with an empty model
    header = data.get("header") if isinstance(data.get("header"), dict) else {}
    frame = str(header.get("frame_id") or data.get("frame_id") or CameraModel.frame_id)
    scale = data.get("depth_scale")
    scale = (
        parse_depth_scale(scale) if isinstance(scale, str) or scale is None else _number(scale, "depth_scale")
    )
    if "depth_units_per_metre" in data:
        if scale is not None:
            raise CameraModelError("give depth_scale or depth_units_per_metre, not both")
        per_metre = _number(data["depth_units_per_metre"], "depth_units_per_metre")
        if per_metre <= 0:
            raise CameraModelError("depth_units_per_metre must be positive")
        scale = 1.0 / per_metre
    return CameraModel(width, height, fx, fy, cx, cy, model, tuple(distortion), scale, frame)


def _whole(data: dict[str, Any], keys: tuple[str, ...]) -> int:
    for key in keys:
        if key in data:
            value = data[key]
            if isinstance(value, bool) or not isinstance(value, int | float) or value != int(value):
                raise CameraModelError(f"{key} must be a whole number of pixels, got {value!r}")
            return int(value)
    raise CameraModelError(f"needs the image size: {' or '.join(keys)}")


def _numbers(data: dict[str, Any], keys: tuple[str, ...], count: int | None) -> list[float]:
    key = next(key for key in keys if key in data)
    value = data[key]
    if isinstance(value, dict):  # camera_calibration_parsers: {rows, cols, data}
        value = value.get("data")
    if not isinstance(value, list | tuple):
        raise CameraModelError(f"{key} must be a list of numbers, got {value!r}")
    numbers = [_number(v, key) for v in value]
    if count is not None and len(numbers) != count:
        raise CameraModelError(f"{key} must hold {count} numbers, got {len(numbers)}")
    return numbers


def _number(value: Any, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value):
        raise CameraModelError(f"{key} must be a finite number, got {value!r}")
    return float(value)
