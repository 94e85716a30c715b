"""Which catalogue categories a real detector sees alike: the packaged COCO CenterNet on rendered worlds.

The simulated perception of the benchmark confuses a category with the ones this measurement says look
like it, so its confusions come from a vision network that is no part of the agent (not the agent's
MiniLM embedder, not its colour prototypes). How it is measured (``seeask bench perception
--confusions PATH``):

* Each seeded world is rendered (``seeask.sim.world.render``) and the packaged CenterNet runs on the
  frame once. For every object with at least MIN_PIXELS visible pixels, its *response* is the
  network's class heatmap, maximal over the cells of the middle half of its visible box, for each of
  the COCO classes that can stand on a table, normalised to sum to one: what the detector thinks is
  there, whatever it finally reports.
* A category's profile is the mean response of its objects. An object is *mistaken for* the category
  whose profile is nearest its response (Hellinger distance) among the categories other than its own,
  so every object counts once; ``mistaken_for[c]`` counts these per category. The share of objects
  whose nearest profile of all (their own left out of it) is their own is the top-1 of this
  nearest-profile reading, reported beside the counts.
* ``closed_set[c]``, for a category COCO has no name for: the household COCO class (one a catalogue
  category is called) with the strongest mean response, and how strong it is against the strongest
  response to the category of any class. A closed-set detector reports that class for it.

Untextured, tinted meshes fool the network's final labels (docs/perception.md), so what is taken from it
is the shape of its doubt, not its accuracy: how often a category is mistaken at all is the noise
level's, what it is mistaken for is this measurement's.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable

import numpy as np

from seeask.perception.centernet import COCO_CLASSES, NAME, STRIDE, TABLETOP, run_network
from seeask.sim.world.catalogue import CATALOGUE

MIN_PIXELS = 150  # objects this hidden are left out (as in the detection benchmark)
TABLETOP_CLASSES = tuple(c for c, kept in zip(COCO_CLASSES, TABLETOP, strict=True) if kept)
HOUSEHOLD = tuple(dict.fromkeys(c.coco for c in CATALOGUE if c.coco))  # classes a catalogue thing is called


def object_responses(seed: int, style: str) -> list[tuple[str, np.ndarray]]:
    """(category, response over TABLETOP_CLASSES) of every visible object of one rendered world."""
    from PIL import Image

    from seeask.sim.world.render import render
    from seeask.sim.world.tabletop import generate_world

    world = generate_world(seed, style=style)
    frame = render(world)
    out, letterbox = run_network(Image.fromarray(frame.rgb))
    heatmap = out["heatmap"][:, :, TABLETOP]
    rows = []
    for obj in world.objects:
        mask = frame.masks[obj.id]
        if mask.sum() < MIN_PIXELS:
            continue
        ys, xs = np.nonzero(mask)
        cx, cy = (xs.min() + xs.max() + 1) / 2, (ys.min() + ys.max() + 1) / 2
        w, h = xs.max() + 1 - xs.min(), ys.max() + 1 - ys.min()
        middle = np.array([[cx - w / 4, cy - h / 4, cx + w / 4, cy + h / 4]])
        x0, y0, x1, y1 = (middle * letterbox.scale + [letterbox.dx, letterbox.dy] * 2)[0] / STRIDE
        c0, r0 = int(x0), int(y0)
        cells = heatmap[r0 : max(int(np.ceil(y1)), r0 + 1), c0 : max(int(np.ceil(x1)), c0 + 1)]
        response = cells.reshape(-1, heatmap.shape[2]).max(axis=0)
        rows.append((obj.category.name, response / response.sum()))
    return rows


def _hellinger(p: np.ndarray, profiles: np.ndarray) -> np.ndarray:
    return np.sqrt(np.clip(1.0 - np.sqrt(p[None] * profiles).sum(axis=1), 0.0, None))


def confusions(responses: Iterable[tuple[str, np.ndarray]]) -> dict:
    """The counts of the module docstring from every object's (category, response)."""
    responses = list(responses)
    names = sorted({name for name, _ in responses})
    y = np.array([names.index(name) for name, _ in responses])
    p = np.stack([r for _, r in responses])
    sums = np.stack([p[y == k].sum(axis=0) for k in range(len(names))])
    counts = np.bincount(y, minlength=len(names)).astype(float)
    mistaken = {name: Counter() for name in names}
    right = 0
    for response, k in zip(p, y, strict=True):
        own = counts.copy()
        own[k] -= 1  # its own category's profile without it
        profiles = sums.copy()
        profiles[k] -= response
        profiles /= np.maximum(own, 1)[:, None]
        distance = _hellinger(response, profiles)
        distance[own == 0] = np.inf
        right += int(np.argmin(distance) == k)
        distance[k] = np.inf
        mistaken[names[k]][names[int(np.argmin(distance))]] += 1
    return {
        "objects": {name: int(n) for name, n in zip(names, counts, strict=True)},
        "nearest_profile_top1": round(right / len(y), 4),
        "mistaken_for": {name: dict(mistaken[name].most_common()) for name in names},
        "profiles": {name: (sums[k] / counts[k]).tolist() for k, name in enumerate(names)},
    }


def stand_ins(profiles: dict[str, list[float]]) -> dict[str, dict]:
    """For each category COCO has no name for: the household class it draws the strongest response of,
    and that response's share of its strongest of any class."""
    household = [TABLETOP_CLASSES.index(c) for c in HOUSEHOLD]
    out = {}
    for c in CATALOGUE:
        if c.coco is None:
            profile = np.asarray(profiles[c.name])
            best = household[int(np.argmax(profile[household]))]
            out[c.name] = {
                "coco": TABLETOP_CLASSES[best],
                "strength": round(float(profile[best] / profile.max()), 3),
            }
    return out


def measure(seeds: Iterable[int], style: str = "easy") -> dict:
    """Render and read every world of ``seeds``; the counts, and which worlds they came from."""
    seeds = list(seeds)
    report = confusions(row for seed in seeds for row in object_responses(seed, style))
    missing = [c.name for c in CATALOGUE if c.name not in report["objects"]]
    if missing:
        raise ValueError(f"no rendered object of {', '.join(missing)}: measure on more worlds")
    profiles = report.pop("profiles")
    return {
        "worlds": {"style": style, "seeds": [seeds[0], seeds[-1]], "count": len(seeds)},
        "detector": NAME,
        **report,
        "closed_set": stand_ins(profiles),
    }


def markdown(report: dict) -> str:
    """Per category: objects measured and the three categories it is most often mistaken for."""
    lines = ["| category | objects | most often mistaken for (share of its objects) |", "|---|---:|---|"]
    for name, row in report["mistaken_for"].items():
        n = report["objects"][name]
        top = ", ".join(f"{other} {count / n:.2f}" for other, count in list(row.items())[:3])
        lines.append(f"| {name} | {n} | {top} |")
    return "\n".join(lines)
