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

from seeask.errors import ImageError, InstructionError, SeeAskError
from seeask.language.expression import parse_expression, walk
from seeask.perception.clip_scorer import ClipScorer
from seeask.perception.images import load_image
from seeask.perception.pixel_colors import color_distributions
from seeask.perception.scorer import Scorer
from seeask.perception.simulated import SimulatedScorer
from seeask.perception.tiers import PACKAGED, choose_tier
from seeask.scene import Scene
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

    def perceive(self, image, instruction: str | None = None) -> Perception:
        img = load_image(image)
        queries = list(dict.fromkeys(instruction_nouns(instruction) + self.vocabulary))
        detections = self.detector.detect(img, queries)
        objects = []
        counts: dict[str, int] = {}
        for k in range(len(detections)):
            labels = detections.labels(k)
            top = max(labels, key=labels.get)
            counts[top] = counts.get(top, 0) + 1
            objects.append(
                {
                    "id": f"{top.replace(' ', '-')}-{counts[top]}",
                    "labels": labels,
                    "box": [round(float(v), 1) for v in detections.boxes[k]],
                    "score": round(float(np.clip(detections.scores[k], 1e-3, 1.0)), 4),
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
            colors = color_distributions(img, scene.boxes)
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
