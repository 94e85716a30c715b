"""`seeask bench perception --any-object PATH`: is every thing on a rendered table boxed, whatever it is?

Issue 25's rendered-world check of class-agnostic perception. Two kinds of seeded world are rendered
(``seeask.sim.world.render``): the catalogue's tables (YCB meshes and shapes of known categories) and
tables of pybullet's ``random_urdfs`` (``seeask.sim.world.random_urdfs``: generated meshes that no part
of SeeAsk was tuned on). Each frame's exact depth goes through a consumer RGB-D camera's noise
(``seeask.sim.world.depth_noise.CONSUMER_DEPTH``, drawn from a stream seeded by the world) and the
photo and that depth go to ``Perceiver.perceive(image, depth=...)``, the packaged tier, so the things
found in depth alone count as they would on a robot.

"Any object" recall: a true object (its box is the box of its visible pixels) is found when a reported
box, whatever its label, overlaps it by IoU >= 0.5, one box to one object (greedy, best score first:
``photo_bench.matches``). The largest reported box's share of the image says whether a box covers the
table. Every missed object is described from the world's truth (never from perception): how many
pixels show, the shorter side of its box, its height, the share of its projected box that shows, its
distance from the camera and the best IoU any reported box reaches. Recall is also given per category
of the world's truth (the catalogue's categories; a random URDF world's meshes are all ``object``),
never per the detector's label.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from seeask.errors import SeeAskError
from seeask.perception.detector import _iou
from seeask.sim.bench.photo_bench import matches

WORLD_KINDS = ("catalogue", "random-urdfs")
DEPTHS = ("noisy", "exact", "none")
DEPTH_NOISE_STREAM = 2525  # tags the depth noise's random stream apart from the world's own
# what a missed object is, from the truth: the first flags that apply name why it was hard to see
FLAT_M = 0.02  # at most this high: barely rises above the table in depth
THIN_PX = 12  # the shorter side of its visible box at most this
OCCLUDED = 0.5  # at most this share of its projected box shows
FAR_M = 1.2  # at least this far from the camera (the table's far edge is 1.3 m away)


@dataclass(frozen=True)
class RenderedTable:
    """One rendered world as perception and the scorer see it."""

    kind: str
    seed: int
    rgb: np.ndarray
    depth: np.ndarray | None
    truth: np.ndarray  # (N, 4) boxes of the visible pixels
    described: list[dict]  # per true object: id, category, shape, visible pixels, height, shown, distance


def rendered_table(kind: str, seed: int, depth: str = "noisy") -> RenderedTable:
    """World ``seed`` of ``kind`` rendered, with its depth as ``depth`` says (noisy, exact or none)."""
    from seeask.sim.world.depth_noise import CONSUMER_DEPTH
    from seeask.sim.world.random_urdfs import generate_urdf_world
    from seeask.sim.world.render import render
    from seeask.sim.world.tabletop import FOCAL, generate_world

    world = generate_urdf_world(seed) if kind == "random-urdfs" else generate_world(seed)
    frame = render(world)
    image_depth = {
        "noisy": lambda: CONSUMER_DEPTH.apply(
            frame.depth, FOCAL, np.random.default_rng([seed, DEPTH_NOISE_STREAM])
        ),
        "exact": lambda: frame.depth,
        "none": lambda: None,
    }[depth]()
    boxes, described = [], []
    for obj in world.objects:
        mask = frame.masks[obj.id]
        if not mask.any():
            continue
        ys, xs = np.nonzero(mask)
        box = [xs.min(), ys.min(), xs.max() + 1, ys.max() + 1]
        x0, y0, x1, y1 = world.box_of(obj)
        shown = (box[2] - box[0]) * (box[3] - box[1]) / max((x1 - x0) * (y1 - y0), 1.0)
        centre = np.array(obj.position) + np.array([0.0, 0.0, obj.category.size[2] / 2])
        boxes.append(box)
        described.append(
            {
                "id": obj.id,
                "category": obj.category.name,
                "shape": obj.urdf.name if obj.urdf is not None else obj.category.name,
                "pixels": int(mask.sum()),
                "short_side_px": int(min(box[2] - box[0], box[3] - box[1])),
                "height_m": round(float(obj.category.size[2]), 3),
                "shown": round(float(min(shown, 1.0)), 2),
                "distance_m": round(float(np.linalg.norm(centre - world.camera.position)), 2),
            }
        )
    truth = np.array(boxes, float).reshape(-1, 4)
    return RenderedTable(kind, seed, frame.rgb, image_depth, truth, described)


def why_hard(obj: dict) -> list[str]:
    """Which of flat, thin, occluded and far a true object is (empty: none of them)."""
    flags = {
        "flat": obj["height_m"] <= FLAT_M,
        "thin": obj["short_side_px"] <= THIN_PX,
        "occluded": obj["shown"] <= OCCLUDED,
        "far": obj["distance_m"] >= FAR_M,
    }
    return [name for name, on in flags.items() if on]


def measure(seeds, kinds=WORLD_KINDS, depth: str = "noisy", perceiver=None) -> dict:
    """Any-object recall, the largest box's share and every miss, per kind of world (JSON-ready)."""
    from seeask.errors import ImageError
    from seeask.perception.pipeline import Perceiver
    from seeask.perception.tiers import PACKAGED

    if depth not in DEPTHS:
        raise SeeAskError(f"--depth must be one of {', '.join(DEPTHS)}, got {depth!r}")
    unknown = [k for k in kinds if k not in WORLD_KINDS]
    if unknown:
        raise SeeAskError(f"world kinds are {', '.join(WORLD_KINDS)}, not {', '.join(unknown)}")
    perceiver = perceiver or Perceiver()
    if perceiver.tier.name != PACKAGED:
        raise SeeAskError(f"this benchmark scores the packaged tier; {perceiver.tier.summary}")
    seeds = list(seeds)
    report = {"seeds": seeds, "depth": depth, "iou": 0.5, "kinds": {}}
    for kind in kinds:
        found = objects = reported = over_half = 0
        largest, misses, categories = 0.0, [], {}
        for seed in seeds:
            table = rendered_table(kind, seed, depth)
            try:
                scene = perceiver.perceive(table.rgb, depth=table.depth).scene.to_dict()["objects"]
            except ImageError:  # nothing found
                scene = []
            boxes = np.array([o["box"] for o in scene], float).reshape(-1, 4)
            scores = np.array([o["score"] for o in scene], float)
            share = (boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1]) / table.rgb[..., 0].size
            largest = max(largest, float(share.max(initial=0.0)))
            over_half += int((share > 0.5).sum())
            hits = matches(table.truth, boxes, scores)
            reported += len(boxes)
            objects, found = objects + len(hits), found + int((hits >= 0).sum())
            for obj, hit in zip(table.described, hits, strict=True):
                tally = categories.setdefault(obj["category"], [0, 0])
                tally[0], tally[1] = tally[0] + 1, tally[1] + int(hit >= 0)
            for i in np.flatnonzero(hits < 0):
                best = float(_iou(table.truth[i], boxes).max()) if len(boxes) else 0.0
                miss = {"seed": seed, **table.described[i], "best_iou": round(best, 2)}
                misses.append({**miss, "why": why_hard(miss)})
        report["kinds"][kind] = {
            "objects": objects,
            "found": found,
            "recall": found / objects if objects else None,
            "reported": reported,
            "precision": found / reported if reported else None,
            "largest_box_share": largest,
            "boxes_over_half": over_half,
            "misses": misses,
            "by_category": {  # from the truth's categories, not the labels perception gave
                name: {"objects": n, "found": f, "recall": f / n}
                for name, (n, f) in sorted(categories.items())
            },
        }
    total = [report["kinds"][k] for k in kinds]
    objects, found = sum(k["objects"] for k in total), sum(k["found"] for k in total)
    reported = sum(k["reported"] for k in total)
    report["all"] = {
        "objects": objects,
        "found": found,
        "recall": found / objects if objects else None,
        "reported": reported,
        "precision": found / reported if reported else None,
        "largest_box_share": max(k["largest_box_share"] for k in total),
        "boxes_over_half": sum(k["boxes_over_half"] for k in total),
    }
    return report


