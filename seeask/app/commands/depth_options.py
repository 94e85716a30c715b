"""The depth options of the commands that perceive a photo (`seeask perceive`, `chat --image`, `ground
--image`), declared once, and the RGB-D frame they describe: read before any model loads, so a bad depth
file or camera is its one error line."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from seeask.errors import SeeAskError

DepthOpt = Annotated[
    Path | None,
    typer.Option(help="Depth image registered to the photo (16-bit PNG, float TIFF or .npy) for 3D."),
]
CameraOpt = Annotated[
    Path | None, typer.Option(help="The camera model: CameraInfo JSON/YAML or a calibration file.")
]
IntrinsicsOpt = Annotated[
    str | None, typer.Option(help="The camera model's short form fx,fy,cx,cy (no distortion).")
]
DepthScaleOpt = Annotated[
    str | None,
    typer.Option(help="Metres per unit of 16-bit depth: a number, mm (RealSense), tum (5000/m) or m."),
]
CameraToBaseOpt = Annotated[
    str | None,
    typer.Option(help="The camera's pose in the robot's base: a Transform JSON file or x,y,z,qx,qy,qz,qw."),
]


def depth_frame(
    image: Path | None, depth: Path | None, camera, intrinsics, depth_scale, camera_to_base, needs: str = ""
):
    """The RGB-D frame of the options, None without --depth (where the camera options are an error);
    ``needs`` names what the depth goes with when there is no photo (``--image``)."""
    if depth is None:
        if any(v is not None for v in (camera, intrinsics, depth_scale, camera_to_base)):
            raise SeeAskError("--camera, --intrinsics, --depth-scale and --camera-to-base go with --depth")
        return None
    if image is None:
        raise SeeAskError(f"--depth goes with {needs}: the depth of that photo")
    return rgbd_frame(image, depth, camera, intrinsics, depth_scale, camera_to_base)


def rgbd_frame(image: Path, depth: Path, camera: Path | None, intrinsics: str | None, depth_scale, to_base):
    """The camera model from a file or the short form (for an image of the photo's size), the depth
    read with its scale, the camera-to-base transform."""
    from seeask.perception.images import load_image
    from seeask.robot.camera import from_intrinsics, load_camera
    from seeask.robot.rgbd import RGBDFrame
    from seeask.robot.transform import load_transform

    if (camera is None) == (intrinsics is None):
        raise SeeAskError("--depth needs the camera: --camera camera.json, or --intrinsics fx,fy,cx,cy")
    if camera is not None:
        model = load_camera(camera, depth_scale)
    else:
        width, height = load_image(image).size
        model = from_intrinsics(intrinsics, width, height, depth_scale)
    transform = None if to_base is None else load_transform(_transform_argument(to_base))
    return RGBDFrame.read(depth, model, transform)


def _transform_argument(text: str):
    """--camera-to-base: a JSON file (a Transform dict, 7 numbers or a 4x4 matrix) or x,y,z,qx,qy,qz,qw."""
    from seeask.robot.transform import TransformError

    path = Path(text)
    if path.suffix.lower() in (".json", ".yaml", ".yml") or path.is_file():
        if not path.is_file():
            raise TransformError(f"--camera-to-base {text}: no such file")
        try:
            return json.loads(path.read_text(encoding="utf-8"))
        except ValueError as exc:
            raise TransformError(f"--camera-to-base {text}: not valid JSON ({exc})") from None
    try:
        return [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise TransformError(f"--camera-to-base {text!r}: a JSON file or x,y,z,qx,qy,qz,qw") from None
