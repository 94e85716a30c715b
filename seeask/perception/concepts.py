"""Scene understanding (paper, Section IV-A): the concepts every object has, as numpy arrays.

* colour: a categorical distribution over the 13 colours and yes/no probabilities, both from the scorer,
  and how light the colour looks (the luma of the colours' prototypes, weighted by the distribution);
* location: a soft 3x3 grid over the *workspace* (the extent of the objects' footprints), the IoU of each
  footprint with each cell, normalised over cells: objects that fill only the centre of a wide photo still
  spread over the whole grid, as people see the table; and how far each is from the table's edge, taken
  as the nearest side of the workspace (``edge_distance``);
* relations: left / right / front / behind from the shortest vector between footprints,
  Rel = max(v . e, 0) normalised over the four directions, plus the paper's "itself" slot (1 when x is y);
  and a proximity score for "next to" (beyond the paper), decaying with the gap between footprints;
* stacking (beyond the paper): P(x rests on y), from 3D heights over overlapping footprints when
  positions are known, else from image boxes (x's box lies within y's and x's base stands on y's upper
  part, as a mug on a tray or a fork on a plate is photographed).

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
from seeask.vocabulary import COLOR_LIGHTNESS, COLORS, ITSELF, REGIONS, RELATIONS

Viewpoint = Literal["robot", "user"]


@dataclass(frozen=True)
class SceneConcepts:
    """Concept arrays of one scene, indexed like ``scene.objects``."""

    color: np.ndarray  # (N, 13) P(colour | object), rows sum to 1
    color_yes: np.ndarray  # (N, 13) P("yes" to "is it <colour>?" | object)
    lightness: np.ndarray  # (N,) how light x's colour looks, expected luma: black 0.1 .. white 0.94
    cells: np.ndarray  # (N, 3, 3) soft workspace-grid location, rows back->front, columns left->right
    regions: np.ndarray  # (N, R) P(object in region) for the regions of vocabulary.REGIONS
    relation: np.ndarray  # (N, N, 5) relation[x, y, d] = P(x is RELATIONS[d] of y); d = ITSELF when x is y
    near: np.ndarray  # (N, N) closeness of x to y in (0, 1], 0 on the diagonal
    on: np.ndarray  # (N, N) P(x rests on y), 0 on the diagonal; "x under y" is on[y, x]
    planar: np.ndarray  # (N, 2) viewer-frame coordinates: [0] grows to the right, [1] grows away
    area: np.ndarray  # (N,) box area in pixels, for "biggest" / "smallest"
    edge: np.ndarray  # (N,) distance to the table's edge, for "the cup nearest the edge" (edge_distance)

    @property
    def n(self) -> int:
        return len(self.area)


def extract_concepts(scene: Scene, scorer: Scorer, viewpoint: Viewpoint = "robot") -> SceneConcepts:
    """All concepts of ``scene`` as seen from ``viewpoint``."""
    if viewpoint not in ("robot", "user"):
        raise ValueError(f"viewpoint must be 'robot' or 'user', got {viewpoint!r}")
    lo, hi = footprints(scene, viewpoint == "user")
    cells = grid_cells(lo, hi)
    relation, near = relations(lo, hi)
    color = scorer.attribute_distribution("color", COLORS)
    return SceneConcepts(
        color=color,
        color_yes=scorer.attribute_yes("color", COLORS),
        lightness=color @ COLOR_LIGHTNESS,
        cells=cells,
        regions=region_probabilities(cells),
        relation=relation,
        near=near,
        on=stacking(scene),
        planar=(lo + hi) / 2,
        area=(scene.boxes[:, 2] - scene.boxes[:, 0]) * (scene.boxes[:, 3] - scene.boxes[:, 1]),
        edge=edge_distance(lo, hi),
    )


def grid_cells(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """(N, 3, 3) IoU of each footprint with each cell of the workspace grid, normalised over the cells.

    The workspace is the extent of all footprints. Point footprints (3D positions) are widened to a
    square a tenth of the workspace across, so each still overlaps the cells around it.
    """
    lo_all, hi_all = lo.min(axis=0), hi.max(axis=0)
    extent = np.maximum(hi_all - lo_all, 1e-9)
    pad = np.where((hi - lo) < 1e-9 * extent, 0.05 * extent, 0.0)
    lo, hi = lo - pad, hi + pad
    lo_all, hi_all = np.minimum(lo_all, lo.min(axis=0)), np.maximum(hi_all, hi.max(axis=0))
    xs = np.linspace(lo_all[0], hi_all[0], 4)
    ys = np.linspace(hi_all[1], lo_all[1], 4)  # row 0 is the back (largest y)
    x0, x1 = lo[:, 0, None, None], hi[:, 0, None, None]
    y0, y1 = lo[:, 1, None, None], hi[:, 1, None, None]
    cx0, cx1 = xs[None, None, :-1], xs[None, None, 1:]
    cy0, cy1 = ys[None, 1:, None], ys[None, :-1, None]
    inter = np.clip(np.minimum(x1, cx1) - np.maximum(x0, cx0), 0, None) * np.clip(
        np.minimum(y1, cy1) - np.maximum(y0, cy0), 0, None
    )
    union = (x1 - x0) * (y1 - y0) + (cx1 - cx0) * (cy1 - cy0) - inter
    iou = inter / np.maximum(union, 1e-12)
    return iou / np.maximum(iou.sum(axis=(1, 2), keepdims=True), 1e-12)


EDGE_SOFTNESS = 0.1  # the four sides' distances blend over this share of the workspace's larger extent


def edge_distance(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """(N,) how far each footprint is from the table's edge: a soft minimum of its gaps to the four sides
    of the workspace, in the footprints' units (metres on the table, pixels in the image).

    A scene holds no outline of the table, so its edge is the nearest side of the area the objects
    span, as a person judges from what stands where. The minimum is soft because in a row every object
    touches the front and back sides alike: the objects at its ends touch a third side, so they are
    nearer the edge, and an object in a corner is nearer than one on a side.
    """
    lo_all, hi_all = lo.min(axis=0), hi.max(axis=0)
    gaps = np.concatenate([lo - lo_all, hi_all - hi], axis=1)  # (N, 4): left, front, right, back
    softness = EDGE_SOFTNESS * max(float(np.max(hi_all - lo_all)), 1e-9)
    nearest = gaps.min(axis=1)
    return nearest - softness * np.log(np.exp(-(gaps - nearest[:, None]) / softness).sum(axis=1))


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


STACK_REACH = 0.6  # 3D: x is over y when their centres are closer than this many of y's half-extents
STACK_HALF_EXTENT = 0.08  # metres: half the width of a typical supporting object (tray, plate, book)
BETWEEN_WIDTH = 0.35  # offset from the line a-b, in lengths of a-b, at which "between" fades
STACK_LIFT = 0.01  # metres: how much higher x's centre must be to rest on y


def stacking(scene: Scene) -> np.ndarray:
    """(N, N) P(x rests on y): from heights over overlapping footprints in 3D, else from image boxes.

    In an image an object standing on another (a fork on a tray, a mug on a book) has its box inside the
    supporter's box horizontally, its base (the bottom edge) within the supporter's box and above the
    supporter's own base, and is not much bigger than the supporter. Where no object of a pair stands
    on the other so, flat things seen from above whose boxes overlap lie one on the other
    (``lying_on``).
    """
    n = len(scene.objects)
    if scene.has_positions:
        p = np.array([obj.position for obj in scene.objects], dtype=float)
        d = np.linalg.norm(p[:, None, :2] - p[None, :, :2], axis=-1)
        over = np.exp(-((d / (STACK_REACH * 2 * STACK_HALF_EXTENT)) ** 2))
        higher = 1.0 / (1.0 + np.exp(-((p[:, None, 2] - p[None, :, 2]) - STACK_LIFT) / (STACK_LIFT / 2)))
        on = over * higher
    else:
        b = scene.boxes
        x0, y0, x1, y1 = (b[:, i] for i in range(4))
        width, height = x1 - x0, y1 - y0
        overlap_x = np.clip(
            np.minimum(x1[:, None], x1[None, :]) - np.maximum(x0[:, None], x0[None, :]), 0, None
        )
        within_x = overlap_x / np.maximum(width[:, None], 1e-9)  # share of x's width over y
        # x's base sits inside y's box, above y's base by a margin of y's height
        base_in = np.clip((y1[:, None] - y0[None, :]) / np.maximum(0.15 * height[None, :], 1e-9), 0, 1)
        base_above = np.clip((y1[None, :] - y1[:, None]) / np.maximum(0.1 * height[None, :], 1e-9), 0, 1)
        area = width * height
        not_bigger = np.clip(1.5 - area[:, None] / np.maximum(area[None, :], 1e-9), 0, 1)
        # standing up from it: x rises above y's top edge, or lies within y's box (a fork in a tray)
        rises = np.clip((y0[None, :] - y0[:, None]) / np.maximum(0.1 * height[None, :], 1e-9), 0, 1)
        within = (overlap_x >= width[:, None] - 1e-9) & (y0[:, None] >= y0[None, :])
        standing = within_x * base_in * base_above * not_bigger * np.maximum(rises, within)
        stands = np.maximum(standing, standing.T) > STANDS
        on = np.where(stands, standing, lying_on(b, [obj.name for obj in scene.objects]))
    on[np.eye(n, dtype=bool)] = 0.0
    return on


STANDS = 0.1  # P(standing on) above which a pair is taken as one standing on the other
OVERLAP_FULL = 0.1  # share of the smaller box the other must cover for the two to lie one on the other
WHOLE_SOFTNESS = 0.05  # how much less cut (share of its kind's size) the upper of two overlapping is


def lying_on(boxes: np.ndarray, names: list[str]) -> np.ndarray:
    """(N, N) P(x lies on y) for flat things seen from above, from their boxes alone (no depth).

    The one on top stays whole and the one beneath is cut, so: a box inside another's lies on it (a pen
    on a notebook); of two boxes crossing (each spans the other one way: a box on a knife) the compact
    one lies on the long one; of two that overlap at a side, the one less cut is on top, cut measured
    as its area against the largest object of its name (things of one kind have one size: the pen
    under the ruler is shorter than the free pen). Weighted by how much of the smaller box the overlap
    covers, so boxes that only touch lie on nothing.
    """
    x0, y0, x1, y1 = (boxes[:, i] for i in range(4))
    width, height = x1 - x0, y1 - y0
    area = np.maximum(width * height, 1e-9)
    inter = np.clip(
        np.minimum(x1[:, None], x1[None, :]) - np.maximum(x0[:, None], x0[None, :]), 0, None
    ) * np.clip(np.minimum(y1[:, None], y1[None, :]) - np.maximum(y0[:, None], y0[None, :]), 0, None)
    overlapping = np.clip(inter / np.minimum(area[:, None], area[None, :]) / OVERLAP_FULL, 0.0, 1.0)
    inside = inter / area[:, None] > 0.95  # x's box within y's
    spans_x = (x0[:, None] <= x0[None, :]) & (x1[:, None] >= x1[None, :])
    spans_y = (y0[:, None] <= y0[None, :]) & (y1[:, None] >= y1[None, :])
    crossing = (spans_x & spans_y.T) | (spans_y & spans_x.T)
    elongation = np.maximum(width, height) / np.maximum(np.minimum(width, height), 1e-9)
    largest = {name: max(a for a, other in zip(area, names, strict=True) if other == name) for name in names}
    whole = area / np.array([largest[name] for name in names])
    less_cut = 1.0 / (1.0 + np.exp(-(whole[:, None] - whole[None, :]) / WHOLE_SOFTNESS))
    on_top = np.where(crossing, (elongation[:, None] < elongation[None, :]).astype(float), less_cut)
    on_top = np.where(inside, 1.0, np.where(inside.T, 0.0, on_top))
    return overlapping * on_top


def between(planar: np.ndarray, first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """(N,) P(x lies between a landmark drawn from ``first`` and another drawn from ``second``).

    For a pair (a, b), x is between them when its centre projects inside the segment a-b and lies close
    to it (the offset counted in segment lengths); the landmarks are summed out over pairs with a != b
    and neither of them x.
    """
    d = planar[None, :, :] - planar[:, None, :]  # d[a, b] = b - a
    length2 = np.maximum((d**2).sum(-1), 1e-12)[:, None, :]  # (a, 1, b)
    t = np.einsum("axk,abk->axb", d, d) / length2  # where x projects on a-b, 0 at a and 1 at b
    cross = d[:, :, None, 0] * d[:, None, :, 1] - d[:, :, None, 1] * d[:, None, :, 0]
    offset = np.abs(cross) / length2  # distance from the line a-b in lengths of a-b
    score = np.clip(1.0 - np.abs(2.0 * t - 1.0), 0.0, 1.0) ** 0.5 * np.exp(-((offset / BETWEEN_WIDTH) ** 2))
    eye = np.eye(len(planar), dtype=bool)
    score[eye[:, :, None] | eye[None, :, :] | eye[:, None, :]] = 0.0
    pair = np.where(eye, 0.0, first[:, None] * second[None, :])
    mass = pair.sum() - pair.sum(axis=1) - pair.sum(axis=0)  # pairs in which x is neither landmark
    return np.einsum("ab,axb->x", pair, score) / np.maximum(mass, 1e-12)
