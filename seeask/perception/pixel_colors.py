"""Colour distributions over the 13 colour names read from an object's pixels, for the tier without CLIP.

For each box, the pixels a person looks at (``seeask.perception.object_pixels``: the object without the
table around it, the outside of a hollow thing without its inside, the lit part without its shadow) go
to CIELAB, where distances follow seen colour differences, and k-means finds the few dominant colours
with their shares. Each dominant colour is named softly from prototypes: P(name) falls off as a Gaussian
of the distance to the name's nearest prototype, with lightness weighted less than hue (shading darkens
a red cup's side; it does not make it brown as fast as a hue change would). The object's distribution is
the share-weighted mixture of its dominant colours' distributions, floored so no colour is ever
impossible.

Prototypes are for real photos, where light is not the renderer's: each name has, besides its
``COLOR_RGB`` prototype (what the renderer paints), the colours that people called by that name in the
XKCD colour survey (``matplotlib.colors.XKCD_COLORS``: "burnt orange", "brick red", "olive green"...),
for the seven hues of ``SURVEYED``; a survey name counts for the colour that ``color_weights`` gives at
least ``SURVEY_SHARE`` of it, so "blue green" counts for neither and "light blue", shaded towards white,
for neither either.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache

import numpy as np
from PIL import Image

from seeask.perception.object_pixels import HOLLOW, seen_pixels, to_lab
from seeask.vocabulary import COLOR_RGB, COLORS, color_weights

DOMINANT = 3  # dominant colours per object
LIGHTNESS_WEIGHT = 0.5  # ΔL counts this much against Δa, Δb
SIGMA = 14.0  # softness of the naming, in (weighted) CIELAB units
FLOOR = 1e-3  # every colour keeps at least this probability before renormalising
# survey names count for these colours only: the survey's browns ("sand brown", "mustard brown", "very
# light brown") reach into beige, yellow and orange, and pulled the dim oranges of real photos to brown
SURVEYED = ("red", "orange", "yellow", "green", "blue", "purple", "pink")
SURVEY_SHARE = 0.9  # a survey name counts for a colour that gets this much of it (not "light blue")


@cache
def _prototypes() -> tuple[np.ndarray, np.ndarray]:
    """(P, 3) CIELAB prototypes and (P,) the index in COLORS each names; made on first use (the survey
    comes from matplotlib, which importing the perception pipeline should not wait for)."""
    from matplotlib.colors import XKCD_COLORS, to_rgb

    rgb, names = [COLOR_RGB[c] for c in COLORS], list(range(len(COLORS)))
    for key, value in XKCD_COLORS.items():
        weights = color_weights(key.removeprefix("xkcd:"))
        color = max(weights, key=weights.get) if weights else None
        if color in SURVEYED and weights[color] >= SURVEY_SHARE:
            rgb.append(tuple(round(255 * v) for v in to_rgb(value)))
            names.append(COLORS.index(color))
    return to_lab(np.array(rgb, dtype=np.uint8)), np.array(names)


def name_distribution(lab: np.ndarray) -> np.ndarray:
    """(K, 13) soft colour names of K CIELAB colours."""
    prototypes, prototype_names = _prototypes()
    diff = lab[:, None, :] - prototypes[None]
    diff[..., 0] *= LIGHTNESS_WEIGHT
    distance = np.sum(diff**2, axis=-1)  # (K, P)
    nearest = np.full((len(lab), len(COLORS)), np.inf)
    np.minimum.at(nearest.T, prototype_names, distance.T)  # each name's nearest prototype
    logits = -nearest / (2 * SIGMA**2)
    p = np.exp(logits - logits.max(axis=1, keepdims=True))
    return p / p.sum(axis=1, keepdims=True)


def dominant_colors(lab: np.ndarray, k: int = DOMINANT) -> tuple[np.ndarray, np.ndarray]:
    """(k', 3) CIELAB centres of the dominant colours and their (k',) shares, by k-means."""
    import cv2

    k = min(k, len(lab))
    if k <= 1:
        return lab.mean(axis=0, keepdims=True), np.ones(1)
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 20, 0.5)
    cv2.setRNGSeed(0)
    _, labels, centres = cv2.kmeans(lab.astype(np.float32), k, None, criteria, 2, cv2.KMEANS_PP_CENTERS)
    shares = np.bincount(labels.ravel(), minlength=k) / len(labels)
    return centres.astype(float), shares


def color_distributions(
    image: Image.Image, boxes: np.ndarray, kinds: Sequence[str] | None = None
) -> np.ndarray:
    """(N, 13) P(colour name | object) over ``COLORS`` for each box of ``image``; ``kinds`` (what each
    object is, if known) says which are hollow (``object_pixels.HOLLOW``)."""
    pixels = np.asarray(image.convert("RGB"))
    out = np.empty((len(boxes), len(COLORS)))
    for n, box in enumerate(boxes):
        seen = seen_pixels(pixels, box, hollow=kinds is not None and kinds[n] in HOLLOW)
        if len(seen) == 0:
            out[n] = 1.0 / len(COLORS)
            continue
        centres, shares = dominant_colors(seen)
        p = shares @ name_distribution(centres) + FLOOR
        out[n] = p / p.sum()
    return out
