"""Depth as a consumer RGB-D camera measures it: noisier with distance squared, missing at object edges.

pybullet's depth buffer is exact; a robot's camera is not. ``DepthNoise`` turns exact z-depth (metres)
into what an active-stereo camera such as Intel's RealSense D435 delivers, from how stereo measures
depth (Z = f B / disparity):

* **error growing with distance squared**: z-depth gets Gaussian noise of standard deviation
  ``Z**2 * subpixel / (focal_px * baseline_m)``, the depth RMS error formula of Grunnet-Jepsen,
  Sweetser and Woodfill, "Tuning depth cameras for best performance" (Intel RealSense white paper,
  rev. 2.0). The defaults are the D435's: 50 mm baseline, 848 px across a 90 degree field of view
  (focal 424 px), and the 0.08 px subpixel RMS the paper takes as typical: 3.8 mm at 1 m, 15 mm at
  2 m. Khoshelham and Elberink found the same quadratic growth for the Kinect ("Accuracy and resolution
  of Kinect depth data for indoor mapping applications", Sensors 12(2), 2012: a few millimetres near,
  about 4 cm at 5 m);
* **missing pixels at object edges**, two ways: the *occlusion band*, where the left imager (the depth
  image's reference) sees the background beside a nearer object but the right imager, ``baseline_m`` to
  its right, does not, so no match exists (the band left of every object is as wide as the disparity
  step at its edge, computed from the scene's own depth); and *edge dropout*, pixels next to a depth
  jump of more than ``edge_jump_m`` lost with probability ``edge_dropout`` (matching windows that
  straddle two surfaces fail; this rate is this model's choice, not a measured one);
* readings come in whole millimetres (the D400's default depth unit) and pixels with no surface are 0.

Missing pixels come back as NaN, as ``seeask.robot.depth_image.read_depth`` gives them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

D435_BASELINE_M = 0.050
D435_FOCAL_PX = 424.0  # 848 px across a 90 degree horizontal field of view
TYPICAL_SUBPIXEL = 0.08


@dataclass(frozen=True)
class DepthNoise:
    baseline_m: float = D435_BASELINE_M
    focal_px: float = D435_FOCAL_PX  # the depth imager's focal length, for the noise
    subpixel: float = TYPICAL_SUBPIXEL
    edge_jump_m: float = 0.02
    edge_dropout: float = 0.5
    unit_m: float = 0.001

    def sigma(self, z: np.ndarray) -> np.ndarray:
        """Standard deviation (metres) of a reading at z-depth ``z``."""
        return np.asarray(z) ** 2 * self.subpixel / (self.focal_px * self.baseline_m)

    def apply(self, depth: np.ndarray, image_focal_px: float, rng: np.random.Generator) -> np.ndarray:
        """Noisy (H, W) z-depth in metres (NaN: missing) from exact depth (NaN or 0: nothing there);
        ``image_focal_px`` is the focal length of the image the depth is registered to."""
        exact = np.where(np.isfinite(depth) & (depth > 0), depth, np.nan).astype(np.float64)
        missing = ~np.isfinite(exact) | self.occluded(exact, image_focal_px) | self._dropped(exact, rng)
        noisy = exact + rng.normal(size=exact.shape) * self.sigma(np.nan_to_num(exact))
        noisy = np.round(noisy / self.unit_m) * self.unit_m
        noisy[missing | (noisy <= 0)] = np.nan
        return noisy.astype(np.float32)

    def occluded(self, depth: np.ndarray, focal_px: float) -> np.ndarray:
        """Pixels the right imager cannot see: a pixel u of a row lands at u - d(u) in the right image,
        and is hidden when a pixel to its right lands at or left of it (a nearer surface covers it)."""
        disparity = np.nan_to_num(focal_px * self.baseline_m / depth, nan=0.0)
        columns = np.arange(depth.shape[1], dtype=np.float64)
        right = np.where(np.isfinite(depth), columns - disparity, np.inf)
        # the leftmost landing of any pixel further right in the row
        ahead = np.minimum.accumulate(right[:, ::-1], axis=1)[:, ::-1]
        ahead = np.concatenate([ahead[:, 1:], np.full((depth.shape[0], 1), np.inf)], axis=1)
        return np.isfinite(depth) & (ahead < right - 0.5)

    def _dropped(self, depth: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        filled = np.nan_to_num(depth, nan=0.0)
        jump = np.zeros(depth.shape, dtype=bool)
        dx = np.abs(np.diff(filled, axis=1)) > self.edge_jump_m
        dy = np.abs(np.diff(filled, axis=0)) > self.edge_jump_m
        jump[:, 1:] |= dx
        jump[:, :-1] |= dx
        jump[1:, :] |= dy
        jump[:-1, :] |= dy
        return jump & (rng.random(depth.shape) < self.edge_dropout)


CONSUMER_DEPTH = DepthNoise()
