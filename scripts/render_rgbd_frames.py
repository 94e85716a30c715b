"""Render a simulated table as an RGB-D camera would deliver it, with its depth in each common format.

    python scripts/render_rgbd_frames.py --seed 3 --out frames/

writes, for the world of that seed seen by the world's camera (640 x 480, f = 560 px):

* ``rgb.png`` and ``masks.png`` (pixel value k = objects[k-1]), ``scene.json`` (boxes of the visible
  pixels, no positions: what a detector gives);
* the same depth three times: ``depth-mm.png`` (16-bit millimetres, as RealSense tools write it),
  ``depth-tum.png`` (16-bit, 5000 per metre, as the TUM RGB-D benchmark writes it), ``depth-m.tiff``
  (32-bit float metres);
* ``camera-mm.json`` and ``camera-tum.json``: the CameraInfo of the camera, with the depth scale of each
  16-bit format; ``camera-to-base.json``: the camera's pose in a ROS-style base frame at the simulated
  Panda's base (x forward over the table, y to the robot's left, z up);
* ``truth.json``: each object's category, colour, size, and true footprint centre and base height in
  the world frame (x right, y away from the robot, z up), for checking what depth measures.

Needs the render extra (``pip install -e '.[render]'``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from PIL import Image

from seeask.sim.world.camera_rig import camera_model, camera_to_base
from seeask.sim.world.render import render
from seeask.sim.world.tabletop import IMAGE_H, IMAGE_W, World, generate_world


def camera_info(depth_scale: float | None = None, per_metre: float | None = None) -> dict:
    """The world camera's CameraInfo with a 16-bit format's scale (metres per unit, or units per metre)."""
    info = camera_model(depth_scale).to_dict()
    info["distortion_model"], info["d"] = "plumb_bob", [0.0] * 5  # as a driver publishes an ideal lens
    if per_metre is not None:
        info["depth_units_per_metre"] = per_metre
    return info


def write_frames(world: World, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    frame = render(world)
    rgb, masks = frame.rgb, frame.masks
    depth = np.nan_to_num(frame.depth, nan=0.0)  # nothing hit: no depth, as a camera reports it
    Image.fromarray(rgb).save(out / "rgb.png")
    Image.fromarray(np.rint(depth * 1000).astype(np.uint16)).save(out / "depth-mm.png")
    Image.fromarray(np.rint(np.clip(depth * 5000, 0, 65535)).astype(np.uint16)).save(out / "depth-tum.png")
    Image.fromarray(depth.astype(np.float32)).save(out / "depth-m.tiff")
    labels = np.zeros((IMAGE_H, IMAGE_W), dtype=np.uint8)
    objects, truth = [], {}
    for k, obj in enumerate(world.objects, start=1):
        mask = masks[obj.id]
        truth[obj.id] = {
            "label": obj.category.name,
            "color": obj.color,
            "position": list(obj.position),
            "size": list(obj.category.size),
            "pixels": int(mask.sum()),
        }
        if not mask.any():
            continue  # fully hidden: no detector would report it
        labels[mask] = k
        ys, xs = np.nonzero(mask)
        box = [float(xs.min()), float(ys.min()), float(xs.max() + 1), float(ys.max() + 1)]
        objects.append({"id": obj.id, "label": obj.category.name, "box": box, "mask_value": k})
    Image.fromarray(labels).save(out / "masks.png")
    scene = {"image": {"width": IMAGE_W, "height": IMAGE_H, "path": "rgb.png"}, "objects": objects}
    scene["masks"] = {"path": "masks.png", "encoding": "pixel value = objects[k].mask_value, 0 = table"}
    files = {
        "scene.json": scene,
        "camera-mm.json": camera_info(depth_scale=0.001),
        "camera-tum.json": camera_info(per_metre=5000.0),
        "camera-to-base.json": camera_to_base().to_dict(),
        "truth.json": truth,
    }
    for name, data in files.items():
        (out / name).write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--style", default="easy", choices=["easy", "severe"])
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    write_frames(generate_world(args.seed, style=args.style), args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
