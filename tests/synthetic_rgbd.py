"""Synthetic RGB-D frames with exact answers: boxes of known size on a table, ray-cast from a tilted camera;
and rendered simulator frames, written by ``scripts/render_rgbd_frames.py`` as a user would run it.

The ray caster is the test's own (slab intersection of each pixel's ray with axis-aligned boxes and the
table plane z = 0), sharing nothing with the code under test. World frame: x right, y away from the
camera's foot, z up; the camera stands at ``CAMERA`` and looks at ``LOOK_AT``.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

W, H, F = 320, 240, 260.0
CX, CY = W / 2 - 0.5, H / 2 - 0.5
CAMERA = np.array([0.0, 0.0, 0.9])
LOOK_AT = np.array([0.0, 0.6, 0.0])


def world_to_camera() -> np.ndarray:
    """Rows: the optical frame's x (right), y (down), z (forward) in world coordinates."""
    forward = (LOOK_AT - CAMERA) / np.linalg.norm(LOOK_AT - CAMERA)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    return np.stack([right, np.cross(forward, right), forward])


def camera_info(**extra) -> dict:
    return {"width": W, "height": H, "k": [F, 0, CX, 0, F, CY, 0, 0, 1], "distortion_model": "none", **extra}


def ray_cast(boxes: list[tuple[tuple[float, float, float], tuple[float, float, float]]]) -> np.ndarray:
    """(H, W) z-depth in metres of the table and ``boxes`` ((x, y, base z), (size x, y, z)); NaN: no hit."""
    rotation = world_to_camera()
    vs, us = np.mgrid[0:H, 0:W].astype(float)
    rays = np.stack([(us - CX) / F, (vs - CY) / F, np.ones_like(us)], axis=-1)  # z = 1: t is z-depth
    directions = rays @ rotation
    with np.errstate(divide="ignore", invalid="ignore"):
        best = np.where(directions[..., 2] < 0, -CAMERA[2] / directions[..., 2], np.nan)
        for (x, y, z), (sx, sy, sz) in boxes:
            lo = np.array([x - sx / 2, y - sy / 2, z]) - CAMERA
            hi = np.array([x + sx / 2, y + sy / 2, z + sz]) - CAMERA
            t1, t2 = lo / directions, hi / directions
            near = np.nanmax(np.minimum(t1, t2), axis=-1)
            far = np.nanmin(np.maximum(t1, t2), axis=-1)
            hit = (far >= near) & (near > 0) & ~(near >= best)
            best = np.where(hit, near, best)
    return best


def pixel_box(box, margin: float = 2.0) -> list[float]:
    """The image box of a world box ((x, y, z), (sx, sy, sz)), widened by ``margin`` pixels."""
    (x, y, z), (sx, sy, sz) = box
    corners = np.array(
        [[x + a * sx / 2, y + b * sy / 2, z + c * sz] for a in (-1, 1) for b in (-1, 1) for c in (0, 1)]
    )
    cam = (corners - CAMERA) @ world_to_camera().T
    uv = np.stack([F * cam[:, 0] / cam[:, 2] + CX, F * cam[:, 1] / cam[:, 2] + CY], axis=1)
    lo = np.maximum(uv.min(axis=0) - margin, 0)
    hi = np.minimum(uv.max(axis=0) + margin, [W, H])
    return [float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])]


def render_frames(out: Path, seed: int) -> Path:
    """The rendered RGB-D files of world ``seed`` in ``out`` (skips the test without the render extra)."""
    pytest.importorskip("pybullet", reason="rendering needs the render extra")
    script = ROOT / "scripts" / "render_rgbd_frames.py"
    path = os.pathsep.join(
        p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p
    )  # this checkout's seeask
    subprocess.run(
        [sys.executable, str(script), "--seed", str(seed), "--out", str(out)],
        check=True,
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": path},
    )
    return out
