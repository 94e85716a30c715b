"""How well perception sees the hand-labelled tabletop photos (``seeask.perception.tabletop``).

A photo's result is what a perception reported for it: its boxes with their scores, the colour it named
for each box, and the colour it names on each hand-drawn box. The scores, per part of the split and
separately for the photos with depth and those without:

* class-agnostic recall and precision at IoU 0.5: a detection finds an object when their boxes overlap
  by IoU >= 0.5, whatever either is called (greedy, best score first, each box used once, as COCO
  matches); every reported box that finds nothing is a false positive, scenery included;
* COCO-style average precision (pycocotools, one category "object"): AP over IoU 0.50-0.95 and AP at
  0.5, from the same boxes ranked by their scores;
* colour top-1 where a person named one colour (not "multicolored" or "transparent"): the colour the
  scene gives each object that was found (what the robot would say of it), and the colour named on the
  hand-drawn box (the colour code alone, the box given).

Results are saved and read as JSON (``save_results``, ``load_results``) so that another checkout's
perception (the code before a change) is scored on the same labels by the same code.
"""

from __future__ import annotations

import contextlib
import io
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from seeask.errors import LabelsError
from seeask.perception.detector import _iou
from seeask.perception.tabletop import TabletopPhoto
from seeask.vocabulary import COLORS

IOU = 0.5
GROUPS = ("with depth", "RGB only")
ALL_BUT_CROWDED = "all but the most crowded photo"


@dataclass(frozen=True)
class PhotoResult:
    """What a perception reported for one photo."""

    photo: str
    boxes: np.ndarray  # (K, 4) x0 y0 x1 y1 pixels
    scores: np.ndarray  # (K,)
    colours: tuple[str, ...]  # the top colour of each reported box
    hand_colours: tuple[str, ...]  # the top colour named on each hand-drawn box, in the labels' order
    used_depth: bool = False


def matches(truth: np.ndarray, boxes: np.ndarray, scores: np.ndarray) -> np.ndarray:
    """(N,) the index of the detection that finds each true box, -1 for none (greedy, best score first)."""
    found = np.full(len(truth), -1)
    for k in np.argsort(-scores, kind="stable"):
        if not len(truth):
            break
        overlap = np.where(found < 0, _iou(boxes[k], truth), 0.0)
        if overlap.max() >= IOU:
            found[int(overlap.argmax())] = k
    return found


def coco_average_precision(
    photos: list[TabletopPhoto], results: dict[str, PhotoResult]
) -> tuple[float, float]:
    """(AP over IoU 0.50:0.95, AP at IoU 0.5), class-agnostic, by pycocotools' COCOeval."""
    from pycocotools.coco import COCO
    from pycocotools.cocoeval import COCOeval

    images, annotations, detections = [], [], []
    for i, photo in enumerate(photos, start=1):
        width, height = _size(photo)
        images.append({"id": i, "width": width, "height": height})
        for box in photo.boxes():
            annotations.append(_coco_box(box, i, len(annotations) + 1, area=True))
        result = results[photo.name]
        for box, score in zip(result.boxes, result.scores, strict=True):
            detections.append({**_coco_box(box, i), "score": float(score)})
    if not detections:
        return 0.0, 0.0
    with contextlib.redirect_stdout(io.StringIO()):  # pycocotools prints its progress
        truth = COCO()
        truth.dataset = {
            "images": images,
            "annotations": annotations,
            "categories": [{"id": 1, "name": "object"}],
        }
        truth.createIndex()
        evaluation = COCOeval(truth, truth.loadRes(detections), "bbox")
        evaluation.evaluate()
        evaluation.accumulate()
        evaluation.summarize()
    return float(evaluation.stats[0]), float(evaluation.stats[1])


def _coco_box(box, image_id: int, annotation_id: int | None = None, area: bool = False) -> dict:
    x0, y0, x1, y1 = (float(v) for v in box)
    out = {"image_id": image_id, "category_id": 1, "bbox": [x0, y0, x1 - x0, y1 - y0]}
    if annotation_id is not None:
        out["id"] = annotation_id
    if area:
        out.update(area=(x1 - x0) * (y1 - y0), iscrowd=0)
    return out


