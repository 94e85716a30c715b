"""Simulated perception: the noisy Scene a robot would see of a simulated world, and what it hides.

The errors are a detector's, with confusions from sources that are not the agent
(``seeask.sim.bench.confusions``):

* category: the top label is wrong with the level's rate, and then a category the packaged COCO
  CenterNet mistakes it for on rendered worlds; colour: the same with the colours nearest it in
  CIELAB (the XKCD survey's colours for the names);
* both are three-label distributions from a calibrated detector (``calibrated_labels``): its top
  label is right as often as it says, and the truth keeps some probability in most errors;
* missed detections, false positives (a spurious object somewhere on the table), box jitter, and a
  centimetre or two of error on the 3D position (half that on the height of an object's base, so a cup
  on a tray is seen about 2 cm up);
* detection ids are opaque (``det-17``), drawn afresh for every draw, and the objects come in the
  order of their ids, so neither an id nor a place in the list says which object it is.

Levels (``--noise``): ``none`` is ground truth; ``paper`` sets category top-1 near 88% and colour top-1
near 83% (measured by tests/test_sim_perception.py), in the range a Detic + CLIP pipeline reaches on
cluttered tabletops; ``low`` and ``high`` bracket it. ``closed_vocabulary=True`` reports COCO's 80
class names only (the closed-set perception of the INGRESS baselines): a category COCO lacks becomes
its measured stand-in class, or is not detected at all.

``perceive`` returns the Scene (an ordinary Scene read by the ordinary SimulatedScorer, so everything
downstream runs the code it runs on real perception) together with ``truth``, which detection is which
world object: for the harness that scores an episode and for the arm, which acts on the world, never
for the agent or the users.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from seeask.scene import Scene
from seeask.sim.bench.calibrated_labels import label_distribution
from seeask.sim.bench.confusions import category_confusion, closed_set_stand_ins, color_confusion
from seeask.sim.world.catalogue import CATALOGUE
from seeask.sim.world.tabletop import IMAGE_H, IMAGE_W, TABLE_X, TABLE_Y, TrueObject, World
from seeask.vocabulary import COLORS

HEIGHT_JITTER = 0.5  # a base's height (from depth) errs by this share of the planar position error
FALSE_POSITIVE_STREAM = 7919  # tags the random stream of spurious detections apart from the objects'
ID_STREAM = 104729  # tags the random stream of detection ids
ID_NUMBERS = 100  # detection ids are det-1 ... det-99, drawn without replacement
GHOST_CONFIDENCE = 0.5  # a spurious detection's labels come from a detector this often right


@dataclass(frozen=True)
class NoiseLevel:
    category_confusion: float  # P(top label is a wrong, similar category)
    color_confusion: float  # P(top colour is a wrong, similar colour)
    miss: float  # P(an object is not detected)
    false_positives: float  # expected spurious detections per scene
    box_jitter: float  # std of box corners, as a fraction of box size
    position_jitter: float  # std of 3D position, metres


NOISE_LEVELS: dict[str, NoiseLevel] = {
    "none": NoiseLevel(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    "low": NoiseLevel(0.05, 0.07, 0.01, 0.1, 0.02, 0.005),
    "paper": NoiseLevel(0.12, 0.17, 0.02, 0.3, 0.05, 0.01),
    "high": NoiseLevel(0.25, 0.32, 0.06, 0.8, 0.10, 0.02),
}


@dataclass(frozen=True)
class Perceived:
    """A perception draw: the Scene the robot sees, and which world object each detection is."""

    scene: Scene
    truth: dict[str, str | None]  # detection id -> world object id; None for a spurious detection

    @cached_property
    def _detection(self) -> dict[str, str]:
        return {world_id: det for det, world_id in self.truth.items() if world_id is not None}

    def detection_of(self, object_id: str) -> str | None:
        """The id of the detection of a world object; None when perception missed it."""
        return self._detection.get(object_id)

    def index_of(self, object_id: str) -> int | None:
        """Where a world object's detection is in ``scene.objects``; None when it was missed."""
        det = self.detection_of(object_id)
        return None if det is None else self.scene.ids.index(det)

    def in_world_ids(self) -> Scene:
        """The same detections named by the world objects they are (a spurious one keeps its id): what
        the simulated arm, which acts on the world, is given."""
        data = self.scene.to_dict()
        for obj in data["objects"]:
            obj["id"] = self.truth[obj["id"]] or obj["id"]
        return Scene.from_dict(data)


