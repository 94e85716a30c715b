"""Scene understanding (paper, Section IV-A): the concepts every object has, as numpy arrays.

* colour: a categorical distribution over the 13 colours and yes/no probabilities, both from the scorer;
* location: a soft 3x3 grid, the IoU of the object's box with each cell, normalised over cells;
* relations: left / right / front / behind from the shortest vector between footprints,
  Rel = max(v . e, 0) normalised over the four directions, plus the paper's "itself" slot (1 when x is y);
  and a proximity score for "next to" (beyond the paper), decaying with the gap between footprints.

Footprints are 3D positions on the table plane when every object has one, else image boxes (a top-down
reading of the image). All spatial words are from the viewer's side: the robot's (the camera's) by
default, the user's (across the table, so left and right, front and back swap) when configured.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from seeask.perception.scorer import Scorer
from seeask.scene import Scene
from seeask.vocabulary import COLORS, ITSELF, REGIONS, RELATIONS

Viewpoint = Literal["robot", "user"]


@dataclass(frozen=True)
class SceneConcepts:
    """Concept arrays of one scene, indexed like ``scene.objects``."""

    color: np.ndarray  # (N, 13) P(colour | object), rows sum to 1
    color_yes: np.ndarray  # (N, 13) P("yes" to "is it <colour>?" | object)
    cells: np.ndarray  # (N, 3, 3) soft grid location, rows back->front, columns left->right
    regions: np.ndarray  # (N, R) P(object in region) for the regions of vocabulary.REGIONS
    relation: np.ndarray  # (N, N, 5) relation[x, y, d] = P(x is RELATIONS[d] of y); d = ITSELF when x is y
    near: np.ndarray  # (N, N) closeness of x to y in (0, 1], 0 on the diagonal
    planar: np.ndarray  # (N, 2) viewer-frame coordinates: [0] grows to the right, [1] grows away
    area: np.ndarray  # (N,) box area in pixels, for "biggest" / "smallest"

    @property
    def n(self) -> int:
        return len(self.area)


def extract_concepts(scene: Scene, scorer: Scorer, viewpoint: Viewpoint = "robot") -> SceneConcepts:
    """All concepts of ``scene`` as seen from ``viewpoint``."""
    if viewpoint not in ("robot", "user"):
        raise ValueError(f"viewpoint must be 'robot' or 'user', got {viewpoint!r}")
    flip = viewpoint == "user"
    cells = grid_cells(scene.boxes, scene.image_size)
    if flip:
        cells = cells[:, ::-1, ::-1]
    lo, hi = footprints(scene, flip)
    relation, near = relations(lo, hi)
    return SceneConcepts(
        color=scorer.attribute_distribution("color", COLORS),
        color_yes=scorer.attribute_yes("color", COLORS),
        cells=cells,
        regions=region_probabilities(cells),
        relation=relation,
        near=near,
        planar=(lo + hi) / 2,
        area=(scene.boxes[:, 2] - scene.boxes[:, 0]) * (scene.boxes[:, 3] - scene.boxes[:, 1]),
    )


def grid_cells(boxes: np.ndarray, image_size: tuple[float, float]) -> np.ndarray:
    """(N, 3, 3) IoU of each box with each image cell, normalised to sum to 1 over the cells."""
    width, height = image_size
    xs = np.linspace(0, width, 4)
    ys = np.linspace(0, height, 4)
    x0, y0, x1, y1 = (boxes[:, i, None, None] for i in range(4))
    cx0, cx1 = xs[None, None, :-1], xs[None, None, 1:]
    cy0, cy1 = ys[None, :-1, None], ys[None, 1:, None]
    inter = np.clip(np.minimum(x1, cx1) - np.maximum(x0, cx0), 0, None) * np.clip(
        np.minimum(y1, cy1) - np.maximum(y0, cy0), 0, None
    )
    union = (x1 - x0) * (y1 - y0) + (cx1 - cx0) * (cy1 - cy0) - inter
    iou = inter / union
    total = iou.sum(axis=(1, 2), keepdims=True)
    # A box entirely outside the image frame (allowed when boxes define the frame) sits in its nearest cell.
    nearest = _nearest_cell(boxes, xs, ys)
    return np.where(total > 0, iou / np.where(total > 0, total, 1), nearest)


def _nearest_cell(boxes: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    cx = (boxes[:, 0] + boxes[:, 2]) / 2
    cy = (boxes[:, 1] + boxes[:, 3]) / 2
    col = np.clip(np.searchsorted(xs, cx) - 1, 0, 2)
    row = np.clip(np.searchsorted(ys, cy) - 1, 0, 2)
    onehot = np.zeros((len(boxes), 3, 3))
    onehot[np.arange(len(boxes)), row, col] = 1.0
    return onehot


def region_probabilities(cells: np.ndarray) -> np.ndarray:
    """(N, R) probability of lying in each named region: the cell distribution summed over it."""
    masks = np.zeros((len(REGIONS), 3, 3))
    for r, (_, covered) in enumerate(REGIONS.values()):
        for row, col in covered:
            masks[r, row, col] = 1.0
    return np.einsum("nij,rij->nr", cells, masks)


def footprints(scene: Scene, flip: bool) -> tuple[np.ndarray, np.ndarray]:
    """(N, 2) low and high corners of each object's footprint in the viewer frame.

    With 3D positions the footprint is the point (x right, y away from the robot); otherwise it is the
    image box, with image-down read as towards the viewer.
    """
    if scene.has_positions:
        points = np.array([obj.position[:2] for obj in scene.objects], dtype=float)
        lo, hi = points, points.copy()
    else:
        b = scene.boxes
        lo = np.stack([b[:, 0], -b[:, 3]], axis=1)
        hi = np.stack([b[:, 2], -b[:, 1]], axis=1)
    if flip:
        lo, hi = -hi, -lo
    return lo, hi


def relations(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Direction relations (N, N, 5) and closeness (N, N) from footprint rectangles.

    v[x, y] is the shortest vector from y's footprint to x's; where footprints overlap it is the
    vector between their centres instead.
    """
    n = len(lo)
    gap = np.where(
        lo[:, None, :] > hi[None, :, :],
        lo[:, None, :] - hi[None, :, :],
        np.where(hi[:, None, :] < lo[None, :, :], hi[:, None, :] - lo[None, :, :], 0.0),
    )  # (N, N, 2)
    centre = (lo + hi) / 2
    between_centres = centre[:, None, :] - centre[None, :, :]
    overlapping = np.all(gap == 0, axis=-1, keepdims=True)
    v = np.where(overlapping, between_centres, gap)

    directed = np.stack(
        [
            np.maximum(-v[..., 0], 0),
            np.maximum(v[..., 0], 0),
            np.maximum(-v[..., 1], 0),
            np.maximum(v[..., 1], 0),
        ],
        axis=-1,
    )
    total = directed.sum(axis=-1, keepdims=True)
    directed = np.where(total > 0, directed / np.where(total > 0, total, 1), 1.0 / len(RELATIONS))
    relation = np.zeros((n, n, len(RELATIONS) + 1))
    relation[..., : len(RELATIONS)] = directed
    eye = np.eye(n, dtype=bool)
    relation[eye] = 0.0
    relation[eye, ITSELF] = 1.0

    distance = np.linalg.norm(np.where(overlapping, 0.0, gap), axis=-1)
    centre_distance = np.linalg.norm(between_centres, axis=-1) + np.where(eye, np.inf, 0.0)
    scale = float(np.median(centre_distance.min(axis=1))) if n > 1 else 1.0
    near = np.exp(-distance / max(scale, 1e-9))
    near[eye] = 0.0
    return relation, near
