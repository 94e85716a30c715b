"""The simulated camera's depth: exact from the renderer, then noisy as a consumer RGB-D camera's."""

from __future__ import annotations

import numpy as np
import pytest

from seeask.sim.world.depth_noise import CONSUMER_DEPTH, DepthNoise


def plane_with_block(z_table: float = 1.2, z_block: float = 0.9) -> np.ndarray:
    depth = np.full((120, 160), z_table)
    depth[40:80, 60:100] = z_block
    return depth


def test_the_error_grows_with_distance_squared_as_the_d435_formula_says():
    rng = np.random.default_rng(0)
    spread = {}
    for z in (0.5, 1.0, 2.0):
        flat = np.full((200, 200), z)
        spread[z] = float(np.nanstd(CONSUMER_DEPTH.apply(flat, 424.0, rng)))
    # RMS = Z^2 * subpixel / (focal * baseline): 3.8 mm at 1 m, four times that at 2 m
    assert spread[1.0] == pytest.approx(1.0 * 0.08 / (424 * 0.05), rel=0.15)
    assert spread[2.0] / spread[1.0] == pytest.approx(4.0, rel=0.15)
    assert spread[0.5] < spread[1.0] < spread[2.0]


def test_pixels_go_missing_left_of_a_nearer_object_and_along_its_edges():
    depth = plane_with_block()
    noisy = DepthNoise(edge_dropout=0.0).apply(depth, 560.0, np.random.default_rng(1))
    missing = ~np.isfinite(noisy)
    # the occlusion band: the right imager, 5 cm to the right, cannot see the table just left of the block
    band = 560 * 0.05 * (1 / 0.9 - 1 / 1.2)  # the disparity step at the block's edge: 7.8 px
    row = missing[60]
    assert row[60 - int(band) + 1 : 60].all() and not row[: 60 - int(band) - 2].any()
    assert not row[61:100].any() and not row[101:].any()  # the block itself and right of it are seen
    dropped = DepthNoise().apply(depth, 560.0, np.random.default_rng(1))
    edge = ~np.isfinite(dropped[40:80, 99:101])
    assert 0.2 < edge.mean() < 0.8  # about half the pixels along the block's right edge are lost
    assert np.isfinite(dropped[50:70, 70:90]).all()  # away from edges nothing is lost


def test_readings_are_whole_millimetres_and_nothing_hit_stays_missing():
    depth = plane_with_block()
    depth[:5] = np.nan  # the sky: nothing there
    noisy = CONSUMER_DEPTH.apply(depth, 560.0, np.random.default_rng(2))
    seen = noisy[np.isfinite(noisy)]
    assert np.allclose(seen * 1000, np.round(seen * 1000), atol=1e-3)
    assert not np.isfinite(noisy[:5]).any()
    again = CONSUMER_DEPTH.apply(depth, 560.0, np.random.default_rng(2))
    assert np.array_equal(np.isfinite(noisy), np.isfinite(again))  # a seed gives the same frame


def test_a_rendering_carries_the_exact_depth_of_the_world():
    pytest.importorskip("pybullet", reason="rendering needs the render extra")
    from seeask.sim.world.camera_rig import camera_model
    from seeask.sim.world.render import render
    from seeask.sim.world.tabletop import CAMERA_POSITION, CAMERA_TARGET, generate_world

    frame = render(generate_world(3))
    camera = camera_model()
    assert frame.depth.shape == (camera.height, camera.width)
    # the optical axis meets the table at the camera's target: its z-depth is the distance there
    middle = frame.depth[
        camera.height // 2 - 1 : camera.height // 2 + 1, camera.width // 2 - 1 : camera.width // 2 + 1
    ]
    expected = float(np.linalg.norm(CAMERA_TARGET - CAMERA_POSITION))
    on_table = not any(m[camera.height // 2, camera.width // 2] for m in frame.masks.values())
    if on_table:
        assert np.abs(middle - expected).max() < 0.005
    assert np.isnan(frame.depth[0]).all()  # above the table's far edge: nothing hit
