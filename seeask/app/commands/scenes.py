"""`seeask ground` and `seeask perceive`: what the words mean on a scene, what the detector sees in a photo.

The options and helpers here are shared with `seeask chat`, which talks about the same scenes and photos.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from seeask.app.commands.console import console, err_console
from seeask.app.commands.depth_options import (
    CameraOpt,
    CameraToBaseOpt,
    DepthOpt,
    DepthScaleOpt,
    IntrinsicsOpt,
    depth_frame,
)
from seeask.errors import SeeAskError

ViewpointOpt = Annotated[str, typer.Option(help="Whose left and right: 'robot' (camera) or 'user'.")]


def load_scene(path: Path):
    from seeask.scene import Scene

    return Scene.load(path)


DetectorOpt = Annotated[
    str | None, typer.Option(help="Detector id or folder (default $SEEASK_DETECTOR or OWLv2).")
]
ClipOpt = Annotated[str | None, typer.Option(help="CLIP id or folder (default $SEEASK_CLIP or ViT-B/32).")]
DeviceOpt = Annotated[str, typer.Option(help="cpu, cuda or auto.")]
ThresholdOpt = Annotated[
    float | None, typer.Option(help="Detection score threshold (default 0.1 for OWLv2, 0.08 packaged).")
]


def checked_viewpoint(value: str) -> str:
    if value not in ("robot", "user"):
        raise SeeAskError(f"--viewpoint must be 'robot' or 'user', got {value!r}")
    return value


def photo_perceiver(detector, clip, device, threshold):
    """The Perceiver of the options: the tier chosen and its models loaded (seconds)."""
    from seeask.perception.pipeline import Perceiver

    return Perceiver(detector, clip, device=device, threshold=threshold)


def perceive_photo(
    image: Path, instruction: str | None, detector, clip, device, threshold, frame=None, perceiver=None
):
    """The photo perceived (by ``perceiver``, else a new one of the options), after one line naming
    the tier, keeping its path in the scene; with an RGB-D ``frame``, its objects placed in metres."""
    from seeask.perception.images import load_image

    load_image(image)  # a bad file is its one error line, before any model loads
    perceiver = perceiver or photo_perceiver(detector, clip, device, threshold)
    err_console.print(perceiver.tier.summary, style="dim", soft_wrap=True, markup=False)
    if frame is None:
        return perceiver.perceive(image, instruction)
    from seeask.robot.rgbd import perceive_rgbd

    return perceive_rgbd(perceiver, image, frame, instruction)


def ground(
    words: Annotated[
        list[str] | None,
        typer.Argument(
            metavar="SCENE TEXT",
            show_default=False,
            help="The scene JSON file, then the instruction (quotes optional); only the text with --image.",
        ),
    ] = None,
    image: Annotated[
        Path | None, typer.Option(help="Perceive this photo instead of reading a scene.")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print {object_id: probability} as JSON.")] = False,
    viewpoint: ViewpointOpt = "robot",
    depth: DepthOpt = None,
    camera: CameraOpt = None,
    intrinsics: IntrinsicsOpt = None,
    depth_scale: DepthScaleOpt = None,
    camera_to_base: CameraToBaseOpt = None,
    detector: DetectorOpt = None,
    clip: ClipOpt = None,
    device: DeviceOpt = "auto",
    threshold: ThresholdOpt = None,
) -> None:
    """Print P(object | instruction): `ground SCENE "text"` or `ground --image photo.jpg "text"` (with
    --depth and the camera, the photo's objects placed in metres)."""
    from seeask.grounding import ground as ground_text

    frame = depth_frame(image, depth, camera, intrinsics, depth_scale, camera_to_base, "--image")
    if image is not None:
        text = " ".join(words or [])
        perception = perceive_photo(image, text, detector, clip, device, threshold, frame)
        loaded, scorer = perception.scene, perception.scorer
    else:
        if words is None or len(words) < 2:
            raise typer.BadParameter(
                "give a scene file and the instruction, e.g. seeask ground scene.json 'the red cup'",
                param_hint="'SCENE TEXT'",
            )
        text = " ".join(words[1:])
        loaded, scorer = load_scene(Path(words[0])), None
    probs = ground_text(loaded, text, scorer=scorer, viewpoint=checked_viewpoint(viewpoint))
    if as_json:
        print(json.dumps(probs, indent=2))
        return
    from seeask.app.show import belief_table

    console.print(belief_table(loaded, probs, title=escape(f"P(object | {text!r})")))


def perceive(
    image: Annotated[Path, typer.Argument(metavar="IMAGE", help="The photo.")],
    output: Annotated[Path | None, typer.Option("-o", "--output", help="Write the scene JSON here.")] = None,
    instruction: Annotated[
        str | None, typer.Option(help="Add this instruction's nouns to the queries.")
    ] = None,
    depth: DepthOpt = None,
    camera: CameraOpt = None,
    intrinsics: IntrinsicsOpt = None,
    depth_scale: DepthScaleOpt = None,
    camera_to_base: CameraToBaseOpt = None,
    detector: DetectorOpt = None,
    clip: ClipOpt = None,
    device: DeviceOpt = "auto",
    threshold: ThresholdOpt = None,
) -> None:
    """Detect the objects of a photo (OWLv2 + CLIP, else the packaged detector) and save the scene; with
    --depth and the camera, place every object in metres (docs/ros.md)."""
    if output is not None and (output.is_dir() or not output.parent.is_dir()):
        raise SeeAskError(f"--output {output}: no such folder to write the scene in, or it is a folder")
    frame = depth_frame(image, depth, camera, intrinsics, depth_scale, camera_to_base)
    perception = perceive_photo(image, instruction, detector, clip, device, threshold, frame)
    from seeask.app.show import scene_summary

    # the summary goes to stderr, so `seeask perceive photo.jpg > scene.json` is valid JSON
    err_console.print(scene_summary(perception.scene))
    if output is not None:
        perception.scene.save(output)
        err_console.print(f"wrote {output}")
    else:
        print(json.dumps(perception.scene.to_dict(), indent=2))
