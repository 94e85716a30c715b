"""The grasp planner on shapes it was never tuned on: every object of random-URDF tables, cleanly lifted?

Each world is ``seeask.sim.world.random_urdfs``' (pybullet's generated objects, scaled to tabletop
sizes). The detections are what a detector with perfect recall would give: the box of each object's
visible pixels in the rendered colour image, labelled ``object``, so what is measured is the planner and
the arm, not perception. Every visible object is grasped once, on the camera's noisy depth. A shape is
put in a kind by its true size as it lies (so a failure can be traced to the kind of shape): *flat*
(under 2 cm high), *wider than the hand* (its narrow side over 7.5 cm), *bar* (over twice as long as
wide) or *compact* (the rest).
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from seeask.scene import Scene
from seeask.sim.arm.grasp import PandaExecutor
from seeask.sim.world.random_urdfs import LABEL, generate_urdf_world
from seeask.sim.world.render import render
from seeask.sim.world.tabletop import IMAGE_H, IMAGE_W

KINDS = ("compact", "bar", "flat", "wider than the hand")
FLAT_M, WIDE_M, BAR_RATIO = 0.02, 0.075, 2.0
MIN_VISIBLE_PX = 30
BOX_MARGIN_PX = 2


def shape_kind(size) -> str:
    w, d, h = size
    narrow, long = min(w, d), max(w, d)
    if h < FLAT_M:
        return "flat"
    if narrow > WIDE_M:
        return "wider than the hand"
    return "bar" if long > BAR_RATIO * narrow else "compact"


def detected_scene(world) -> Scene:
    """A perfect detector's Scene of the world: visible boxes, the label ``object``, no positions."""
    masks = render(world).masks
    objects = []
    for obj in world.objects:
        mask = masks[obj.id]
        if mask.sum() < MIN_VISIBLE_PX:
            continue
        ys, xs = np.nonzero(mask)
        box = [
            float(max(xs.min() - BOX_MARGIN_PX, 0)),
            float(max(ys.min() - BOX_MARGIN_PX, 0)),
            float(min(xs.max() + 1 + BOX_MARGIN_PX, IMAGE_W)),
            float(min(ys.max() + 1 + BOX_MARGIN_PX, IMAGE_H)),
        ]
        objects.append({"id": obj.id, "label": LABEL, "box": box, "attributes": {"color": obj.color}})
    return Scene.from_dict({"image": {"width": IMAGE_W, "height": IMAGE_H}, "objects": objects})


def world_trials(seed: int, n_objects: int = 8) -> list[dict]:
    world = generate_urdf_world(seed, n_objects)
    scene = detected_scene(world)
    rows = []
    with PandaExecutor(world) as executor:
        for obj in scene.objects:
            truth = world.objects[world.index(obj.id)]
            start = time.perf_counter()
            result = executor.execute(scene, obj.id)
            rows.append(
                {
                    "world": seed,
                    "target": obj.id,
                    "urdf": truth.urdf.name,
                    "size_cm": [round(100 * v, 1) for v in truth.category.size],
                    "kind": shape_kind(truth.category.size),
                    "success": result.success,
                    "lifted": result.lifted,
                    "reason": result.reason,
                    "disturbed": len(result.disturbed_ids),
                    "grasp": result.plan.best.kind
                    if result.plan is not None and result.plan.graspable
                    else None,
                    "wall_s": round(time.perf_counter() - start, 2),
                    "detail": result.detail,
                }
            )
    return rows


def run_trials(seeds: list[int], n_objects: int, workers: int) -> list[dict]:
    if workers <= 1:
        return [row for s in seeds for row in world_trials(s, n_objects)]
    with ProcessPoolExecutor(workers) as pool:
        chunks = pool.map(world_trials, seeds, [n_objects] * len(seeds))
        return [row for chunk in chunks for row in chunk]
