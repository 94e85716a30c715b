"""A tabletop of objects no part of SeeAsk was tuned on: pybullet_data's ``random_urdfs``.

pybullet ships 1,000 procedurally generated objects (``pybullet_data/random_urdfs/000`` ... ``999``: a
mesh, its colour and a 0.1 kg mass each; irregular blobs, bars, rings and slabs made for grasping
research). ``generate_urdf_world(seed)`` draws ``n_objects`` of them, scales each so its longest side is
``SIDE_M`` (drawn per object; as shipped they are 10-17 cm, most wider than a parallel hand opens, and
the scale is what makes them tabletop things), lets it come to rest alone on a plane to find how it lies,
and places them apart on the table at random turns. The result is an ordinary ``World``: every object is
labelled ``object`` (there is no category to name), coloured by the SeeAsk colour nearest its own, and
rendered and simulated from its URDF (``seeask.sim.world.render``, ``seeask.sim.arm.physics``), so the
camera sees and the arm touches the shipped mesh. The perception benchmark can use these worlds for
detection recall, the grasp benchmark for the planner on unseen shapes (``seeask bench urdf-grasping``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from seeask.sim.world.catalogue import Category
from seeask.sim.world.tabletop import TrueObject, World, place_footprints
from seeask.vocabulary import COLOR_RGB

N_URDFS = 1000
SIDE_M = (0.05, 0.12)  # the longest side of a placed object, drawn uniformly per object
REST_S = 2.0
LABEL = "object"


@dataclass(frozen=True)
class UrdfShape:
    """One random URDF as it lies on a table: the file, its scale, the orientation it rests in, and (in
    that orientation, before any turn about z) its size and the offset from the link's origin to its
    footprint centre at the base."""

    index: int
    path: str
    scale: float
    rest: tuple[float, float, float, float]  # quaternion x, y, z, w
    size: tuple[float, float, float]
    offset: tuple[float, float, float]
    rgb: tuple[float, float, float]  # its own colour, 0-1

    @property
    def name(self) -> str:
        return f"random_urdfs/{self.index:03d}"


def urdf_path(index: int) -> Path:
    import pybullet_data

    if not 0 <= index < N_URDFS:
        raise ValueError(f"random_urdfs has objects 0-{N_URDFS - 1}, not {index}")
    name = f"{index:03d}"
    return Path(pybullet_data.getDataPath()) / "random_urdfs" / name / f"{name}.urdf"


@lru_cache(maxsize=256)
def urdf_shape(index: int, side_m: float) -> UrdfShape:
    """How random URDF ``index``, scaled so its longest side is ``side_m``, rests on a plane."""
    import pybullet as pb

    path = str(urdf_path(index))
    client = pb.connect(pb.DIRECT)
    try:
        probe = pb.loadURDF(path, physicsClientId=client)
        vertices = _vertices(pb, probe, client)
        scale = side_m / float(np.max(np.ptp(vertices, axis=0)))
        pb.removeBody(probe, physicsClientId=client)
        pb.setGravity(0, 0, -9.81, physicsClientId=client)
        pb.createMultiBody(
            0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client), physicsClientId=client
        )
        body = pb.loadURDF(path, [0, 0, side_m], globalScaling=scale, physicsClientId=client)
        for _ in range(int(REST_S * 240)):
            pb.stepSimulation(physicsClientId=client)
        _, rest = pb.getBasePositionAndOrientation(body, physicsClientId=client)
        rgb = tuple(float(c) for c in pb.getVisualShapeData(body, physicsClientId=client)[0][7][:3])
    finally:
        pb.disconnect(client)
    rotation = np.array(pb.getMatrixFromQuaternion(rest)).reshape(3, 3)
    turned = vertices @ rotation.T  # the mesh in the link frame, turned as it rests
    scale = side_m / float(np.max(np.ptp(turned, axis=0)))  # how it lies does not depend on its scale
    placed = turned * scale
    lo, hi = placed.min(axis=0), placed.max(axis=0)
    footprint = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    offset = rotation.T @ footprint  # in the link's own frame
    size = tuple(float(v) for v in hi - lo)
    return UrdfShape(index, path, scale, tuple(rest), size, tuple(float(v) for v in offset), rgb)


def _vertices(pb, body: int, client: int) -> np.ndarray:
    """The body's visual mesh vertices in its link frame (at the URDF's own scale)."""
    import trimesh

    data = pb.getVisualShapeData(body, physicsClientId=client)[0]
    mesh_scale, mesh_file = np.array(data[3]), data[4].decode() if isinstance(data[4], bytes) else data[4]
    return np.asarray(trimesh.load(mesh_file, force="mesh").vertices) * mesh_scale


def nearest_color(rgb) -> str:
    """The SeeAsk colour name nearest ``rgb`` (0-1) in RGB."""
    names = list(COLOR_RGB)
    table = np.array([COLOR_RGB[n] for n in names], dtype=float) / 255.0
    return names[int(np.argmin(np.linalg.norm(table - np.asarray(rgb), axis=1)))]


def generate_urdf_world(seed: int, n_objects: int = 8) -> World:
    """A seeded table of ``n_objects`` random URDFs (the module docstring)."""
    rng = np.random.default_rng([seed, URDF_STREAM])
    indices = rng.choice(N_URDFS, size=n_objects, replace=False)
    shapes = [urdf_shape(int(i), round(float(rng.uniform(*SIDE_M)), 3)) for i in indices]
    yaws = rng.uniform(-np.pi, np.pi, n_objects)
    placed = place_footprints(rng, [s.size for s in shapes])
    objects = []
    for k, (shape, yaw, (x, y)) in enumerate(zip(shapes, yaws, placed, strict=True)):
        color = nearest_color(shape.rgb)
        category = Category(LABEL, shape.size, (color,), None)
        objects.append(
            TrueObject(f"object-{k + 1}", category, color, (float(x), float(y), 0.0), float(yaw), urdf=shape)
        )
    return World(seed, tuple(objects))


URDF_STREAM = 1000  # tags these worlds' random stream apart from the catalogue worlds' of the same seed
