"""One detection's object in depth: which of its box's pixels are the object, and where and how big it is.

A detector's box also holds the table and sometimes a neighbour. With a mask, the mask's pixels are the
object (eroded by a pixel, since edge pixels mix the object's depth with what lies behind). With a box
alone, the pixels standing above the table are cut into blobs wherever depth jumps between neighbouring
pixels (an object's silhouette against what lies behind it); the object is the blob that fills the box's
middle (each pixel weighted by how central it is, so a neighbour poking in at a side loses), joined by any
other blob standing over its footprint (a wine glass's bowl above its stem).

From the object's points in the table frame: the footprint centre is the middle of their robust x and y
ranges (the visible surface of a box or a cup spans its whole footprint even from an oblique camera,
where the centroid would lean towards the camera), the extent is those ranges and the height, the top
is the 99th percentile of heights, and the base is the surface seen around it (the table, or a tray it
stands on). A box with no valid depth is ``unknown``; one whose pixels all lie on the table is ``flat``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from seeask.robot.table_plane import TableFrame

MIN_PIXELS = 20
EDGE_JUMP_M = 0.03  # neighbouring pixels farther apart than this in 3D lie on different surfaces
PART_MARGIN_M = 0.01
PART_INSIDE = 0.8  # share of a blob's points over the object's footprint that makes it part of it
SURROUND_PX = 6  # wide enough to reach past the pixels a stereo camera loses at an edge
RANGE_PERCENTILES = (2.0, 98.0)
TOP_PERCENTILE = 99.0
SUPPORT_SHARE = 0.2  # a flat level holding this share of a blob's points is a support it stands on
TALLER_M = 0.02

DepthStatus = Literal["measured", "flat", "unknown"]


@dataclass(frozen=True)
class ObjectDepth:
    """What depth says of one detection; positions and sizes in metres, in the table frame."""

    status: DepthStatus
    pixels: int  # the object's pixels with depth
    points: np.ndarray | None = None  # (N, 3) the object's points, table frame
    position: np.ndarray | None = None  # footprint centre x, y and the height of its base
    extent: np.ndarray | None = None  # size along the table's x and y, and its height
    reason: str = ""  # why depth is unknown or flat

    @property
    def top(self) -> float:
        return float(self.position[2] + self.extent[2])

    @property
    def centre(self) -> np.ndarray:
        """The middle of its bounding box: footprint centre at half its height."""
        return self.position + np.array([0.0, 0.0, self.extent[2] / 2])


def measure(table_points: np.ndarray, box, table: TableFrame, mask: np.ndarray | None = None) -> ObjectDepth:
    """The object of one detection (see the module docstring) from (H, W, 3) table-frame points."""
    import cv2

    h, w = table_points.shape[:2]
    x0, y0 = max(int(np.floor(box[0])), 0), max(int(np.floor(box[1])), 0)
    x1, y1 = min(int(np.ceil(box[2])), w), min(int(np.ceil(box[3])), h)
    patch = table_points[y0:y1, x0:x1]
    valid = np.isfinite(patch[..., 2])
    region = valid if mask is None else valid & mask[y0:y1, x0:x1]
    if region.sum() < MIN_PIXELS:
        where = "box" if mask is None else "mask"
        return ObjectDepth(
            "unknown",
            int(region.sum()),
            reason=f"{int(region.sum())} of {region.size} pixels in its {where} have depth",
        )
    if mask is not None:
        inner = cv2.erode(region.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
        own = inner if inner.sum() >= MIN_PIXELS else region
    else:
        own = _central_blob(patch, valid & (patch[..., 2] > table.band))
        level = None if own is None else _support_level(patch[own][:, 2], table.band)
        if level is not None:  # the box caught the top of what it stands on (a tray): cut that away
            above = _central_blob(patch, valid & (patch[..., 2] > level + table.band))
            own = own if above is None else above
    if own is None:
        flat = patch[region]
        lo, hi = np.percentile(flat[:, :2], RANGE_PERCENTILES, axis=0)
        extent = np.array([*(hi - lo), max(0.0, float(np.percentile(flat[:, 2], TOP_PERCENTILE)))])
        return ObjectDepth(
            "flat",
            int(region.sum()),
            flat,
            np.array([*(lo + hi) / 2, 0.0]),
            extent,
            reason=f"nothing inside its box stands more than {table.band * 100:.1f} cm above the table",
        )
    points = patch[own]
    lo, hi = np.percentile(points[:, :2], RANGE_PERCENTILES, axis=0)
    top = float(np.percentile(points[:, 2], TOP_PERCENTILE))
    base = _base(patch, own, valid, points, table.band)
    position = np.array([*(lo + hi) / 2, base])
    return ObjectDepth(
        "measured", len(points), points, position, np.array([*(hi - lo), max(top - base, 0.0)])
    )


def _central_blob(patch: np.ndarray, solid: np.ndarray) -> np.ndarray | None:
    """The pixels of the blob filling the middle of the box, with the blobs standing over it."""
    import cv2

    jump_x = np.linalg.norm(np.diff(patch, axis=1), axis=-1) > EDGE_JUMP_M
    jump_y = np.linalg.norm(np.diff(patch, axis=0), axis=-1) > EDGE_JUMP_M
    edge = np.zeros(solid.shape, dtype=bool)
    edge[:, 1:] |= jump_x  # NaN differences compare False: a pixel beside a hole is no edge
    edge[1:, :] |= jump_y
    count, labels = cv2.connectedComponents((solid & ~edge).astype(np.uint8), connectivity=4)
    if count <= 1:
        return None
    sizes = np.bincount(labels.ravel(), minlength=count)
    h, w = solid.shape
    tent = np.outer(1.0 - np.abs(np.linspace(-1, 1, h)), 1.0 - np.abs(np.linspace(-1, 1, w))) + 1e-3
    weight = np.bincount(labels.ravel(), weights=tent.ravel(), minlength=count)
    weight[0] = 0.0
    weight[sizes < MIN_PIXELS] = 0.0
    best = int(np.argmax(weight))
    if weight[best] <= 0:
        return None
    own = labels == best
    xy = patch[own][:, :2]
    lo, hi = xy.min(axis=0) - PART_MARGIN_M, xy.max(axis=0) + PART_MARGIN_M
    for k in np.flatnonzero(sizes >= MIN_PIXELS):
        if k in (0, best):
            continue
        part = patch[labels == k][:, :2]
        if np.mean(np.all((part >= lo) & (part <= hi), axis=1)) > PART_INSIDE:
            own |= labels == k
    return own


def _support_level(heights: np.ndarray, band: float) -> float | None:
    """The height of a flat support joined to the object in depth (a tray under a mug, inside its box):
    a level above the table holding a good share of the blob, with the blob rising well above it."""
    level = float(np.percentile(heights, 2))
    on_level = np.mean(heights < level + band)
    if level > band and on_level > SUPPORT_SHARE and np.percentile(heights, 98) > level + TALLER_M:
        return level
    return None


def _base(patch: np.ndarray, own: np.ndarray, valid: np.ndarray, points: np.ndarray, band: float) -> float:
    """The height of what the object stands on: the surface seen just around it and below its lowest
    point (the table, a tray), else just under its lowest point; 0 when that is the table."""
    import cv2

    lowest = float(np.percentile(points[:, 2], 1))
    ring = cv2.dilate(own.astype(np.uint8), np.ones((3, 3), np.uint8), iterations=SURROUND_PX).astype(bool)
    around = patch[ring & ~own & valid][:, 2]
    around = around[around < lowest]
    base = float(np.median(around)) if len(around) >= MIN_PIXELS else lowest - band
    return 0.0 if base < band else base