def markdown(report: dict) -> str:
    """The recall table and the misses by why they were hard to see."""
    lines = [
        "| worlds | objects | found | any-object recall | boxes | precision | largest box / image "
        "| boxes over half |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    rows = [(kind, report["kinds"][kind]) for kind in report["kinds"]] + [("**all**", report["all"])]
    for name, r in rows:
        recall, precision = ("-" if r[k] is None else f"{r[k]:.3f}" for k in ("recall", "precision"))
        lines.append(
            f"| {name} | {r['objects']} | {r['found']} | {recall} | {r['reported']} | {precision} "
            f"| {r['largest_box_share']:.2f} "
            f"| {r['boxes_over_half']} |"
        )
    lines += [
        "",
        "| worlds | missed | flat | thin | occluded | far | none of these | partly boxed (IoU 0.1-0.5) |",
    ]
    lines.append("|---|---:|---:|---:|---:|---:|---:|---:|")
    for kind, r in report["kinds"].items():
        m = r["misses"]
        counts = [sum(flag in x["why"] for x in m) for flag in ("flat", "thin", "occluded", "far")]
        plain = sum(not x["why"] for x in m)
        partly = sum(0.1 <= x["best_iou"] < 0.5 for x in m)
        lines.append(f"| {kind} | {len(m)} | {' | '.join(map(str, counts))} | {plain} | {partly} |")
    if "catalogue" in report["kinds"]:
        lines += ["", "| catalogue category | objects | found | any-object recall |", "|---|---:|---:|---:|"]
        for name, c in report["kinds"]["catalogue"]["by_category"].items():
            lines.append(f"| {name} | {c['objects']} | {c['found']} | {c['recall']:.3f} |")
    return "\n".join(lines)


def write_any_object(seeds: range, depth: str, path: Path, console) -> dict:
    """Measure on ``seeds``, write the JSON (with the command) to ``path`` and the tables beside it."""
    from seeask.app.bench.provenance import command_line
    from seeask.sim.bench.strict_json import write_json

    console.print(f"rendering and perceiving {len(seeds)} worlds of each kind (1-5 s each)")
    report = {"command": command_line(), **measure(seeds, depth=depth)}
    path.parent.mkdir(parents=True, exist_ok=True)
    write_json(path, report)
    table = markdown(report)
    path.with_suffix(".md").write_text(
        f"<!-- generated by `{report['command']}` -->\n{table}\n", encoding="utf-8"
    )
    console.print(table, markup=False)
    console.print(f"wrote {path} and {path.with_suffix('.md')}")
    return report