def perceive(
    world: World, noise: str | NoiseLevel = "paper", seed: int = 0, closed_vocabulary: bool = False
) -> Perceived:
    """What a robot with this perception would report for ``world`` (seeded, reproducible).

    Open and closed vocabularies get the same noise draw and the same ids for every object (each object
    has its own random streams): they differ only in which names the detector can report."""
    level = NOISE_LEVELS[noise] if isinstance(noise, str) else noise
    noisy = level != NOISE_LEVELS["none"]
    ghosts_rng = np.random.default_rng([world.seed, seed, len(world.objects), FALSE_POSITIVE_STREAM])
    ghosts = [
        _false_positive(ghosts_rng, world) for _ in range(int(ghosts_rng.poisson(level.false_positives)))
    ]
    ids = _detection_ids(
        np.random.default_rng([world.seed, seed, ID_STREAM]), len(world.objects) + len(ghosts)
    )
    reported: list[tuple[dict, str | None]] = []
    for i, obj in enumerate(world.objects):
        detection, missed = _detect(world, i, level, noisy, seed)
        detection["id"] = ids[i]
        if closed_vocabulary:
            detection["labels"] = _to_closed_set(detection["labels"])
        if not missed and detection["labels"]:
            reported.append((detection, obj.id))
    for ghost, det_id in zip(ghosts, ids[len(world.objects) :], strict=True):
        ghost["id"] = det_id
        if closed_vocabulary:
            ghost["labels"] = _to_closed_set(ghost["labels"])
        if ghost["labels"]:
            reported.append((ghost, None))
    if not reported:  # a detector that saw nothing still reports its best guess of the largest thing
        biggest = int(np.argmax([np.prod(o.category.size) for o in world.objects]))
        obj = world.objects[biggest]
        reported.append(
            ({"id": ids[biggest], "label": obj.category.name, "box": list(world.box(biggest))}, obj.id)
        )
    reported.sort(key=lambda pair: int(pair[0]["id"].removeprefix("det-")))
    scene = Scene.from_dict(
        {
            "image": {"width": IMAGE_W, "height": IMAGE_H},
            "objects": [{k: v for k, v in d.items() if v is not None} for d, _ in reported],
            "world_seed": world.seed,
            "noise": noise if isinstance(noise, str) else "custom",
        }
    )
    return Perceived(scene, {d["id"]: world_id for d, world_id in reported})


def _detection_ids(rng: np.random.Generator, n: int) -> list[str]:
    numbers = rng.choice(np.arange(1, max(ID_NUMBERS, 4 * n)), size=n, replace=False)
    return [f"det-{int(k)}" for k in numbers]


def _detect(world: World, i: int, level: NoiseLevel, noisy: bool, seed: int) -> tuple[dict, bool]:
    """One object's detection (without its id) and whether it was missed; each part of the draw has a
    stream of its own, so changing one rate leaves the others' draws as they were."""
    obj = world.objects[i]
    labels_rng, color_rng, geometry_rng = (
        np.random.default_rng(s) for s in np.random.SeedSequence([world.seed, seed, i]).spawn(3)
    )
    missed = geometry_rng.random() < level.miss
    box = _jitter_box(geometry_rng, world.box(i), level.box_jitter)
    position = [float(v + geometry_rng.normal(0, level.position_jitter)) for v in obj.position[:2]]
    position.append(float(obj.position[2] + geometry_rng.normal(0, HEIGHT_JITTER * level.position_jitter)))
    if noisy:
        names, rows = category_confusion()
        labels = label_distribution(
            labels_rng, names.index(obj.category.name), names, rows, level.category_confusion
        )
        colors = label_distribution(
            color_rng, COLORS.index(obj.color), COLORS, color_confusion(), level.color_confusion
        )
    else:
        labels, colors = {obj.category.name: 1.0}, {obj.color: 1.0}
    detection = {
        "labels": labels,
        "box": box,
        "position": [round(v, 4) for v in position],
        "attributes": {"color": colors},
        "score": round(float(geometry_rng.uniform(0.5, 1.0)), 3) if noisy else None,
    }
    return detection, missed


def _to_closed_set(labels: dict[str, float]) -> dict[str, float]:
    """The labels a COCO detector gives: each category as its stand-in class; {} when it knows none."""
    out: dict[str, float] = {}
    stand_ins = closed_set_stand_ins()
    for label, p in labels.items():
        coco = stand_ins[label]
        if coco is not None:
            out[coco] = out.get(coco, 0.0) + p
    total = sum(out.values())
    if total < 0.5:  # mostly not something COCO knows: the closed-set detector does not fire
        return {}
    return {k: round(v / total, 3) for k, v in out.items()}


def _jitter_box(rng, box, jitter) -> list[float]:
    x0, y0, x1, y1 = box
    w, h = x1 - x0, y1 - y0
    x0, x1 = sorted((x0 + rng.normal(0, jitter * w), x1 + rng.normal(0, jitter * w)))
    y0, y1 = sorted((y0 + rng.normal(0, jitter * h), y1 + rng.normal(0, jitter * h)))
    x0, y0 = max(0.0, x0), max(0.0, y0)
    x1, y1 = min(float(IMAGE_W), max(x1, x0 + 2)), min(float(IMAGE_H), max(y1, y0 + 2))
    return [round(x0, 1), round(y0, 1), round(x1, 1), round(y1, 1)]


def _false_positive(rng: np.random.Generator, world: World) -> dict:
    """A spurious detection (without its id): some catalogue object hallucinated on the table."""
    category = CATALOGUE[int(rng.integers(len(CATALOGUE)))]
    names, rows = category_confusion()
    labels = label_distribution(rng, names.index(category.name), names, rows, 1.0 - GHOST_CONFIDENCE)
    ghost = TrueObject(
        "ghost",
        category,
        str(rng.choice(category.colors)),
        (float(rng.uniform(*TABLE_X)), float(rng.uniform(*TABLE_Y)), 0.0),
        0.0,
    )
    return {
        "labels": labels,
        "box": [round(v, 1) for v in world.box_of(ghost)],
        "position": list(ghost.position),
        "attributes": {"color": ghost.color},
        "score": round(float(rng.uniform(0.3, 0.6)), 3),
    }
