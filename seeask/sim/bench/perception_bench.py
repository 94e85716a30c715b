"""How well the packaged tier sees rendered simulated worlds, where the truth is known.

* Detection: recall and precision at IoU 0.5 for the categories whose COCO name the detector knows
  (``Category.coco``); a detection counts when its name (its likeliest real label, ``spoken_name``) is
  that COCO name and it overlaps an unmatched true box of it by IoU >= 0.5 (greedy, best score first).
  Objects COCO has no name for are left out of both counts, and so are detections of classes absent
  from the catalogue's COCO names.
  "Boxed, any label" is the share of objects some detection overlaps by IoU >= 0.5 whatever its label.
* Colour: top-1 of the pixel colour distribution on the true visible box of every object with at least
  MIN_PIXELS visible pixels, per true colour (the colour the generator painted).
* Colour on real photos: the same top-1 on the hand-labelled objects of ``photos.LABELLED`` (photos
  that ship in packages, boxes drawn and colours named by a person); photos whose package is not
  installed are skipped and named.
* Time: seconds per 640x480 frame, detection and colours apart (``perception_seconds``).
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field

import numpy as np
from PIL import Image

from seeask.perception.centernet import PackagedDetector
from seeask.perception.detector import _iou
from seeask.perception.pixel_colors import color_distributions
from seeask.scene import spoken_name
from seeask.sim.world.catalogue import CATALOGUE
from seeask.vocabulary import COLORS

MIN_PIXELS = 150  # objects this hidden are not scored for colour (a person could not tell either)
IOU = 0.5


@dataclass
class Tally:
    detection: dict[str, Counter] = field(default_factory=dict)  # coco name -> tp, fn, fp
    colour: dict[str, Counter] = field(default_factory=dict)  # true colour -> right, total, named as X

    def count(self, table: dict[str, Counter], key: str, what: str) -> None:
        table.setdefault(key, Counter())[what] += 1

    def count_colour(self, true: str, named: str) -> None:
        self.count(self.colour, true, "total")
        self.count(self.colour, true, "right" if named == true else named)


def _frame(seed: int, style: str):
    from seeask.sim.world.render import render
    from seeask.sim.world.tabletop import generate_world

    world = generate_world(seed, style=style)
    frame = render(world)
    truth = []
    for obj in world.objects:
        mask = frame.masks[obj.id]
        if mask.any():
            ys, xs = np.nonzero(mask)
            box = np.array([xs.min(), ys.min(), xs.max() + 1, ys.max() + 1], float)
            truth.append((obj, box, int(mask.sum())))
    return frame.rgb, truth


def evaluate(seeds, style: str = "easy", detector: PackagedDetector | None = None) -> Tally:
    detector = detector or PackagedDetector()
    known = {c.coco for c in CATALOGUE if c.coco}
    tally = Tally()
    for seed in seeds:
        rgb, truth = _frame(seed, style)
        image = Image.fromarray(rgb)
        found = detector.detect(image)
        labels = [spoken_name(found.labels(k)) for k in range(len(found))]  # never the reserved unknown
        used = np.zeros(len(found), bool)
        for obj, box, _ in sorted(truth, key=lambda t: -t[2]):
            name = obj.category.coco
            if not name:
                continue
            if len(found) and _iou(box, found.boxes).max() >= IOU:
                tally.count(tally.detection, name, "located")
            candidates = [k for k in range(len(found)) if not used[k] and labels[k] == name]
            overlaps = _iou(box, found.boxes[candidates]) if candidates else np.zeros(0)
            if len(overlaps) and overlaps.max() >= IOU:
                used[candidates[int(np.argmax(overlaps))]] = True
                tally.count(tally.detection, name, "tp")
            else:
                tally.count(tally.detection, name, "fn")
        for k in np.flatnonzero(~used):
            if labels[k] in known:
                tally.count(tally.detection, labels[k], "fp")
        seen = [(obj, box) for obj, box, pixels in truth if pixels >= MIN_PIXELS]
        if seen:
            named = color_distributions(image, np.stack([b for _, b in seen])).argmax(axis=1)
            for (obj, _), c in zip(seen, named, strict=True):
                tally.count_colour(obj.color, COLORS[c])
    return tally


def photo_colours() -> tuple[Tally, list[str]]:
    """Colour top-1 on the hand-labelled real photos, and the photos skipped (package not installed)."""
    from seeask.perception.photos import LABELLED, photo

    tally, skipped = Tally(), []
    for name in dict.fromkeys(item.photo for item in LABELLED):
        try:
            pixels = photo(name)
        except ImportError:
            skipped.append(name)
            continue
        items = [item for item in LABELLED if item.photo == name]
        named = color_distributions(Image.fromarray(pixels), np.array([i.box for i in items], float))
        for item, c in zip(items, named.argmax(axis=1), strict=True):
            tally.count_colour(item.color, COLORS[c])
    return tally, skipped


def perception_seconds(repeats: int = 5, seed: int = 0) -> dict[str, float]:
    """Median seconds, over ``repeats`` runs after a warm-up, to perceive one rendered 640x480 frame:
    "detection" (the network and its decoding), "colours" (of the detected objects) and "total"."""
    rgb, _ = _frame(seed, "easy")
    image = Image.fromarray(rgb)
    detector = PackagedDetector()
    color_distributions(image, detector.detect(image).boxes)
    runs = []
    for _ in range(repeats):
        start = time.perf_counter()
        found = detector.detect(image)
        detected = time.perf_counter()
        color_distributions(image, found.boxes)
        runs.append((detected - start, time.perf_counter() - detected))
    detection, colours = (float(np.median(t)) for t in zip(*runs, strict=True))
    total = float(np.median([d + c for d, c in runs]))
    return {"detection": detection, "colours": colours, "total": total, "objects": len(found)}


def markdown(tally: Tally) -> str:
    """The detection and colour tables of docs/perception.md for rendered worlds."""
    lines = [
        "| COCO class | objects | recall | precision | boxed, any label |",
        "|---|---:|---:|---:|---:|",
    ]
    total = Counter()
    for name in sorted(tally.detection):
        c = tally.detection[name]
        total.update(c)
        lines.append(_detection_row(name, c))
    lines.append(_detection_row("**all**", total))
    return "\n".join(lines) + "\n\n" + colour_markdown(tally)


def colour_markdown(tally: Tally) -> str:
    """The colour table: top-1 by true colour."""
    lines = ["| true colour | objects | top-1 | most often named instead |", "|---|---:|---:|---|"]
    right = seen = 0
    for color in COLORS:
        c = tally.colour.get(color)
        if not c:
            continue
        right, seen = right + c["right"], seen + c["total"]
        wrong = [(n, k) for k, n in c.items() if k not in ("right", "total")]
        instead = max(wrong)[1] if wrong else "-"
        lines.append(f"| {color} | {c['total']} | {c['right'] / c['total']:.2f} | {instead} |")
    if seen:
        lines.append(f"| **all** | {seen} | {right / seen:.2f} | |")
    return "\n".join(lines)


def _detection_row(name: str, c: Counter) -> str:
    objects = c["tp"] + c["fn"]
    recall = f"{c['tp'] / objects:.2f}" if objects else "-"
    precision = f"{c['tp'] / (c['tp'] + c['fp']):.2f}" if c["tp"] + c["fp"] else "-"
    located = f"{c['located'] / objects:.2f}" if objects else "-"
    return f"| {name} | {objects} | {recall} | {precision} | {located} |"
