"""Which pixels of a box a person looks at when naming the object's colour.

1. The object, not the table: GrabCut (opencv) separates the object from what is around it, seeded with
   the box as the probable foreground and a margin around it as background; when GrabCut keeps too
   little, the central part of the box stands in.
2. Its outer surface, not its hollow inside: a cup, mug or bowl (``HOLLOW``) seen from above shows its
   inside through its opening (the coffee photo's cup: white glaze and crema inside a dark-red cup), and
   a person names the outside. The opening is an ellipse as wide as the box with its top on the box's
   top; its height depends on how steeply the camera looks down, so it is the height whose lower arc
   runs along the strongest edge in the crop (the rim against the outer wall). What lies inside the
   ellipse, short of a band at its outline (the rim), is left out.
3. Lit, not shaded: a shaded side or the shadow an object casts inside its box is a darker mode of the
   lightness histogram. The histogram is split in two by Otsu's threshold; the darker part is dropped
   when it is the smaller part and clearly darker (``SHADOW_GAP``), and kept otherwise, so a dark object
   (a black lid, a dark-red cup), whose dark pixels are most of it, keeps them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SIDE = 96  # crops are shrunk to at most this many pixels a side before segmentation (a pencil stays 2 wide)
MARGIN = 0.15  # background band around the box handed to GrabCut, as a fraction of the box side
GRABCUT_ROUNDS = 3
MIN_FOREGROUND = 0.08  # below this share of the box, GrabCut failed and the box centre stands in
CENTRE = 0.5  # the central fraction of the box used then
HOLLOW = frozenset({"cup", "mug", "bowl", "pot"})  # open at the top and as wide there as anywhere
TRUST_SEGMENT = 0.5  # GrabCut's object outlines the outer surface when it holds this much of it
RIM = 0.1  # the band inside the opening's outline that is the rim, as a fraction of its half-axes
ARC_DEGREES = (25, 155)  # the part of the opening's lower arc that is searched for the rim's edge
SHADOW_GAP = 10.0  # CIELAB lightness by which a shadow mode is darker than the lit one
SHADOW_SHARE = 0.5  # a darker mode at least this large is the object's own colour, not its shadow


@dataclass(frozen=True)
class Crop:
    """A box's surroundings, shrunk to at most SIDE a side: the pixels, the box in them, the object."""

    pixels: np.ndarray  # (h, w, 3) uint8 RGB
    box: tuple[int, int, int, int]  # x0, y0, x1, y1 in the crop
    picked: np.ndarray  # (h, w) bool: the object's pixels


def segment(pixels: np.ndarray, box) -> Crop:
    """The object inside ``box`` of an (H, W, 3) image, separated from the table (step 1)."""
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
    return Crop(small, (rx0, ry0, rx1, ry1), picked)


def outer_surface(crop: Crop, lab: np.ndarray) -> np.ndarray:
    """(h, w) bool: the rim and the outer wall of a hollow object seen from above (step 2)."""
    import cv2

    x0, y0, x1, y1 = crop.box
    a, cx = (x1 - x0) / 2, (x0 + x1) / 2
    h, w = crop.picked.shape
    if a < 2 or y1 - y0 < 4:
        return crop.picked
    gradient = np.hypot(*(cv2.Sobel(lab, cv2.CV_32F, dx, 1 - dx, ksize=3) for dx in (0, 1)))
    edges = np.sqrt((gradient**2).sum(axis=2))
    theta = np.radians(np.arange(*ARC_DEGREES, 5))
    heights = np.arange(2, min(2 * a, y1 - y0) + 1)  # the opening's height, at most a circle's
    b = heights[:, None] / 2
    xs = np.clip(np.rint(cx + a * np.cos(theta))[None].repeat(len(b), 0), 0, w - 1).astype(int)
    ys = np.clip(np.rint(y0 + b + b * np.sin(theta)), 0, h - 1).astype(int)
    b = float(b[int(edges[ys, xs].mean(axis=1).argmax()), 0])
    rows, cols = np.mgrid[0:h, 0:w]
    u = ((cols + 0.5 - cx) / a) ** 2
    rim = u + ((rows + 0.5 - (y0 + b)) / b) ** 2
    opening = rim < (1 - RIM) ** 2
    # below the opening's lower arc and above the base's (an ellipse as wide, seen at the same angle)
    depth = np.sqrt(np.clip(1 - u, 0, None)) * b
    wall = (u < 1) & (rows + 0.5 > y0 + b + depth) & (rows + 0.5 < y1 - b + depth)
    outer = ((rim < 1) & ~opening) | wall
    # where GrabCut found the wall, its outline is the better one (a handle, the table by the base)
    return outer & crop.picked if (outer & crop.picked).sum() >= TRUST_SEGMENT * outer.sum() else outer


def lit(lightness: np.ndarray) -> np.ndarray:
    """(M,) bool: the pixels that are not the object's shadow, by its lightness histogram (step 3)."""
    import cv2

    if len(lightness) < 8 or np.ptp(lightness) < SHADOW_GAP:
        return np.ones(len(lightness), bool)
    levels = np.round(lightness * 2.55).clip(0, 255).astype(np.uint8).reshape(-1, 1)
    threshold, _ = cv2.threshold(levels, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    dark = levels[:, 0] <= threshold
    if not dark.any() or dark.all():
        return np.ones(len(lightness), bool)
    gap = lightness[~dark].mean() - lightness[dark].mean()
    return ~dark if dark.mean() < SHADOW_SHARE and gap >= SHADOW_GAP else np.ones(len(lightness), bool)


def to_lab(rgb: np.ndarray) -> np.ndarray:
    """(..., 3) uint8 sRGB -> (..., 3) float32 CIELAB (L 0-100)."""
    import cv2

    flat = rgb.reshape(-1, 1, 3).astype(np.float32) / 255.0
    return cv2.cvtColor(flat, cv2.COLOR_RGB2Lab).reshape(rgb.shape)


def seen_pixels(pixels: np.ndarray, box, hollow: bool = False) -> np.ndarray:
    """(M, 3) CIELAB of the pixels a person names the object's colour from (steps 1-3)."""
    crop = segment(pixels, box)
    lab = to_lab(crop.pixels)
    chosen = lab[outer_surface(crop, lab) if hollow else crop.picked]
    return chosen[lit(chosen[:, 0])]