def _size(photo: TabletopPhoto) -> tuple[int, int]:
    from PIL import Image

    with Image.open(photo.file) as image:
        return image.size


def score(photos: list[TabletopPhoto], results: dict[str, PhotoResult]) -> dict:
    """The scores of ``results`` on ``photos`` (module docstring), overall, by group and per photo."""
    missing = [p.name for p in photos if p.name not in results]
    if missing:
        raise LabelsError(f"no result for photo(s) {', '.join(missing)}")
    per_photo = {p.name: _photo_counts(p, results[p.name]) for p in photos}
    groups = {"all": photos}
    crowded = max(photos, key=lambda p: len(p.objects))  # one photo of many things can carry a whole split
    if len(photos) > 1:
        groups[ALL_BUT_CROWDED] = [p for p in photos if p is not crowded]
    for group in GROUPS:
        groups[group] = [p for p in photos if (p.depth is not None) == (group == GROUPS[0])]
    out = {}
    for name, members in groups.items():
        if not members:
            continue
        counts = {key: sum(per_photo[p.name][key] for p in members) for key in per_photo[members[0].name]}
        ap, ap50 = coco_average_precision(members, results)
        out[name] = {
            **({"left_out": crowded.name} if name == ALL_BUT_CROWDED else {}),
            "photos": len(members),
            **_rates(counts),
            "photo_mean_recall": round(
                float(np.mean([per_photo[p.name]["found"] / per_photo[p.name]["objects"] for p in members])),
                3,
            ),
            "ap": round(ap, 3),
            "ap50": round(ap50, 3),
        }
    out["per_photo"] = {
        name: {**_rates(c), "depth": results[name].used_depth} for name, c in per_photo.items()
    }
    return out


def _photo_counts(photo: TabletopPhoto, result: PhotoResult) -> dict[str, int]:
    found = matches(photo.boxes(), result.boxes, result.scores)
    coloured = [k for k, o in enumerate(photo.objects) if o.color in COLORS]
    boxed = [k for k in coloured if found[k] >= 0]
    return {
        "objects": len(photo.objects),
        "found": int((found >= 0).sum()),
        "reported": len(result.boxes),
        "coloured": len(coloured),
        "hand_colour_right": sum(result.hand_colours[k] == photo.objects[k].color for k in coloured),
        "boxed_coloured": len(boxed),
        "scene_colour_right": sum(result.colours[found[k]] == photo.objects[k].color for k in boxed),
    }


def _rates(c: dict[str, int]) -> dict:
    def ratio(a: int, b: int) -> float | None:
        return round(a / b, 3) if b else None

    return {
        **c,
        "recall": ratio(c["found"], c["objects"]),
        "precision": ratio(c["found"], c["reported"]),
        "colour_top1_hand_box": ratio(c["hand_colour_right"], c["coloured"]),
        "colour_top1_scene": ratio(c["scene_colour_right"], c["boxed_coloured"]),
    }


def compare(
    photos: list[TabletopPhoto],
    before: dict[str, PhotoResult],
    after: dict[str, PhotoResult],
    draws: int = 4000,
    seed: int = 0,
) -> dict[str, dict[str, float]]:
    """after - before for recall, precision and the two colour top-1s, pooled over ``photos``, with a 95%
    interval from a paired bootstrap that resamples photos (the objects of one photo stand or fall
    together: the coins photo holds 24 of the reporting part's 56)."""
    pairs = {
        "recall": ("found", "objects"),
        "precision": ("found", "reported"),
        "colour_top1_scene": ("scene_colour_right", "boxed_coloured"),
        "colour_top1_hand_box": ("hand_colour_right", "coloured"),
    }
    counts = {
        side: np.array(
            [[_photo_counts(p, results[p.name])[k] for k in sum(pairs.values(), ())] for p in photos]
        )
        for side, results in (("before", before), ("after", after))
    }
    rng = np.random.default_rng(seed)
    picks = np.vstack([np.arange(len(photos)), rng.integers(0, len(photos), (draws, len(photos)))])
    out = {}
    for m, name in enumerate(pairs):
        rates = {}
        for side, c in counts.items():
            num, den = c[:, 2 * m][picks].sum(axis=1), c[:, 2 * m + 1][picks].sum(axis=1)
            rates[side] = num / np.maximum(den, 1)
        diff = rates["after"] - rates["before"]
        low, high = np.percentile(diff[1:], [2.5, 97.5])
        out[name] = {
            "before": round(float(rates["before"][0]), 3),
            "after": round(float(rates["after"][0]), 3),
            "difference": round(float(diff[0]), 3),
            "low": round(float(low), 3),
            "high": round(float(high), 3),
        }
    return out


