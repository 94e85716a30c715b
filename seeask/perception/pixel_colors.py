"""Colour distributions over the 13 colour names read from an object's pixels, for the tier without CLIP.

For each box: the object's pixels are separated from the table around it by GrabCut (opencv), seeded
with the box as the probable foreground and a margin around it as background; when GrabCut keeps too
little, the central part of the box stands in. The pixels go to CIELAB, where distances follow seen
colour differences, and k-means finds the few dominant colours with their shares. Each dominant colour
is named softly from prototypes: P(name) falls off as a Gaussian of the distance to the name's nearest
prototype, with lightness weighted less than hue (shading darkens a red cup's side; it does not make it
brown as fast as a hue change would). The object's distribution is the share-weighted mixture of its
dominant colours' distributions, floored so no colour is ever impossible.

Two things are for real photos, where light is not the renderer's:

* Shadows: the darkest ``SHADOW`` share of the object's pixels (its shaded side, the shadow it casts
  inside its box) is left out before k-means.
* Prototypes: each name has, besides its ``COLOR_RGB`` prototype (what the renderer paints), the colours
  that people called by that name in the XKCD colour survey (``matplotlib.colors.XKCD_COLORS``: "burnt
  orange", "brick red", "olive green"...), for the seven hues of ``SURVEYED``; a survey name counts for
  the colour that ``color_weights`` gives at least ``SURVEY_SHARE`` of it, so "blue green" counts for
  neither and "light blue", shaded towards white, for neither either.
"""

from __future__ import annotations

import numpy as np
from PIL import Image

from seeask.vocabulary import COLOR_RGB, COLORS, color_weights

SIDE = 72  # crops are shrunk to at most this many pixels a side before segmentation
MARGIN = 0.15  # background band around the box handed to GrabCut, as a fraction of the box side
GRABCUT_ROUNDS = 3
MIN_FOREGROUND = 0.08  # below this share of the box, GrabCut failed and the box centre stands in
CENTRE = 0.5  # the central fraction of the box used then
DOMINANT = 3  # dominant colours per object
LIGHTNESS_WEIGHT = 0.5  # ΔL counts this much against Δa, Δb
SIGMA = 14.0  # softness of the naming, in (weighted) CIELAB units
FLOOR = 1e-3  # every colour keeps at least this probability before renormalising
SHADOW = 0.3  # darkest share of an object's pixels left out as shadow
# survey names count for these colours only: the survey's browns ("sand brown", "mustard brown", "very
# light brown") reach into beige, yellow and orange, and pulled the dim oranges of real photos to brown
SURVEYED = ("red", "orange", "yellow", "green", "blue", "purple", "pink")
SURVEY_SHARE = 0.9  # a survey name counts for a colour that gets this much of it (not "light blue")


def _lab(rgb: np.ndarray) -> np.ndarray:
    """(..., 3) uint8 sRGB -> (..., 3) CIELAB (L 0-100)."""
    import cv2

    flat = rgb.reshape(-1, 1, 3).astype(np.float32) / 255.0
    return cv2.cvtColor(flat, cv2.COLOR_RGB2Lab).reshape(rgb.shape)


def _prototypes() -> tuple[np.ndarray, np.ndarray]:
    """(P, 3) CIELAB prototypes and (P,) the index in COLORS each names."""
    from matplotlib.colors import XKCD_COLORS, to_rgb

    rgb, names = [COLOR_RGB[c] for c in COLORS], list(range(len(COLORS)))
    for key, value in XKCD_COLORS.items():
        weights = color_weights(key.removeprefix("xkcd:"))
        color = max(weights, key=weights.get) if weights else None
        if color in SURVEYED and weights[color] >= SURVEY_SHARE:
            rgb.append(tuple(round(255 * v) for v in to_rgb(value)))
            names.append(COLORS.index(color))
    return _lab(np.array(rgb, dtype=np.uint8)), np.array(names)


PROTOTYPES, PROTOTYPE_NAMES = _prototypes()


def name_distribution(lab: np.ndarray) -> np.ndarray:
    """(K, 13) soft colour names of K CIELAB colours."""
    diff = lab[:, None, :] - PROTOTYPES[None]
    diff[..., 0] *= LIGHTNESS_WEIGHT
    distance = np.sum(diff**2, axis=-1)  # (K, P)
    nearest = np.full((len(lab), len(COLORS)), np.inf)
    np.minimum.at(nearest.T, PROTOTYPE_NAMES, distance.T)  # each name's nearest prototype
    logits = -nearest / (2 * SIGMA**2)
    p = np.exp(logits - logits.max(axis=1, keepdims=True))
    return p / p.sum(axis=1, keepdims=True)


