"""The simulated tabletop world: seeded scenes with ambiguity and exact ground truth.

Two styles of world (``WORLD_STYLES``):

* ``easy``: 4-12 objects; one or two categories repeat 2-4 times (in different colours where the
  category allows, now and then the same colour); the rest are distractors.
* ``severe``: the paper's "severe ambiguity". 8-13 objects; one category repeats 6-8 times with only
  one or two colours among its members, standing close together (so a landmark's side fits several of
  them); sometimes a second category repeats twice; the rest are distractors. Calibrated so that
  ReCLIP, which never asks, succeeds about as rarely as in the paper (22%; docs/results.md measures it).

Objects lie on a 1.0 m x 0.7 m table in front of the robot, always in different places. Every object
has its exact category, colour, 3D position (table frame: x right, y away from the robot, z up), image
box and mask from a fixed pinhole camera that looks down at the table from behind the robot, and a
short description.

``World.scene()`` is the ground-truth Scene (what a perfect perception would report); simulated
perception (``seeask.sim.bench.simulated_perception``) turns the same world into the noisy Scene a
robot would see.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from seeask.scene import Scene
from seeask.sim.world.catalogue import BY_NAME, CATALOGUE, HOLDS_ONLY, IN_FLOOR, SUPPORTS, Category
from seeask.vocabulary import COLOR_RGB

IMAGE_W, IMAGE_H = 640, 480
TABLE_X = (-0.5, 0.5)
TABLE_Y = (0.2, 0.9)
CAMERA_POSITION = np.array([0.0, 0.0, 0.95])  # above the robot's base, looking down and forward
CAMERA_TARGET = np.array([0.0, 0.55, 0.0])
FOCAL = 560.0
# where the robot's gripper points from: held 40 cm above the middle of the table's near edge
POINTING_ORIGIN = (0.0, TABLE_Y[0], 0.40)
HUDDLE = 0.18  # half-width of the patch where a severe world's look-alikes stand together
# the severity knobs, set on the benchmark's calibration seeds so that ReCLIP lands near the paper's 22%
# (docs/results.md): how many look-alikes a severe world holds (6-8), and the share of severe worlds
# whose look-alikes all share one colour (else two)
SEVERE_GROUP = (6, 9)
ONE_COLOUR = 0.75
STACKED_SHARE = 0.3  # share of worlds where one object rests on or in another
STACK_STREAM = 4243  # tags the random stream of the stacking choice apart from the world's own
FITS_ON = 0.8  # an object rests on a holder whose smaller side is at least 1 / FITS_ON of its larger one
STACK_OFFSET = 0.15  # share of the holder's smaller side by which a resting object may stand off-centre


def paint(color: str) -> tuple[int, int, int]:
    """The sRGB the renderer paints a catalogue colour with (the vocabulary's prototype)."""
    return COLOR_RGB[color]


@dataclass(frozen=True)
class TrueObject:
    id: str
    category: Category
    color: str
    position: tuple[float, float, float]  # centre of the footprint; z: height of its base (0 on the table)
    yaw: float
    rests_on: str | None = None  # id of the object it stands on or lies in (a tray, a plate, a bowl)
    urdf: Any = None  # a random URDF's shape (seeask.sim.world.random_urdfs.UrdfShape): drawn from its file

    @property
    def rgb(self) -> tuple[int, int, int]:
        """The sRGB the renderer paints the object with: the colour a person sees."""
        return paint(self.color)

    @property
    def description(self) -> str:
        material = f" {self.category.material}" if self.category.material else ""
        return f"a {self.color}{material} {self.category.name}"

    def corners(self) -> np.ndarray:
        """(8, 3) corners of the object's oriented bounding box in the table frame."""
        w, d, h = self.category.size
        local = np.array([[sx * w / 2, sy * d / 2, z] for sx in (-1, 1) for sy in (-1, 1) for z in (0, h)])
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        return local @ rot.T + np.array(self.position)


class Camera:
    """A pinhole camera looking at the table; image-down is towards the robot, as Scene assumes."""

    def __init__(self, position=CAMERA_POSITION, target=CAMERA_TARGET, focal=FOCAL):
        forward = (target - position) / np.linalg.norm(target - position)
        right = np.cross(forward, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        down = np.cross(forward, right)
        self.rotation = np.stack([right, down, forward])  # world -> camera
        self.position = np.asarray(position, dtype=float)
        self.focal = focal

    def project(self, points: np.ndarray) -> np.ndarray:
        cam = (points - self.position) @ self.rotation.T
        return np.stack(
            [
                self.focal * cam[:, 0] / cam[:, 2] + IMAGE_W / 2,
                self.focal * cam[:, 1] / cam[:, 2] + IMAGE_H / 2,
            ],
            axis=1,
        )


@dataclass(frozen=True)
class World:
    seed: int
    objects: tuple[TrueObject, ...]

    @cached_property
    def camera(self) -> Camera:
        return Camera()

    def box(self, i: int) -> tuple[float, float, float, float]:
        return self.box_of(self.objects[i])

    def box_of(self, obj: TrueObject) -> tuple[float, float, float, float]:
        """Pixel box of an object's projected bounding box, clipped to the image."""
        uv = self.camera.project(obj.corners())
        x0, y0 = np.clip(uv.min(axis=0), 0, [IMAGE_W - 1, IMAGE_H - 1])
        x1, y1 = np.clip(uv.max(axis=0), 1, [IMAGE_W, IMAGE_H])
        return float(x0), float(y0), float(x1), float(y1)

    def mask(self, i: int) -> np.ndarray:
        """(H, W) bool silhouette: the convex hull of the projected bounding box."""
        hull = _convex_hull(self.camera.project(self.objects[i].corners()))
        ys, xs = np.mgrid[0:IMAGE_H, 0:IMAGE_W]
        pts = np.stack([xs.ravel() + 0.5, ys.ravel() + 0.5], axis=1)
        inside = np.ones(len(pts), dtype=bool)
        for a, b in zip(hull, np.roll(hull, -1, axis=0), strict=True):
            inside &= (b[0] - a[0]) * (pts[:, 1] - a[1]) - (b[1] - a[1]) * (pts[:, 0] - a[0]) >= 0
        return inside.reshape(IMAGE_H, IMAGE_W)

    def index(self, object_id: str) -> int:
        return [o.id for o in self.objects].index(object_id)

    def scene(self) -> Scene:
        """The ground-truth Scene: exact labels, colours, boxes and positions."""
        return Scene.from_dict(
            {
                "image": {"width": IMAGE_W, "height": IMAGE_H},
                "objects": [
                    {
                        "id": o.id,
                        "label": o.category.name,
                        "box": [round(v, 1) for v in self.box(i)],
                        "position": [round(v, 4) for v in o.position],
                        "attributes": {"color": o.color},
                        "description": o.description,
                    }
                    for i, o in enumerate(self.objects)
                ],
                "world_seed": self.seed,
            }
        )

    @property
    def stacked(self) -> list[tuple[str, str]]:
        """(resting object's id, holder's id) for every object on or in another."""
        return [(o.id, o.rests_on) for o in self.objects if o.rests_on is not None]

    @property
    def ambiguous_ids(self) -> list[str]:
        """Objects that share their category with another object: the targets worth asking about."""
        names = [o.category.name for o in self.objects]
        return [o.id for o in self.objects if names.count(o.category.name) > 1]


WORLD_STYLES = ("easy", "severe")


def generate_world(seed: int, n_objects: int | None = None, style: str = "easy") -> World:
    """A seeded world of the given style (see the module docstring)."""
    if style not in WORLD_STYLES:
        raise ValueError(f"world style must be one of {', '.join(WORLD_STYLES)}, got {style!r}")
    rng = np.random.default_rng(seed)
    if style == "easy":
        n = int(n_objects if n_objects is not None else rng.integers(4, 13))
        n_groups = 1 if n < 7 else int(rng.integers(1, 3))
        group_sizes = [int(rng.integers(2, 5)) for _ in range(n_groups)]
    else:
        n = int(n_objects if n_objects is not None else rng.integers(8, 14))
        group_sizes = [int(rng.integers(*SEVERE_GROUP))] + ([2] if rng.random() < 0.4 else [])
    while sum(group_sizes) > n:
        group_sizes[int(np.argmax(group_sizes))] -= 1
    group_sizes = [g for g in group_sizes if g >= 2] or [min(2, n)]
    chosen = rng.choice(len(CATALOGUE), size=len(group_sizes) + (n - sum(group_sizes)), replace=False)
    categories: list[Category] = []
    colors: list[str] = []
    for g, size in enumerate(group_sizes):
        cat = CATALOGUE[chosen[g]]
        palette = list(rng.permutation(cat.colors))
        if style == "easy":
            for k in range(size):
                # mostly distinct colours; now and then a repeat, so colour alone cannot settle it
                repeat = k > 0 and rng.random() < 0.2
                colors.append(colors[-1] if repeat else palette[k % len(palette)])
        else:  # a few colours shared among the look-alikes: colour narrows the choice, rarely settles it
            shades = palette[: 1 if len(palette) < 2 or rng.random() < ONE_COLOUR else 2]
            colors.extend(str(c) for c in ([*shades, *rng.choice(shades, size - len(shades))]))
        categories.extend([cat] * size)
    for cat_index in chosen[len(group_sizes) :]:
        cat = CATALOGUE[cat_index]
        categories.append(cat)
        colors.append(str(rng.choice(cat.colors)))
    stack = _stacking(
        np.random.default_rng([seed, STACK_STREAM]), categories, group_sizes[0], sum(group_sizes)
    )
    if stack is not None and categories[stack[1]] != stack[2]:  # a distractor becomes the holder
        categories[stack[1]] = stack[2]
        colors[stack[1]] = str(np.random.default_rng([seed, STACK_STREAM, 1]).choice(stack[2].colors))
    # severe: the first group stands together, so a landmark's side is the same for most look-alikes
    huddle = group_sizes[0] if style == "severe" else 0
    standing = [k for k in range(len(categories)) if stack is None or k != stack[0]]
    if stack is not None:  # the holder goes down early (after the huddle), while the table is clear
        if stack[0] < huddle:
            huddle -= 1
        standing.remove(stack[1])
        standing.insert(huddle if stack[1] >= huddle else stack[1], stack[1])
    placed = place_footprints(rng, [categories[k].size for k in standing], huddle)
    positions: list[tuple[float, float, float]] = [(0.0, 0.0, 0.0)] * len(categories)
    for k, (x, y) in zip(standing, placed, strict=True):
        positions[k] = (float(x), float(y), 0.0)
    yaws = rng.uniform(-0.6, 0.6, len(categories))
    if stack is not None:
        item, holder, _ = stack
        positions[item] = _resting_place(rng, positions[holder], categories[holder])
        yaws[item] = yaws[holder]
    ids = []
    counts: dict[str, int] = {}
    for cat in categories:
        counts[cat.name] = counts.get(cat.name, 0) + 1
        ids.append(f"{cat.name.replace(' ', '-')}-{counts[cat.name]}")
    objects = [
        TrueObject(
            ids[k],
            cat,
            str(color),
            positions[k],
            float(yaws[k]),
            ids[stack[1]] if stack is not None and k == stack[0] else None,
        )
        for k, (cat, color) in enumerate(zip(categories, colors, strict=True))
    ]
    order = rng.permutation(len(objects))  # ids carry no hint of the groups' order in the list
    return World(seed, tuple(objects[i] for i in order))


def _fits(item: Category, holder: Category) -> bool:
    if holder.name not in SUPPORTS or item.name in SUPPORTS:
        return False
    if item.name not in HOLDS_ONLY.get(holder.name, (item.name,)):
        return False
    return max(item.size[:2]) <= FITS_ON * min(holder.size[:2])


def _stacking(
    rng: np.random.Generator, categories: list[Category], n_alike: int, n_grouped: int
) -> tuple[int, int, Category] | None:
    """In STACKED_SHARE of worlds: (resting object, holder, holder's category), where one of the two is
    a look-alike (of the first ``n_alike``) and the other of another kind, so resting on the holder
    (or holding something) tells a look-alike apart: "the cup on the tray", "the apple in the bowl",
    "the plate under the mug". Without such a pair, a distractor (past the first ``n_grouped``, the repeated
    categories) becomes a tray or a bowl to hold a look-alike."""
    if rng.random() >= STACKED_SHARE:
        return None
    alike, others = range(n_alike), range(n_alike, len(categories))
    pairs = [(a, o, categories[o]) for a in alike for o in others if _fits(categories[a], categories[o])]
    pairs += [(o, a, categories[a]) for a in alike for o in others if _fits(categories[o], categories[a])]
    if not pairs:
        present = {c.name for c in categories}
        holders = [BY_NAME[h] for h in ("tray", "bowl") if h not in present]
        distractors = range(n_grouped, len(categories))
        pairs = [(a, o, h) for a in alike for o in distractors for h in holders if _fits(categories[a], h)]
    if not pairs:
        return None
    return pairs[int(rng.integers(len(pairs)))]


def _resting_place(
    rng: np.random.Generator, holder_position: tuple[float, float, float], holder: Category
) -> tuple[float, float, float]:
    """Where an object on (or in) the holder stands: near its centre, its base on the top or the floor."""
    x, y, z = holder_position
    reach = STACK_OFFSET * min(holder.size[:2])
    dx, dy = rng.uniform(-reach, reach, 2)
    lift = holder.size[2] * (IN_FLOOR if SUPPORTS[holder.name] == "in" else 1.0)
    return float(x + dx), float(y + dy), round(float(z + lift), 4)


def place_footprints(
    rng: np.random.Generator, sizes: list[tuple[float, float, float]], huddle: int = 0
) -> list[tuple[float, float]]:
    """Non-overlapping footprint centres on the table, by rejection sampling with a shrinking margin;
    the first ``huddle`` objects start within HUDDLE metres of one point."""
    placed: list[tuple[float, float, float]] = []  # x, y, radius
    if huddle:
        centre = (rng.uniform(-0.25, 0.25), rng.uniform(TABLE_Y[0] + 0.2, TABLE_Y[1] - 0.2))
    for k, (w, d, _) in enumerate(sizes):
        radius = 0.5 * max(w, d)
        for attempt in range(2000):
            margin = 0.03 if attempt < 1000 else 0.0
            near = k < huddle and attempt < 1500
            x = rng.uniform(TABLE_X[0] + radius, TABLE_X[1] - radius)
            y = rng.uniform(TABLE_Y[0] + radius, TABLE_Y[1] - radius)
            if near:  # close together: "left of the bowl" fits several of them at once
                x, y = (
                    float(np.clip(c + rng.uniform(-HUDDLE, HUDDLE), lo + radius, hi - radius))
                    for c, (lo, hi) in zip(centre, (TABLE_X, TABLE_Y), strict=True)
                )
            if all(np.hypot(x - px, y - py) >= radius + pr + margin for px, py, pr in placed):
                break
        placed.append((x, y, radius))
    return [(x, y) for x, y, _ in placed]


def _convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise (in image coordinates) hull of 2D points, by the monotone chain."""
    pts = sorted(map(tuple, points))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])
