"""Where things are, as a person beside the robot sees the real table: from true 3D footprints only.

"Left of the bowl" is the direction between footprint centres on the table plane; "the left cup" is the
leftmost of the cups (people place things among their kind, not in image thirds); "on the left of the
table" is the left third of the real table, with a band at each boundary where a person cannot tell.
The viewpoint is the robot's (the user stands beside it): x to the right, y away, so "front" is near.
A thing whose footprint centre lies over another's footprint, its base between that one's base and top,
rests on it ("the cup on the tray") or, with its base below the top, in it ("the apple in the bowl");
two things in contact are neither "left of" nor "next to" each other.
"""

from __future__ import annotations

import numpy as np

from seeask.sim.world.tabletop import TABLE_X, TABLE_Y, World

DIRECTIONS: dict[str, tuple[float, float]] = {
    "left": (-1.0, 0.0),
    "right": (1.0, 0.0),
    "front": (0.0, -1.0),
    "behind": (0.0, 1.0),
}
PLACE_AXES: dict[str, tuple[float, float]] = {**DIRECTIONS, "back": (0.0, 1.0)}
SURE_ANGLE, UNSURE_ANGLE = np.cos(np.radians(25)), np.cos(np.radians(60))  # full fit within 25 degrees
EXTREME_SPREAD = 0.08  # metres: a look-alike this much less extreme no longer fits "the left one"
NEAR_GAP, FAR_GAP = 0.06, 0.16  # metres between footprint edges: next to, clearly not next to
BOUNDARY = 0.03  # metres either side of a third's edge where a person says "I don't know"
REST_TOLERANCE = 0.01  # metres: a base this close above a top still rests on it


