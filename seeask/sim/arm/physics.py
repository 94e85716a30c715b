"""A simulated world as a pybullet physics table: the table, and every object solid with a plausible mass.

Collision shapes follow what the renderer draws (``seeask.sim.world.render``): a YCB mesh's convex hull at the
same scale and placement, or the same cylinder or box. Vessels (cup, mug, bowl, plate, wine glass, vase)
are hollow: a convex hull would fill them, and a parallel gripper takes such things by the rim, so their
collision shape is a ring of thin wall segments, as wide as the rim, on a base as wide as the foot.
Objects start where the world puts them, their z included (a thing standing on a plate starts on the
plate), and settle under gravity.
Headless (DIRECT mode), CPU only.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from seeask.sim.world.catalogue import Category
from seeask.sim.world.render import TORUS_TUBE, _pybullet, mesh_placement, table_body, urdf_body, visual_shape
from seeask.sim.world.shapes import shape_mesh, solid_parts
from seeask.sim.world.tabletop import World

TIME_STEP = 1 / 240
SETTLE_MAX_S = 4.0
STILL_CHECK_S = 0.1
STILL_M_S, STILL_RAD_S = 0.002, 0.02  # slower than this, an object is at rest
VESSELS = frozenset({"cup", "mug", "bowl", "plate", "wine glass", "vase"})
RINGS = frozenset({"donut"})  # open right through: a finger goes into the hole
WALL_SEGMENTS = 15  # with a vessel's base, 16 parts: pybullet keeps at most 16 in one compound shape
WALL_THICKNESS = 0.005  # metres; a ceramic mug's wall is 4-6 mm
# kg, roughly the YCB objects' and household things' weights
MASS_KG = {
    "cup": 0.03,
    "mug": 0.12,
    "bowl": 0.15,
    "plate": 0.28,
    "bottle": 0.35,
    "can": 0.35,
    "wine glass": 0.15,
    "apple": 0.15,
    "banana": 0.12,
    "orange": 0.14,
    "lemon": 0.06,
    "pear": 0.16,
    "carrot": 0.07,
    "donut": 0.06,
    "spoon": 0.03,
    "fork": 0.03,
    "knife": 0.03,
    "marker": 0.016,
    "scissors": 0.08,
    "stapler": 0.2,
    "book": 0.4,
    "cell phone": 0.17,
    "remote": 0.1,
    "computer mouse": 0.09,
    "toy car": 0.1,
    "ball": 0.06,
    "teddy bear": 0.15,
    "sponge": 0.01,
    "box": 0.3,
    "toothbrush": 0.02,
    "vase": 0.4,
    "clock": 0.3,
    "tray": 0.35,
}
HULL_DIRECTIONS = 128
COM_HEIGHT = 1 / 3  # centre of mass as a fraction of height: weight sits low (bases, contents)
OBJECT_FRICTION = 0.9  # rubber fingertips on plastic, ceramic, fruit skin


@dataclass
class PhysicsTable:
    """A live pybullet client holding the table and the world's objects (``bodies``: object id -> body)."""

    pb: object
    client: int
    world: World
    bodies: dict[str, int]

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self.pb.stepSimulation(physicsClientId=self.client)

    def still(self) -> bool:
        """Whether every object has come to rest."""
        for body in self.bodies.values():
            linear, angular = self.pb.getBaseVelocity(body, physicsClientId=self.client)
            if np.linalg.norm(linear) > STILL_M_S or np.linalg.norm(angular) > STILL_RAD_S:
                return False
        return True

    def pose(self, object_id: str) -> tuple[np.ndarray, np.ndarray]:
        """Position of the object's footprint centre at its base, and its orientation quaternion."""
        com, orn = self.pb.getBasePositionAndOrientation(self.bodies[object_id], physicsClientId=self.client)
        rot = np.array(self.pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
        obj = self.world_object(object_id)
        # pybullet's base frame is the inertial one: a catalogue body's centre of mass, a URDF's link origin
        offset = np.array(obj.urdf.offset) if obj.urdf is not None else -centre_of_mass(obj.category)
        return np.array(com) + rot @ offset, np.array(orn)

    def world_object(self, object_id: str):
        return self.world.objects[self.world.index(object_id)]

    def close(self) -> None:
        self.pb.disconnect(self.client)


def build_table(world: World, settle_s: float = 0.5) -> PhysicsTable:
    """The world on a physics table, after ``settle_s`` seconds of gravity and then until every object
    is still (at most ``SETTLE_MAX_S``): a banana dropped on its side rolls over in its first seconds,
    and an object still coming to rest when a grasp starts would count as one the grasp disturbed."""
    pb = _pybullet()
    client = pb.connect(pb.DIRECT)
    pb.setGravity(0, 0, -9.81, physicsClientId=client)
    pb.setTimeStep(TIME_STEP, physicsClientId=client)
    table = table_body(pb, client, collision=True)
    pb.changeDynamics(table, -1, lateralFriction=0.6, physicsClientId=client)
    bodies = {}
    for obj in world.objects:
        if obj.urdf is not None:  # its file's mass and collision mesh (a convex hull, as pybullet makes it)
            bodies[obj.id] = body = urdf_body(pb, obj, client, fixed=False)
            pb.changeDynamics(body, -1, lateralFriction=OBJECT_FRICTION, physicsClientId=client)
            continue
        body = pb.createMultiBody(
            baseMass=MASS_KG[obj.category.name],
            baseCollisionShapeIndex=collision_shape(pb, obj.category, client),
            baseVisualShapeIndex=visual_shape(pb, obj.category, obj.color, client),
            basePosition=list(obj.position),
            baseOrientation=pb.getQuaternionFromEuler([0, 0, obj.yaw]),
            baseInertialFramePosition=list(centre_of_mass(obj.category)),
            physicsClientId=client,
        )
        pb.changeDynamics(
            body,
            -1,
            lateralFriction=OBJECT_FRICTION,
            spinningFriction=0.003,
            rollingFriction=0.002,
            physicsClientId=client,
        )
        bodies[obj.id] = body
    physics = PhysicsTable(pb, client, world, bodies)
    physics.step(int(settle_s / TIME_STEP))
    for _ in range(int((SETTLE_MAX_S - settle_s) / STILL_CHECK_S)):
        if physics.still():
            break
        physics.step(int(STILL_CHECK_S / TIME_STEP))
    return physics


def centre_of_mass(category: Category) -> np.ndarray:
    """Where its weight centres, from its footprint centre at the base: a shape of parts' volume-weighted
    centre (a teddy bear's body and head), else COM_HEIGHT up the middle."""
    parts = solid_parts(category.name, category.size)
    if parts is None:
        return np.array([0.0, 0.0, category.size[2] * COM_HEIGHT])
    volumes = np.array([4 / 3 * r**3 if h is None else r**2 * h for _, r, h in parts])
    return np.array([c for c, _, _ in parts]).T @ volumes / volumes.sum()


def collision_shape(pb, category: Category, client: int) -> int:
    """The solid the arm touches: a vessel's wall ring, a shape of parts' spheres and discs (a teddy bear
    sits on its seat and legs, and a hand closes round its head; one hull would fill between them), a
    mesh's or a shape's convex hull, or a box."""
    w, d, h = category.size
    parts = solid_parts(category.name, category.size)
    if parts is not None:
        return pb.createCollisionShapeArray(
            shapeTypes=[pb.GEOM_SPHERE if h is None else pb.GEOM_CYLINDER for _, _, h in parts],
            radii=[r for _, r, _ in parts],
            lengths=[h or 0.0 for _, _, h in parts],
            collisionFramePositions=[list(c) for c, _, _ in parts],
            physicsClientId=client,
        )
    if category.name in VESSELS:
        return _ring(pb, opening_radius(category), h, WALL_THICKNESS, client, base=min(w, d) / 2)
    if category.name in RINGS:
        return _ring(pb, min(w, d) / 2, h, min(w, d) * TORUS_TUBE, client, base=None)  # the tube
    hull = _hull(pb, category)
    if hull is not None:
        return pb.createCollisionShape(pb.GEOM_MESH, vertices=hull.tolist(), physicsClientId=client)
    return pb.createCollisionShape(
        pb.GEOM_BOX,
        halfExtents=[w / 2, d / 2, h / 2],
        collisionFramePosition=[0, 0, h / 2],
        physicsClientId=client,
    )


def _hull(pb, category: Category) -> np.ndarray | None:
    """Points whose convex hull is the solid of the very mesh or shape the camera sees (a carrot lies, a
    bear has a head), at the renderer's scale and placement; None for a box."""
    mesh = mesh_placement(pb, category)
    if mesh is not None:
        rotation = np.array(pb.getMatrixFromQuaternion(mesh.orientation)).reshape(3, 3)
        points = _mesh_points(mesh.path) * np.array(mesh.scale) @ rotation.T + np.array(mesh.offset)
    elif (shape := shape_mesh(category.name, category.size)) is not None:
        points = np.asarray(shape.vertices)
    else:
        return None
    return _support_points(points)


@lru_cache(maxsize=64)
def _mesh_points(path: str) -> np.ndarray:
    import trimesh

    return np.asarray(trimesh.load(path, force="mesh").convex_hull.vertices)


def _support_points(points: np.ndarray) -> np.ndarray:
    """The points farthest out in HULL_DIRECTIONS directions spread evenly over the sphere: their hull is
    within a fraction of a millimetre of the whole hull's, and a fruit's 5000 hull points become about a
    hundred, which makes contacts (every physics step, every object on the table) 2-3 times cheaper."""
    i = np.arange(HULL_DIRECTIONS) + 0.5
    polar, turn = np.arccos(1 - 2 * i / HULL_DIRECTIONS), np.pi * (1 + 5**0.5) * i
    directions = np.stack([np.cos(turn) * np.sin(polar), np.sin(turn) * np.sin(polar), np.cos(polar)], axis=1)
    return points[np.unique(np.argmax(points @ directions.T, axis=0))]


def opening_radius(category: Category) -> float:
    """Where a vessel's wall is taken, its rim: a shape of its own says how wide it is at the top (a
    vase's neck opens narrower than its belly), else the footprint's round."""
    w, d, h = category.size
    shape = shape_mesh(category.name, category.size)
    if shape is None:
        return min(w, d) / 2
    rim = shape.vertices[shape.vertices[:, 2] > 0.98 * h]
    return float(np.linalg.norm(rim[:, :2], axis=1).max())


def _ring(pb, radius: float, height: float, wall: float, client: int, base: float | None) -> int:
    """A ring of WALL_SEGMENTS boxes, open at the top and held by the rim; a vessel's stands on a base
    disc of radius ``base``."""
    floor = min(WALL_THICKNESS, height / 3) if base is not None else 0.0
    angles = np.arange(WALL_SEGMENTS) * 2 * np.pi / WALL_SEGMENTS
    r = radius - wall / 2
    chord = r * np.tan(np.pi / WALL_SEGMENTS) + wall / 2
    walls = [[wall / 2, chord, height / 2]] * WALL_SEGMENTS
    positions = [[r * np.cos(a), r * np.sin(a), height / 2] for a in angles]
    turns = [list(pb.getQuaternionFromEuler([0, 0, a])) for a in angles]
    if base is not None:
        return pb.createCollisionShapeArray(
            shapeTypes=[pb.GEOM_CYLINDER] + [pb.GEOM_BOX] * WALL_SEGMENTS,
            radii=[base] + [0.0] * WALL_SEGMENTS,
            lengths=[floor] + [0.0] * WALL_SEGMENTS,
            halfExtents=[[0, 0, 0], *walls],
            collisionFramePositions=[[0, 0, floor / 2], *positions],
            collisionFrameOrientations=[[0, 0, 0, 1], *turns],
            physicsClientId=client,
        )
    return pb.createCollisionShapeArray(
        shapeTypes=[pb.GEOM_BOX] * WALL_SEGMENTS,
        halfExtents=walls,
        collisionFramePositions=positions,
        collisionFrameOrientations=turns,
        physicsClientId=client,
    )
