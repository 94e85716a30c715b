"""What simulated perception mistakes a category or a colour for, from sources that are not the agent.

* Categories: the packaged COCO CenterNet's measured confusions on rendered worlds
  (``data/category_confusions.json``, written by the command it names; ``detector_confusions`` says
  how). P(j | i mistaken) is the share of i's rendered objects whose detector response lies nearest
  j's, with one object's worth (SMOOTHING) spread evenly over the other categories, so what the
  measurement never saw stays possible but rare.
* Colours: the XKCD colour survey's colour for each of the 13 colour names (the colour over 200,000
  people gave the name; ``matplotlib.colors.XKCD_COLORS``), in CIELAB, where distances follow seen
  differences: P(j | i mistaken) is proportional to exp(-ΔE(i, j) / COLOR_SPREAD).
* Closed-set stand-ins: a category COCO has no name for is reported by a closed-set detector as the
  household COCO class the measured detector responds to most for it, when that response is at least
  STAND_IN of its strongest; otherwise the closed-set detector does not report it.

Neither the agent's MiniLM embedder nor its colour prototypes take part.
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np

from seeask.sim.world.catalogue import CATALOGUE
from seeask.vocabulary import COLORS

DATA = Path(__file__).parent / "data" / "category_confusions.json"
SMOOTHING = 1.0  # objects' worth of confusion spread evenly over the categories never seen mistaken for
COLOR_SPREAD = 20.0  # CIELAB ΔE: a colour this much further off is mistaken e times less often
STAND_IN = 0.5  # share of the strongest response a household class needs to stand in for a category
SURVEY_NAME = {"gray": "grey"}  # the survey spells it this way


@lru_cache(maxsize=1)
def measured() -> dict:
    """The committed measurement (counts, the worlds and the command that made them)."""
    return json.loads(DATA.read_text(encoding="utf-8"))


@lru_cache(maxsize=1)
def category_confusion() -> tuple[tuple[str, ...], np.ndarray]:
    """Catalogue names and P(reported j | true i, mistaken) as rows, zero on the diagonal."""
    names = tuple(c.name for c in CATALOGUE)
    counts = np.zeros((len(names), len(names)))
    for true, row in measured()["mistaken_for"].items():
        for other, n in row.items():
            counts[names.index(true), names.index(other)] = n
    counts += SMOOTHING / (len(names) - 1)
    np.fill_diagonal(counts, 0.0)
    return names, counts / counts.sum(axis=1, keepdims=True)


def _lab(rgb: np.ndarray) -> np.ndarray:
    """(N, 3) sRGB in [0, 1] -> CIELAB (L 0-100), D65."""
    import cv2

    return cv2.cvtColor(rgb.astype(np.float32).reshape(-1, 1, 3), cv2.COLOR_RGB2Lab).reshape(-1, 3)


@lru_cache(maxsize=1)
def color_distances() -> np.ndarray:
    """ΔE (CIE 1976) between the survey colours of every two of the 13 colour names."""
    from matplotlib.colors import XKCD_COLORS, to_rgb

    rgb = np.array([to_rgb(XKCD_COLORS[f"xkcd:{SURVEY_NAME.get(c, c)}"]) for c in COLORS])
    lab = _lab(rgb).astype(float)
    return np.linalg.norm(lab[:, None] - lab[None], axis=-1)


@lru_cache(maxsize=1)
def color_confusion() -> np.ndarray:
    """P(reported j | true i, mistaken) over COLORS, zero on the diagonal."""
    weights = np.exp(-color_distances() / COLOR_SPREAD)
    np.fill_diagonal(weights, 0.0)
    return weights / weights.sum(axis=1, keepdims=True)


@lru_cache(maxsize=1)
def closed_set_stand_ins() -> dict[str, str | None]:
    """Category -> the COCO class a closed-set detector reports for it, or None when it misses it."""
    closed = measured()["closed_set"]
    out: dict[str, str | None] = {}
    for c in CATALOGUE:
        if c.coco is not None:
            out[c.name] = c.coco
        else:
            out[c.name] = closed[c.name]["coco"] if closed[c.name]["strength"] >= STAND_IN else None
    return out
