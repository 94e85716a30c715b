"""Objects that stand out from the table in depth, where no detection is: a thing the detector has no
class for still rises above the table it stands on.

1. The table is a plane, and a plane seen by a pinhole camera has an inverse depth that is affine in the
   pixel coordinates (1/z = a u + b v + c), whatever the camera's intrinsics. So the table is found in
   the depth image alone: RANSAC fits an affine inverse depth to the pixels outside every detection
   (the largest plane in view: the table, or the wall behind the things when the table is out of view or
   unread), then least squares refines it on its inliers. This holds for metres and for any depth that
   grows in proportion to distance; for disparity, which is inverse depth itself, it holds exactly.
2. A pixel stands out when it is nearer than the plane by more than the plane's own noise allows
   (``SPREAD`` robust deviations of the inliers, and at least ``MIN_RISE``, as a fraction of the
   plane's inverse depth). Steps in depth (``STEP``) separate things that touch in the image.
3. Gaps narrower than ``CLOSING`` are closed (a plant's leaves are one thing), and each connected part
   that stands out is an object unless it is a speck (under ``MIN_PIXELS`` of the image), covers more
   than ``MAX_AREA`` of it, or a detection already finds it (their boxes' IoU at least ``EXPLAINED``,
   the overlap at which a box finds an object). A part that a wrong box only half covers (one box
   round a mug and the can in front of it) is still an object of its own.

Depth is read at most ``SIDE`` pixels a side, for speed; boxes come back in the depth image's pixels.
"""

from __future__ import annotations

import numpy as np

from seeask.errors import ImageError
from seeask.perception.detector import _iou

SIDE = 160
DEPTH_SCORE = 0.06  # a thing found in depth alone: under the detector threshold, less sure than any
RANSAC_TRIES = 200
RANSAC_RISE = 0.02  # inlier band of a candidate plane, as a fraction of its inverse depth
RANSAC_SEED = 25
SPREAD = 4.0
MIN_RISE = 0.01
STEP = 0.03  # a relative change of depth between neighbouring pixels that separates two things
QUANTA = 2.5  # ... and a change of more than this many of the depth's smallest steps
MIN_PIXELS = 0.002
MAX_AREA = 0.5
EXPLAINED = 0.4  # a detection whose box overlaps a part this much (IoU) has found it
CLOSING = 5  # pixels (of SIDE): gaps this narrow inside a thing are closed
MIN_TABLE = 50  # pixels of table a plane needs


