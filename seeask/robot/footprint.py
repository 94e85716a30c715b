"""The shape a grasp planner reads off one object's depth points: its footprint, its top, its opening.

The points are the object's own (``seeask.robot.object_depth.measure``: one segmentation for placing
objects and for grasping them), in the table frame (z up from the table). From them:

* the footprint: its centre, long axis (so a gripper can close across the narrow side), length, width,
  the top (99th percentile of heights) and the base (the surface seen around it);
* the ridge: where along the long axis it is thickest (a knife's handle, not its flat blade);
* the crown: what stands within ``CROWN_M`` of the top (as deep as a top grasp's fingertips reach), its
  width across the long axis, and the apex under the highest points (a teddy bear's head);
* the opening: how far the middle of the top lies below the rim (an open vessel, whose inside the camera
  sees), whether the middle shows no surface at all (a ring, through whose hole the table shows, or a
  deep vessel whose floor the camera cannot see), and how thick the rim is (a mug's wall, a donut's
  tube).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from seeask.robot.object_depth import ObjectDepth

RIDGE_SLICE_M = 0.02
CROWN_M = 0.036  # as deep below its top as a top grasp's fingertips reach
APEX_M = 0.01  # the points this near its top are its apex
SPREAD_PERCENTILES = (1.0, 99.0)
INNER, OUTER = 0.45, 0.75  # normalised radii of the top's middle and of its rim
HOLE = 0.3  # normalised radius of the middle where a ring shows no surface (a donut's hole is a third)
HOLE_SHARE = 0.01  # a middle holding less than this share of the points (its area holds 9%) is a hole
MIN_RIM_POINTS = 8
RIM_BAND_M = 0.01
MIN_WALL_M = 0.003


@dataclass(frozen=True)
class Footprint:
    centre: np.ndarray  # (x, y) of the footprint centre, metres, table frame
    yaw: float  # direction of the long axis, radians
    length: float  # extent along the long axis
    width: float  # extent across it: what the gripper must span
    top: float  # highest point, metres above the table
    base: float  # the surface it stands on
    ridge: float = 0.0  # offset along the long axis of the thickest part, from the centre
    ridge_top: float = 0.0  # the height there
    apex: np.ndarray | None = None  # (x, y) under its highest points
    crown_width: float = 0.0  # extent across the long axis of what stands within CROWN_M of its top
    opening_m: float = 0.0  # how far the middle of its top lies below its rim (0: a closed top)
    hole: bool = False  # its middle shows no surface: a ring
    wall_m: float = 0.0  # how thick the rim looks from above: inward from the edge, what stands at its top

    @property
    def height(self) -> float:
        return self.top - self.base

    @property
    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit vectors (x, y) along the long axis and across it."""
        return np.array([np.cos(self.yaw), np.sin(self.yaw)]), np.array([-np.sin(self.yaw), np.cos(self.yaw)])


def footprint(found: ObjectDepth) -> Footprint:
    """The shape of a measured object (``found.status == "measured"``)."""
    points = found.points
    base = float(found.position[2])
    xy = points[:, :2]
    mid = (np.percentile(xy, 2, axis=0) + np.percentile(xy, 98, axis=0)) / 2
    cov = np.cov((xy - mid).T) if len(xy) > 2 else np.eye(2)
    major = np.linalg.eigh(cov)[1][:, 1]
    minor = np.array([-major[1], major[0]])
    a_lo, a_hi = np.percentile((xy - mid) @ major, SPREAD_PERCENTILES)
    c_lo, c_hi = np.percentile((xy - mid) @ minor, SPREAD_PERCENTILES)
    centre = mid + major * (a_lo + a_hi) / 2 + minor * (c_lo + c_hi) / 2
    length, width, yaw = float(a_hi - a_lo), float(c_hi - c_lo), float(np.arctan2(major[1], major[0]))
    if width > length:  # the spread of visible points and the extent can disagree on short, round things
        length, width, yaw = width, length, yaw + np.pi / 2
    top = float(np.percentile(points[:, 2], 99))
    along, across = (np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)]))
    rel_along, rel_across = (xy - centre) @ along, (xy - centre) @ across
    ridge, ridge_top = _ridge(rel_along, points[:, 2], length, top)
    crown = top - points[:, 2] < CROWN_M
    crown_lo, crown_hi = np.percentile(rel_across[crown], SPREAD_PERCENTILES)
    radius = np.hypot(rel_along / max(length / 2, 1e-3), rel_across / max(width / 2, 1e-3))
    opening, hole, wall = _opening(radius, points[:, 2], base, width)
    return Footprint(
        centre=centre,
        yaw=yaw,
        length=length,
        width=width,
        top=top,
        base=base,
        ridge=ridge,
        ridge_top=ridge_top,
        apex=np.median(xy[points[:, 2] > top - APEX_M], axis=0),
        crown_width=float(crown_hi - crown_lo),
        opening_m=opening,
        hole=hole,
        wall_m=wall,
    )


def _ridge(along: np.ndarray, heights: np.ndarray, length: float, top: float) -> tuple[float, float]:
    """Where along its long axis an elongated thing is thickest (in 2 cm slices, within the middle 70%,
    nearest the centre among slices within 3 mm of the thickest)."""
    slices = np.arange(-0.35 * length, 0.35 * length + 1e-9, RIDGE_SLICE_M)
    levels = []
    for mid in slices:
        inside = heights[np.abs(along - mid) < RIDGE_SLICE_M / 2]
        levels.append(np.percentile(inside, 90) if len(inside) >= 5 else -np.inf)
    levels = np.array(levels)
    if not np.isfinite(levels).any():
        return 0.0, top
    near_best = np.flatnonzero(levels >= levels.max() - 0.003)
    k = near_best[np.argmin(np.abs(slices[near_best]))]
    return float(slices[k]), float(levels[k])


def _opening(radius: np.ndarray, heights: np.ndarray, base: float, width: float) -> tuple[float, bool, float]:
    """(how far the top's middle lies below its rim, whether the middle shows nothing, how thick the rim
    is) from the points' normalised radii (1 at the footprint's edge) and heights: the rim is what stands
    within ``RIM_BAND_M`` of its top, and its thickness how far in from the edge that reaches."""
    rim = heights[radius > OUTER]
    inner = heights[radius < INNER]
    if len(rim) < MIN_RIM_POINTS:
        return 0.0, False, 0.0
    rim_top = float(np.percentile(rim, 90))
    hole = bool(np.count_nonzero(radius < HOLE) < HOLE_SHARE * len(heights))
    near_top = radius[heights > rim_top - RIM_BAND_M]
    reach = float(np.percentile(near_top, 10)) if len(near_top) else 1.0
    wall = float(np.clip((1.0 - reach) * width / 2, MIN_WALL_M, width / 4))
    if len(inner) < MIN_RIM_POINTS:
        return rim_top - base, hole, wall
    return max(rim_top - float(np.median(inner)), 0.0), hole, wall