class Layout:
    """The table as it really is: every object's footprint (centre, radius, half sides, yaw), base and top."""

    def __init__(self, world: World):
        self.xy = np.array([o.position[:2] for o in world.objects], dtype=float)
        self.radius = np.array([0.5 * max(o.category.size[:2]) for o in world.objects])
        self.half = np.array([o.category.size[:2] for o in world.objects], dtype=float) / 2  # footprints
        self.yaw = np.array([o.yaw for o in world.objects], dtype=float)
        self.base = base = np.array([o.position[2] for o in world.objects], dtype=float)
        self.top = top = base + np.array([o.category.size[2] for o in world.objects])
        over = np.linalg.norm(self.xy[:, None] - self.xy[None], axis=-1) < 0.5 * np.array(
            [min(o.category.size[:2]) for o in world.objects]
        )
        # rests[i, j]: i stands on or in j; inside[i, j]: in it (its base below j's top)
        self.rests = over & (base[:, None] > base[None]) & (base[:, None] <= top[None] + REST_TOLERANCE)
        self.inside = self.rests & (base[:, None] < top[None] - REST_TOLERANCE)
        self.touching = self.rests | self.rests.T

    def __len__(self) -> int:
        return len(self.xy)

    def direction(self, relation: str, landmark: int) -> np.ndarray:
        """(N,) how well each object lies ``relation`` ("left", "behind", ...) of the landmark."""
        d = self.xy - self.xy[landmark]
        dist = np.linalg.norm(d, axis=1)
        cos = d @ np.array(DIRECTIONS[relation]) / np.maximum(dist, 1e-9)
        fit = np.clip((cos - UNSURE_ANGLE) / (SURE_ANGLE - UNSURE_ANGLE), 0.0, 1.0)
        fit[landmark] = 0.0
        fit[self.touching[:, landmark]] = 0.0
        return fit

    def on(self, landmark: int) -> np.ndarray:
        """(N,) 1 for each object resting on or in the landmark, else 0."""
        return self.rests[:, landmark].astype(float)

    def under(self, landmark: int) -> np.ndarray:
        """(N,) 1 for each object the landmark rests on or in ("the tray under the mug"), else 0."""
        return self.rests[landmark].astype(float)

    def gaps(self, landmark: int) -> np.ndarray:
        """(N,) metres between each footprint's edge and the landmark's."""
        dist = np.linalg.norm(self.xy - self.xy[landmark], axis=1)
        return dist - self.radius - self.radius[landmark]

    def next_to(self, landmark: int) -> np.ndarray:
        """(N,) how well each object stands next to the landmark."""
        fit = np.clip((FAR_GAP - self.gaps(landmark)) / (FAR_GAP - NEAR_GAP), 0.0, 1.0)
        fit[landmark] = 0.0
        fit[self.touching[:, landmark]] = 0.0
        return fit

    def between(self, a: int, b: int) -> np.ndarray:
        """(N,) how well each object stands between two landmarks (on the segment, not far off it)."""
        ab = self.xy[b] - self.xy[a]
        length = float(np.linalg.norm(ab))
        if length < 1e-9:
            return np.zeros(len(self))
        t = (self.xy - self.xy[a]) @ ab / length**2
        d = self.xy - self.xy[a]
        off = np.abs(ab[0] * d[:, 1] - ab[1] * d[:, 0]) / length  # distance from the line through both
        along = np.clip((0.4 - np.abs(t - 0.5)) / 0.15, 0.0, 1.0)  # well inside the segment
        fit = along * np.clip((0.12 - off) / 0.06, 0.0, 1.0)
        fit[[a, b]] = 0.0
        return fit

    def extreme(self, members: np.ndarray, places: tuple[str, ...]) -> np.ndarray:
        """(len(members),) how well each member is "the left one", "the back left one", "the middle one"."""
        axis = np.sum([PLACE_AXES[p] for p in places if p in PLACE_AXES], axis=0) if places else 0.0
        if np.linalg.norm(axis) == 0:  # "the one in the middle": nearest the group's centre
            xy = self.xy[members]
            v = -np.linalg.norm(xy - xy.mean(axis=0), axis=1)
            return _near_value(v, float(v.max()))
        return self._nth_along(members, np.asarray(axis, dtype=float), 1)

    def counted(self, members: np.ndarray, side: str, nth: int) -> np.ndarray:
        """(len(members),) how well each member is the ``nth`` counted from a side ("the second one from
        the left"), or for side "middle" the one halfway along the line the group stretches on (an even
        group has none: its two middle ones fit equally, and only partly)."""
        if side != "middle":
            return self._nth_along(members, np.asarray(PLACE_AXES[side], dtype=float), nth)
        xy = self.xy[members]
        v = xy[:, int(np.argmax(np.ptp(xy, axis=0)))]
        return _near_value(v, float(np.median(v)))

    def _nth_along(self, members: np.ndarray, axis: np.ndarray, nth: int) -> np.ndarray:
        """How well each member is the ``nth`` furthest along ``axis`` (0 for all when there are fewer)."""
        if nth > len(members):
            return np.zeros(len(members))
        v = self.xy[members] @ (axis / np.linalg.norm(axis))
        return _near_value(v, float(np.sort(v)[-nth]))

    def nearest(self, members: np.ndarray, landmark: int) -> np.ndarray:
        """(len(members),) how well each member is the one nearest the landmark (edge to edge)."""
        gaps = self.gaps(landmark)[members]
        return _near_value(gaps, float(gaps.min()))

    def on_table(self, i: int, place: str, others: tuple[str, ...] = ()) -> bool | None:
        """Whether object ``i`` is in that part of the real table; None on a boundary (cannot tell).

        "middle" names the axis the other words leave free: "on the left in the middle" is the middle row,
        "at the back in the middle" the middle column, "in the middle" both.
        """
        x, y = self.xy[i]
        x_cut = (TABLE_X[1] - TABLE_X[0]) / 3
        y_cut = (TABLE_Y[1] - TABLE_Y[0]) / 3
        left_edge, right_edge = TABLE_X[0] + x_cut, TABLE_X[1] - x_cut
        front_edge, back_edge = TABLE_Y[0] + y_cut, TABLE_Y[1] - y_cut
        if place == "left":
            return _side(left_edge - x)
        if place == "right":
            return _side(x - right_edge)
        if place == "front":
            return _side(front_edge - y)
        if place == "back":
            return _side(y - back_edge)
        if place == "middle":
            answers = []
            if not {"left", "right"} & set(others):
                answers.append(_inside(x, left_edge, right_edge))
            if not {"front", "back"} & set(others):
                answers.append(_inside(y, front_edge, back_edge))
            if False in answers:
                return False
            return None if None in answers else True
        raise ValueError(f"unknown place word {place!r}")


def _near_value(v: np.ndarray, chosen: float) -> np.ndarray:
    """1 at the chosen value, falling to 0 EXTREME_SPREAD metres from it: a person cannot rank closer."""
    return np.clip(1.0 - np.abs(v - chosen) / EXTREME_SPREAD, 0.0, 1.0)


def _side(beyond: float) -> bool | None:
    """True when a point is beyond an edge by more than the boundary band, False when short of it."""
    if abs(beyond) < BOUNDARY:
        return None
    return bool(beyond > 0)


def _inside(v: float, low: float, high: float) -> bool | None:
    lo, hi = _side(v - low), _side(high - v)
    if lo is False or hi is False:
        return False
    return None if None in (lo, hi) else True