def foreground(pixels: np.ndarray, box) -> np.ndarray:
    """The object's pixels ((M, 3) uint8) inside ``box`` of an (H, W, 3) image, the table left out."""
    import cv2

    h, w = pixels.shape[:2]
    x0, y0, x1, y1 = (float(v) for v in box)
    bw, bh = max(x1 - x0, 1.0), max(y1 - y0, 1.0)
    cx0, cy0 = int(max(0, x0 - MARGIN * bw)), int(max(0, y0 - MARGIN * bh))
    cx1, cy1 = int(min(w, np.ceil(x1 + MARGIN * bw))), int(min(h, np.ceil(y1 + MARGIN * bh)))
    crop = pixels[cy0:cy1, cx0:cx1]
    scale = min(1.0, SIDE / max(crop.shape[:2]))
    small = cv2.resize(crop, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA) if scale < 1 else crop
    sh, sw = small.shape[:2]
    rx0, ry0 = int((x0 - cx0) * scale), int((y0 - cy0) * scale)
    rx1, ry1 = max(rx0 + 1, int((x1 - cx0) * scale)), max(ry0 + 1, int((y1 - cy0) * scale))
    inside = np.zeros((sh, sw), bool)
    inside[ry0:ry1, rx0:rx1] = True
    mask = np.full((sh, sw), cv2.GC_BGD, np.uint8)
    mask[inside] = cv2.GC_PR_FGD
    picked = np.zeros((sh, sw), bool)
    if inside.sum() >= 16 and (~inside).any():
        try:
            cv2.grabCut(
                np.ascontiguousarray(small[:, :, ::-1]), mask, None, np.zeros((1, 65)), np.zeros((1, 65)),
                GRABCUT_ROUNDS, cv2.GC_INIT_WITH_MASK,
            )  # fmt: skip
            picked = np.isin(mask, (cv2.GC_FGD, cv2.GC_PR_FGD)) & inside
        except cv2.error:
            picked[:] = False
    if picked.sum() < MIN_FOREGROUND * inside.sum():
        picked[:] = False
        mx, my = (rx1 - rx0) * (1 - CENTRE) / 2, (ry1 - ry0) * (1 - CENTRE) / 2
        picked[
            int(ry0 + my) : max(int(ry1 - my), int(ry0 + my) + 1),
            int(rx0 + mx) : max(int(rx1 - mx), int(rx0 + mx) + 1),
        ] = True
    return small[picked]


def dominant_colors(lab: np.ndarray, k: int = DOMINANT) -> tuple[np.ndarray, np.ndarray]:
    """(k', 3) CIELAB centres of the dominant colours and their (k',) shares, by k-means, shadows left out."""
    import cv2

    if len(lab) > 4 * k:  # enough pixels to spare the shaded ones
        lab = lab[lab[:, 0] >= np.quantile(lab[:, 0], SHADOW)]
    k = min(k, len(lab))
    if k <= 1:
        return lab.mean(axis=0, keepdims=True), np.ones(1)
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 20, 0.5)
    cv2.setRNGSeed(0)
    _, labels, centres = cv2.kmeans(lab.astype(np.float32), k, None, criteria, 2, cv2.KMEANS_PP_CENTERS)
    shares = np.bincount(labels.ravel(), minlength=k) / len(labels)
    return centres.astype(float), shares


def color_distributions(image: Image.Image, boxes: np.ndarray) -> np.ndarray:
    """(N, 13) P(colour name | object) over ``COLORS`` for each box of ``image``."""
    pixels = np.asarray(image.convert("RGB"))
    out = np.empty((len(boxes), len(COLORS)))
    for n, box in enumerate(boxes):
        fg = foreground(pixels, box)
        if len(fg) == 0:
            out[n] = 1.0 / len(COLORS)
            continue
        centres, shares = dominant_colors(_lab(fg.reshape(-1, 1, 3)).reshape(-1, 3))
        p = shares @ name_distribution(centres) + FLOOR
        out[n] = p / p.sum()
    return out
