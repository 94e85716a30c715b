"""How a simulated person reads the robot pointing: a direction seen with an error, the object nearest it.

The robot points from its gripper, held at ``POINTING_ORIGIN`` (above the middle of the table's near
edge), toward the 3D position of the detection it means. A person sees that direction (``Gesture``: the
origin and the point, never the detection's id) with Gaussian angular error, independent horizontally
and vertically, of ``PUBLISHED_ERROR_DEG`` by default: Bangerter & Oppenheimer (2006, "Accuracy in
detecting referents of pointing gestures unaccompanied by language", Gesture 6(1)) had one person of a
pair point at one of 70 targets on a horizontal or a vertical line and the other guess which; their
abstract gives the observers' error as about 3 degrees in both conditions. Only the abstract could be
read here, not whether 3 degrees is a mean absolute error or a deviation, so it is taken as the standard
deviation on each axis (docs/users.md says what was verified; a mean absolute error of 3 degrees would
mean 3.8). Their observers' systematic biases (Herbort & Kunde 2016) are not modelled.

Reading a gesture, the person follows the perceived ray down to the height the robot points at (the
table, or the top of a tray) and takes the object whose body (its upright footprint box, from its base to
its top) lies nearest that spot; of bodies at the spot (within ``TOUCH_M``), the one on top (a cup on
its tray). Every object whose body is within one standard deviation of the spot, seen from the gripper,
lies in the error cone: when the person's target and another object both do, they cannot tell which is
meant (whether they say so is their profile's ``gesture_doubt``). A spot more than ``MISS_M`` from every
body, with nothing else in the cone, is the bare table: the robot points at nothing (a false
detection). At zero error the ray is exact.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from seeask.sim.users.user_geometry import Layout
from seeask.sim.world.tabletop import POINTING_ORIGIN

PUBLISHED_ERROR_DEG = 3.0  # Bangerter & Oppenheimer (2006): about 3 degrees, horizontally and vertically
MISS_M = 0.02  # a spot this far from every object's body is the bare table
TOUCH_M = 0.01  # an object this near the pointed spot is at it (the reported height errs by ~0.5 cm)


@dataclass(frozen=True)
class Gesture:
    """What a person sees of the robot pointing: from where (the gripper) toward which point on the table
    (the pointed detection's 3D position, in the table frame: x right, y away from the robot, z up)."""

    target: tuple[float, float, float]
    origin: tuple[float, float, float] = POINTING_ORIGIN


@dataclass(frozen=True)
class PointingReading:
    """What a person takes a gesture to point at: the nearest object (None: nothing), and every object
    in the error cone, nearest first."""

    nearest: int | None
    in_cone: tuple[int, ...]


def perceived_direction(gesture: Gesture, error_deg: float, rng: np.random.Generator) -> np.ndarray:
    """The unit direction a person sees, off the true one by Gaussian errors in azimuth and elevation
    (none drawn at zero error, so the person's random stream is left as it was)."""
    d = np.asarray(gesture.target, dtype=float) - np.asarray(gesture.origin, dtype=float)
    d /= np.linalg.norm(d)
    if error_deg == 0:
        return d
    azimuth, elevation = np.arctan2(d[1], d[0]), np.arcsin(np.clip(d[2], -1.0, 1.0))
    azimuth, elevation = np.array([azimuth, elevation]) + np.radians(rng.normal(0.0, error_deg, 2))
    return np.array(
        [np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)]
    )


def read_pointing(
    layout: Layout, gesture: Gesture, direction: np.ndarray, cone_deg: float
) -> PointingReading:
    """The objects a ray from the gesture's origin along ``direction`` points at (module docstring)."""
    origin = np.asarray(gesture.origin, dtype=float)
    drop = origin[2] - gesture.target[2]
    if direction[2] >= 0 or drop <= 0:  # seen pointing over the table, not down at it
        return PointingReading(None, ())
    spot = origin + direction * drop / -direction[2]  # where the ray meets the height pointed at
    c, s = np.cos(layout.yaw), np.sin(layout.yaw)
    d = spot[:2] - layout.xy
    local = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)  # footprint frame
    inside = np.clip(local, -layout.half, layout.half)  # the footprint's point nearest the spot
    out_xy = np.linalg.norm(local - inside, axis=1)
    out_z = np.maximum(np.maximum(layout.base - spot[2], spot[2] - layout.top), 0.0)
    gap_m = np.hypot(out_xy, out_z)  # how far the spot lies from each body (an upright box)
    near = layout.xy + np.stack([c * inside[:, 0] - s * inside[:, 1], s * inside[:, 0] + c * inside[:, 1]], 1)
    to_body = np.column_stack([near, np.clip(spot[2], layout.base, layout.top)]) - origin
    cos = to_body @ (spot - origin) / (np.linalg.norm(to_body, axis=1) * np.linalg.norm(spot - origin))
    gap_deg = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))  # seen from the gripper
    radial = np.linalg.norm(d, axis=1)
    at_spot = gap_m <= TOUCH_M
    # of the bodies at the spot, the one on top (a cup on its tray), else the nearest body
    order = np.lexsort((radial, np.where(at_spot, -layout.base, gap_m), ~at_spot))
    nearest = int(order[0])
    in_cone = [int(i) for i in order if i == nearest or (cone_deg > 0 and gap_deg[i] <= cone_deg)]
    if gap_m[nearest] > MISS_M and len(in_cone) == 1 and gap_deg[nearest] > cone_deg:
        return PointingReading(None, ())
    return PointingReading(nearest, tuple(in_cone))