def save_results(results: dict[str, PhotoResult], path: Path, about: str) -> None:
    """Write ``results`` as JSON, with a line saying which perception made them."""
    doc = {
        "about": about,
        "photos": {
            name: {
                "boxes": np.round(r.boxes, 2).tolist(),
                "scores": np.round(r.scores, 5).tolist(),
                "colours": list(r.colours),
                "hand_colours": list(r.hand_colours),
                "used_depth": r.used_depth,
            }
            for name, r in results.items()
        },
    }
    Path(path).write_text(json.dumps(doc, indent=1) + "\n")


def load_results(path: Path) -> dict[str, PhotoResult]:
    """Results written by ``save_results`` (or scripts/tabletop_results.py in another checkout)."""
    try:
        doc = json.loads(Path(path).read_text())
        return {
            name: PhotoResult(
                name,
                np.array(r["boxes"], float).reshape(-1, 4),
                np.array(r["scores"], float),
                tuple(r["colours"]),
                tuple(r["hand_colours"]),
                bool(r.get("used_depth", False)),
            )
            for name, r in doc["photos"].items()
        }
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise LabelsError(f"{Path(path).name}: not a results file of the tabletop photos ({exc})") from None


def perceive_photos(
    photos: list[TabletopPhoto], use_depth: bool = True, perceiver=None
) -> dict[str, PhotoResult]:
    """What this checkout's perception reports on each photo (with its relative depth, where it has one
    and ``use_depth``), and the colours it names on the hand-drawn boxes."""
    from PIL import Image

    from seeask.errors import ImageError
    from seeask.perception.pipeline import Perceiver
    from seeask.perception.pixel_colors import color_distributions

    perceiver = perceiver or Perceiver()
    results = {}
    for photo in photos:
        image = Image.open(photo.file).convert("RGB")
        depth = photo.relative_depth() if use_depth else None
        try:
            objects = perceiver.perceive(image, depth=depth).scene.to_dict()["objects"]
        except ImageError:  # nothing found
            objects = []
        named = color_distributions(image, photo.boxes()).argmax(axis=1)
        results[photo.name] = PhotoResult(
            photo.name,
            np.array([o["box"] for o in objects], float).reshape(-1, 4),
            np.array([o["score"] for o in objects], float),
            tuple(max(o["attributes"]["color"], key=o["attributes"]["color"].get) for o in objects),
            tuple(COLORS[c] for c in named),
            depth is not None,
        )
    return results


def panorama(photos: list[TabletopPhoto], height: int = 400):
    """Photos set side by side at one height (a panorama of several tables), and their boxes in it."""
    from PIL import Image

    images, boxes, x = [], [], 0
    for photo in photos:
        image = Image.open(photo.file).convert("RGB")
        scale = height / image.height
        images.append((image.resize((round(image.width * scale), height)), x))
        boxes.append(photo.boxes() * scale + [x, 0, x, 0])
        x += images[-1][0].width
    canvas = Image.new("RGB", (x, height))
    for image, x0 in images:
        canvas.paste(image, (x0, 0))
    return canvas, np.concatenate(boxes)


