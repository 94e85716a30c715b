"""Depth images as RGB-D cameras and datasets write them, read into metres with the camera's scale.

Two kinds of file hold depth:

* integer depth, 16-bit PNG (or a uint16 array, ROS's ``16UC1``): one unit is ``camera.depth_scale``
  metres. RealSense tools write millimetres (scale 0.001), TUM RGB-D 5000 units per metre (scale 0.0002).
  The scale comes with the camera model and is never guessed from the values: without it, reading an
  integer depth image is an error that says how to give it;
* float depth in metres: a 32-bit float TIFF, a ``.npy`` array, or a float array (ROS's ``32FC1``, REP 118).

Zero, negative and non-finite pixels are "no depth" (a RealSense writes 0 where its stereo matching failed)
and come back as NaN, so no mean or median can take them for a real distance.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from seeask.errors import ImageError
from seeask.perception.image_input import max_pixels_from_env
from seeask.robot.camera import CameraModel

INTEGER_MODES = ("I;16", "I;16L", "I;16B", "I;16N", "I")


def read_depth(source, camera: CameraModel) -> np.ndarray:
    """(H, W) float32 metres, NaN where there is no depth, from a file or an array of the camera's size."""
    if isinstance(source, str | Path):
        raw = _read_file(Path(source))
        where = str(source)
    elif isinstance(source, Image.Image):
        raw, where = _from_pil(source, "the depth image"), "the depth image"
    else:
        raw, where = np.asarray(source), "the depth array"
    if raw.ndim != 2:
        raise ImageError(f"{where}: a depth image has one channel, got shape {raw.shape}")
    if raw.shape != (camera.height, camera.width):
        raise ImageError(
            f"{where}: {raw.shape[1]} x {raw.shape[0]} pixels, but the camera model is {camera.width} x "
            f"{camera.height} (depth must be registered to the colour image, e.g. RealSense's "
            "aligned_depth_to_color)"
        )
    if np.issubdtype(raw.dtype, np.integer):
        if camera.depth_scale is None:
            raise ImageError(
                f"{where} holds integer depth, and the camera model gives no depth_scale: set it "
                "(--depth-scale mm, or depth_scale 0.001, for millimetres as RealSense writes them; tum, "
                "0.0002, for TUM RGB-D's 5000 per metre)"
            )
        metres = raw.astype(np.float64) * camera.depth_scale
    elif np.issubdtype(raw.dtype, np.floating):
        metres = raw.astype(np.float64)  # float depth is metres (REP 118); the integer scale does not apply
    else:
        raise ImageError(f"{where}: depth must be integers or floats, got {raw.dtype}")
    metres[~np.isfinite(metres) | (metres <= 0)] = np.nan
    return metres.astype(np.float32)


def _read_file(path: Path) -> np.ndarray:
    if not path.is_file():
        raise ImageError(f"{path}: no such depth image")
    if path.suffix.lower() == ".npy":
        try:
            return np.load(path, allow_pickle=False)
        except (OSError, ValueError) as exc:
            raise ImageError(f"{path}: not a readable .npy depth array ({exc})") from None
    try:
        img = Image.open(path)
    except (UnidentifiedImageError, OSError) as exc:
        raise ImageError(f"{path}: not a readable depth image ({exc})") from None
    with img:
        if img.width * img.height > max_pixels_from_env():
            raise ImageError(f"{path}: {img.width} x {img.height} pixels is over the pixel cap")
        return _from_pil(img, str(path))


def _from_pil(img: Image.Image, where: str) -> np.ndarray:
    if img.mode in INTEGER_MODES:
        return np.asarray(img).astype(np.int64 if img.mode == "I" else np.uint16)
    if img.mode == "F":
        return np.asarray(img, dtype=np.float32)
    raise ImageError(
        f"{where}: a {img.mode} image is no depth image; send a 16-bit PNG (with the camera's depth "
        "scale) or a 32-bit float TIFF in metres"
    )


def median_filtered(depth: np.ndarray) -> np.ndarray:
    """Each pixel with depth replaced by the median of the valid readings of its 3x3 neighbourhood.

    A stereo camera's readings scatter by millimetres (more with distance); a median keeps the jumps at
    objects' edges where an average would smear them, and leaves missing pixels missing, so the highest
    percentiles of an object's points are its top and not its noise."""
    h, w = depth.shape
    padded = np.pad(np.asarray(depth, dtype=np.float32), 1, constant_values=np.nan)
    stack = np.stack([padded[i : i + h, j : j + w] for i in range(3) for j in range(3)])
    ordered = np.sort(stack, axis=0)  # NaN sorts last
    valid = np.isfinite(stack).sum(axis=0)
    lo = np.take_along_axis(ordered, np.maximum((valid - 1) // 2, 0)[None], axis=0)[0]
    hi = np.take_along_axis(ordered, np.maximum(valid // 2, 0)[None], axis=0)[0]
    out = (lo + hi) / 2
    out[~np.isfinite(depth)] = np.nan
    return out.astype(np.float32)