def stand_out(depth: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(M, 4) boxes (x0 y0 x1 y1, ``depth``'s pixels) of the things that stand out from the table and
    that none of ``boxes`` covers; ``depth`` grows with distance, NaN or 0 where there is no reading."""
    d = np.asarray(depth, dtype=float)
    if d.ndim != 2:
        raise ImageError(f"a depth image must be one channel, got shape {d.shape}")
    h, w = d.shape
    step = max(1, int(np.ceil(max(h, w) / SIDE)))
    small = d[::step, ::step]
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = np.where(np.isfinite(small) & (small > 0), 1.0 / small, np.nan)
    rows, cols = np.mgrid[0 : small.shape[0], 0 : small.shape[1]] * step
    boxes = np.asarray(boxes, float).reshape(-1, 4)
    table = np.isfinite(inverse) & ~_covered(boxes, small.shape, step)
    if table.sum() < MIN_TABLE:
        return np.zeros((0, 4))
    plane = _fit_plane(cols[table], rows[table], inverse[table])
    if plane is None:
        return np.zeros((0, 4))
    expected = plane[0] * cols + plane[1] * rows + plane[2]
    with np.errstate(invalid="ignore"):
        rise = (inverse - expected) / np.abs(expected)
    inliers = table & (np.abs(rise) < RANSAC_RISE)
    spread = 1.4826 * np.median(np.abs(rise[inliers] - np.median(rise[inliers])))
    threshold = max(MIN_RISE, SPREAD * spread)
    above = np.nan_to_num(rise, nan=-1.0) > threshold
    parts = _parts(_closed(above) & ~_steps(small), boxes, step, (h, w))
    found = np.array([_full_resolution(d, box, plane, threshold, step) for box in parts]).reshape(-1, 4)
    return found[[not _explained(box, boxes) for box in found]].reshape(-1, 4)


def _explained(box: np.ndarray, boxes: np.ndarray) -> bool:
    """True when a detection's box overlaps the part at ``EXPLAINED``: asked of the coarse part and again
    of its full-resolution box, which can come out tighter (a mug's body inside the mug's box)."""
    return bool(len(boxes)) and float(_iou(box, boxes).max()) >= EXPLAINED


def _full_resolution(depth: np.ndarray, box: np.ndarray, plane: np.ndarray, threshold: float, step: int):
    """The box of what rises above the plane around a part found at low resolution, in full pixels."""
    h, w = depth.shape
    x0, y0 = int(max(0, box[0] - step)), int(max(0, box[1] - step))
    x1, y1 = int(min(w, box[2] + step)), int(min(h, box[3] + step))
    rows, cols = np.mgrid[y0:y1, x0:x1]
    patch = depth[y0:y1, x0:x1]
    expected = plane[0] * cols + plane[1] * rows + plane[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        rise = (1.0 / patch - expected) / np.abs(expected)
    ys, xs = np.nonzero(np.nan_to_num(rise, nan=-1.0) > threshold)
    if not len(xs):
        return box
    return np.array([x0 + xs.min(), y0 + ys.min(), x0 + xs.max() + 1, y0 + ys.max() + 1], float)


def _closed(above: np.ndarray) -> np.ndarray:
    """``above`` with gaps narrower than CLOSING pixels filled: a plant's leaves are one thing."""
    import cv2

    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (CLOSING, CLOSING))
    return cv2.morphologyEx(above.astype(np.uint8), cv2.MORPH_CLOSE, kernel).astype(bool)


def _covered(boxes: np.ndarray, shape: tuple[int, int], step: int) -> np.ndarray:
    """(h, w) bool: the pixels of a depth image read every ``step`` that lie inside some box."""
    covered = np.zeros(shape, bool)
    for x0, y0, x1, y1 in boxes:
        covered[int(y0 // step) : int(np.ceil(y1 / step)), int(x0 // step) : int(np.ceil(x1 / step))] = True
    return covered


def _fit_plane(x: np.ndarray, y: np.ndarray, v: np.ndarray) -> np.ndarray | None:
    """(a, b, c) of the affine v = a x + b y + c with the most points within RANSAC_RISE, refined."""
    rng = np.random.default_rng(RANSAC_SEED)
    design = np.stack([x, y, np.ones_like(x)], axis=1).astype(float)
    best, best_count = None, 0
    for _ in range(RANSAC_TRIES):
        pick = rng.choice(len(v), 3, replace=False)
        try:
            candidate = np.linalg.solve(design[pick], v[pick])
        except np.linalg.LinAlgError:
            continue
        fitted = design @ candidate
        count = int((np.abs(v - fitted) < RANSAC_RISE * np.abs(fitted)).sum())
        if count > best_count:
            best, best_count = candidate, count
    if best is None:
        return None
    fitted = design @ best
    inliers = np.abs(v - fitted) < RANSAC_RISE * np.abs(fitted)
    return np.linalg.lstsq(design[inliers], v[inliers], rcond=None)[0]


def _steps(depth: np.ndarray) -> np.ndarray:
    """(h, w) bool: pixels where depth jumps to a neighbour with a reading by more than STEP of itself
    and more than QUANTA of the depth's own resolution (a palette picture's depth comes in steps)."""
    d = np.where(np.isfinite(depth) & (depth > 0), depth, np.nan)
    dy, dx = np.abs(np.diff(d, axis=0)), np.abs(np.diff(d, axis=1))
    changes = np.concatenate([dy[dy > 0], dx[dx > 0]])
    quantum = float(np.percentile(changes, 5)) if len(changes) else 0.0
    jump = np.zeros(d.shape, bool)
    with np.errstate(invalid="ignore"):
        dy = (dy > STEP * np.fmin(d[1:], d[:-1])) & (dy > QUANTA * quantum)
        dx = (dx > STEP * np.fmin(d[:, 1:], d[:, :-1])) & (dx > QUANTA * quantum)
    jump[1:] |= dy
    jump[:-1] |= dy
    jump[:, 1:] |= dx
    jump[:, :-1] |= dx
    return jump


def _parts(above: np.ndarray, boxes: np.ndarray, step: int, size: tuple[int, int]) -> np.ndarray:
    import cv2

    h, w = size
    count, _, stats, _ = cv2.connectedComponentsWithStats(above.astype(np.uint8), connectivity=8)
    out = []
    for k in range(1, count):
        x, y, bw, bh, pixels = stats[k]
        if pixels < MIN_PIXELS * above.size or bw * bh > MAX_AREA * above.size:
            continue
        box = np.array([x * step, y * step, min(w, (x + bw) * step), min(h, (y + bh) * step)], float)
        if _explained(box, boxes):
            continue
        out.append(box)
    return np.array(out, float).reshape(-1, 4)
