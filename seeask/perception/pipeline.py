"""perceive(image) -> Scene: detection, colours and a scorer, as the paper's See step.

Two tiers behind the one Scorer interface (``seeask.perception.tiers`` picks):

* open vocabulary: OWLv2 detections and the CLIP scorer, when their weights are cached or can be
  downloaded;
* packaged: the COCO CenterNet that ships with SeeAsk, colours read from pixels, and the annotation
  scorer (``SimulatedScorer``) over the detections' labels and colours.

The query vocabulary is the built-in household list plus the nouns of the current instruction, added on
the fly, so an object the list lacks is still found when the user names it. The Scene carries each
detection's label distribution and score, and a colour distribution from CLIP, so a saved scene also
works later without the image. Depth is the robot layer's (``seeask.robot.rgbd.perceive_rgbd``: a depth
image and the camera model give every object a position and size in metres).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from seeask.errors import ImageError, InstructionError, SeeAskError
from seeask.language.expression import parse_expression, walk
from seeask.perception.clip_scorer import ClipScorer
from seeask.perception.depth_objects import DEPTH_SCORE, stand_out
from seeask.perception.images import load_image
from seeask.perception.pixel_colors import color_distributions
from seeask.perception.scorer import Scorer
from seeask.perception.simulated import SimulatedScorer
from seeask.perception.tiers import PACKAGED, choose_tier
from seeask.scene import UNKNOWN, Scene, spoken_name
from seeask.vocabulary import COLORS, HOUSEHOLD_OBJECTS

COLORS_KEPT = 3
PACKAGED_SCORER = "pixel colours + annotation scorer"  # the scene's scorer without CLIP


@dataclass(frozen=True)
class Perception:
    scene: Scene
    scorer: Scorer


def instruction_nouns(instruction: str | None) -> list[str]:
    """The object phrases of an instruction ("the mug left of the kettle" -> mug, kettle)."""
    if not instruction:
        return []
    try:
        entity = parse_expression(instruction, allow_anaphora=True)
    except InstructionError:
        return []
    return [e.phrase for e in walk(entity) if e.phrase]


class Perceiver:
    """Picks the tier and loads its models once, then perceives any number of images.

    ``tier.summary`` is the one line saying which tier is in use (and why, after a fallback).
    """

    def __init__(
        self,
        detector: str | None = None,
        clip: str | None = None,
        device: str = "auto",
        threshold: float | None = None,
        vocabulary: list[str] | None = None,
    ):
        if threshold is not None and not 0.0 <= threshold < 1.0:
            raise SeeAskError(
                f"--threshold {threshold}: a detection score threshold is at least 0 and below 1"
            )
        if not re.fullmatch(r"auto|cpu|mps|cuda(:\d+)?", device):
            raise SeeAskError(f"--device {device!r}: use cpu, cuda, cuda:N, mps or auto")
        self.tier = choose_tier(detector, clip, device, threshold)
        self.detector = self.tier.detector
        self.clip = self.tier.clip
        self.vocabulary = list(vocabulary or HOUSEHOLD_OBJECTS)

    def perceive(self, image, instruction: str | None = None, depth=None) -> Perception:
        """The Scene of a photo; with ``depth`` (an array or image registered with the photo, growing with
        distance, in any unit) also the things that stand out from the table that no detection found.
        Positions in metres are the robot layer's (``seeask.robot.rgbd.perceive_rgbd``)."""
        img = load_image(image)
        queries = list(dict.fromkeys(instruction_nouns(instruction) + self.vocabulary))
        detections = self.detector.detect(img, queries)
        boxes, scores = detections.boxes, detections.scores
        labels = [detections.labels(k) for k in range(len(detections))]
        if depth is not None:
            depth = depth_array(depth, img.size)
            found = stand_out(depth, boxes)
            boxes, scores = (
                np.vstack([boxes, found]),
                np.concatenate([scores, np.full(len(found), DEPTH_SCORE)]),
            )
            labels += [{UNKNOWN: 1.0}] * len(found)
        objects = []
        counts: dict[str, int] = {}
        for box, score, label in zip(boxes, scores, labels, strict=True):
            top = spoken_name(label)
            counts[top] = counts.get(top, 0) + 1
            objects.append(
                {
                    "id": f"{top.replace(' ', '-')}-{counts[top]}",
                    "labels": label,
                    "box": [round(float(v), 1) for v in box],
                    "score": round(float(np.clip(score, 1e-3, 1.0)), 4),
                }
            )
        if not objects:
            raise ImageError(
                "the detector found no object in the image: try a closer, better-lit photo or a lower "
                "detection threshold"
            )
        image_info = {"width": img.width, "height": img.height}
        if isinstance(image, str | Path):
            image_info["path"] = str(Path(image).resolve())
        scene = Scene.from_dict(
            {
                "image": image_info,
                "objects": objects,
                "detector": self.detector.name,
                "scorer": self.clip.name if self.clip is not None else PACKAGED_SCORER,
            }
        )
        if self.tier.name == PACKAGED:
            scorer = None
            colors = color_distributions(img, scene.boxes, [obj.name for obj in scene.objects])
        else:
            scorer = ClipScorer(scene, img, self.clip, vocabulary=queries)
            colors = scorer.attribute_distribution("color", COLORS)
        for obj, row in zip(objects, colors, strict=True):
            best = np.argsort(-row)[:COLORS_KEPT]
            obj["attributes"] = {"color": {COLORS[c]: round(float(row[c]), 4) for c in best}}
        scene = Scene.from_dict({**scene.to_dict(), "objects": objects})
        return Perception(scene, SimulatedScorer(scene) if scorer is None else scorer.for_scene(scene))


def perceive(
    image,
    instruction: str | None = None,
    *,
    detector: str | None = None,
    clip: str | None = None,
    device: str = "auto",
    threshold: float | None = None,
) -> Scene:
    """The Scene of a photo: detections with label distributions and colour distributions."""
    perceiver = Perceiver(detector, clip, device, threshold)
    return perceiver.perceive(image, instruction).scene


def depth_array(depth, size: tuple[int, int]) -> np.ndarray:
    """A depth image (a path or an array) as an (H, W) float array, checked against the photo's size."""
    try:
        d = np.asarray(Image.open(depth) if isinstance(depth, str | Path) else depth, dtype=float)
    except (OSError, ValueError, TypeError) as exc:
        raise ImageError(
            f"cannot read the depth image {depth if isinstance(depth, str | Path) else ''}: {exc}"
        ) from None
    if d.ndim != 2:
        raise ImageError(f"a depth image must be one channel, got shape {d.shape}")
    if d.shape != (size[1], size[0]):
        raise ImageError(
            f"the depth image is {d.shape[1]} x {d.shape[0]} pixels but the photo {size[0]} x {size[1]}: "
            "depth must be registered with the photo, pixel for pixel"
        )
    return d