def close_up(photo: TabletopPhoto, k: int, cover: float):
    """A crop of ``photo`` round its object ``k`` in which that object covers ``cover`` of the frame (as
    a photo taken closer), and the object's box in it; None where the photo's edge leaves too little."""
    from PIL import Image

    image = Image.open(photo.file).convert("RGB")
    x0, y0, x1, y1 = photo.objects[k].box
    grow = np.sqrt(1 / cover)
    cx, cy, w, h = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) * grow, (y1 - y0) * grow
    left, top = int(max(0, cx - w / 2)), int(max(0, cy - h / 2))
    right, bottom = int(min(image.width, cx + w / 2)), int(min(image.height, cy + h / 2))
    if (x1 - x0) * (y1 - y0) < 0.5 * (right - left) * (bottom - top) or min(right - left, bottom - top) < 64:
        return None
    return image.crop((left, top, right, bottom)), np.array([x0 - left, y0 - top, x1 - left, y1 - top], float)


def derived_views(photos: list[TabletopPhoto], detector=None) -> dict:
    """Views cut or set together from ``photos`` (the tuning part): close-ups, where one object covers
    60% or 75% of the frame (boxed at IoU 0.5, or not), and panoramas of three or four photos side by
    side, seen whole and in squares (recall, and median seconds to detect)."""
    import time

    from seeask.perception.centernet import PackagedDetector

    detector = detector or PackagedDetector()
    found = total = 0
    for photo in photos:
        for k in range(len(photo.objects)):
            for cover in (0.6, 0.75):
                view = close_up(photo, k, cover)
                if view is None:
                    continue
                boxes = detector.detect(view[0]).boxes
                found += int(bool(len(boxes)) and bool(_iou(view[1], boxes).max() >= IOU))
                total += 1
    wide = {}
    groups = [photos[i : i + n] for n in (3, 4) for i in range(0, len(photos) - n + 1, n)]
    for name, looker in (("whole", PackagedDetector(detector.threshold, tiles=False)), ("squares", detector)):
        hits = objects = 0
        seconds = []
        for group in groups:
            image, truth = panorama(group)
            start = time.perf_counter()
            boxes = looker.detect(image).boxes
            seconds.append(time.perf_counter() - start)
            hits += sum(bool(len(boxes)) and bool(_iou(box, boxes).max() >= IOU) for box in truth)
            objects += len(truth)
        wide[name] = {"objects": objects, "found": hits, "median_s": round(float(np.median(seconds)), 3)}
    return {"close_ups": {"views": total, "found": found}, "panoramas": {"views": len(groups), **wide}}


def comparison_markdown(comparison: dict[str, dict[str, float]]) -> str:
    """The before/after table: pooled rates, their difference and its paired 95% interval."""
    lines = [
        "| measure | before | after | after - before | 95% interval (photos resampled) |",
        "|---|---:|---:|---:|---|",
    ]
    for name, c in comparison.items():
        lines.append(
            f"| {name.replace('_', ' ')} | {c['before']:.3f} | {c['after']:.3f} | {c['difference']:+.3f} | "
            f"[{c['low']:+.3f}, {c['high']:+.3f}] |"
        )
    return "\n".join(lines)


def markdown(scores: dict) -> str:
    """The tables of docs/perception.md: by group, then per photo."""
    lines = [
        "| photos | n | objects | reported | recall | precision | AP | AP50 | colour top-1 (scene) | "
        "colour top-1 (hand box) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for group in ("all", ALL_BUT_CROWDED, *GROUPS):
        if group in scores:
            s = scores[group]
            label = f"all but {s['left_out']}" if group == ALL_BUT_CROWDED else group
            lines.append(
                f"| {label} | {s['photos']} | {s['objects']} | {s['reported']} | {_cell(s['recall'])} | "
                f"{_cell(s['precision'])} | {s['ap']:.3f} | {s['ap50']:.3f} | "
                f"{_cell(s['colour_top1_scene'])} ({s['boxed_coloured']}) | "
                f"{_cell(s['colour_top1_hand_box'])} ({s['coloured']}) |"
            )
    lines += [
        "",
        "| photo | depth used | objects | found | reported | recall | precision |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for name, s in scores["per_photo"].items():
        lines.append(
            f"| {name} | {'yes' if s['depth'] else 'no'} | {s['objects']} | {s['found']} | {s['reported']} | "
            f"{_cell(s['recall'])} | {_cell(s['precision'])} |"
        )
    return "\n".join(lines)


def _cell(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f}"
