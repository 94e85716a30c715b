"""RGB-D in: camera models as ROS gives them, depth in each common format, and objects placed in metres."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from synthetic_rgbd import (
    CAMERA,
    CX,
    CY,
    F,
    H,
    W,
    camera_info,
    pixel_box,
    ray_cast,
    render_frames,
    world_to_camera,
)

import seeask
from seeask.errors import ImageError
from seeask.robot.camera import CameraModel, CameraModelError, from_intrinsics, load_camera
from seeask.robot.depth_image import read_depth
from seeask.robot.rgbd import RGBDFrame, locate_objects
from seeask.robot.transform import RigidTransform, load_transform

ROOT = Path(__file__).resolve().parent.parent
TALL = ((0.10, 0.60, 0.0), (0.06, 0.10, 0.12))  # a 6 x 10 x 12 cm box, 10 cm right of centre
LOW = ((-0.15, 0.50, 0.0), (0.08, 0.08, 0.05))


def scene_of(boxes, ids=None, margin=2.0, **extra) -> seeask.Scene:
    ids = ids or [f"box-{k + 1}" for k in range(len(boxes))]
    objects = [
        {"id": i, "label": "box", "box": pixel_box(b, margin)} | extra.get(i, {})
        for i, b in zip(ids, boxes, strict=True)
    ]
    return seeask.Scene.from_dict({"image": {"width": W, "height": H}, "objects": objects})


def camera(**extra) -> CameraModel:
    return load_camera(camera_info(depth_scale=0.001, **extra))


# -- camera models ------------------------------------------------------------------------------------


def test_a_camera_model_loads_from_every_shape_ros_writes(tmp_path):
    message = {
        "header": {"frame_id": "cam_optical"},
        "width": 640,
        "height": 480,
        "distortion_model": "plumb_bob",
        "d": [0.1, -0.2, 0.001, 0.002, 0.05],
        "k": [610.0, 0, 321.5, 0, 612.0, 244.25, 0, 0, 1],
        "depth_scale": 0.001,
    }
    ros1 = {k.upper() if k in ("d", "k") else k: v for k, v in message.items()}
    calibration = tmp_path / "calib.yaml"
    calibration.write_text(
        "image_width: 640\nimage_height: 480\ncamera_name: cam\n"
        "camera_matrix: {rows: 3, cols: 3, data: [610.0, 0, 321.5, 0, 612.0, 244.25, 0, 0, 1]}\n"
        "distortion_model: plumb_bob\n"
        "distortion_coefficients: {rows: 1, cols: 5, data: [0.1, -0.2, 0.001, 0.002, 0.05]}\n"
        "depth_scale: mm\n"
    )
    as_json = tmp_path / "camera.json"
    as_json.write_text(json.dumps(message))
    models = [load_camera(message), load_camera(ros1), load_camera(calibration), load_camera(as_json)]
    for model in models:
        assert (model.fx, model.fy, model.cx, model.cy) == (610.0, 612.0, 321.5, 244.25)
        assert model.distortion == (0.1, -0.2, 0.001, 0.002, 0.05) and model.depth_scale == 0.001
    assert models[0].frame_id == "cam_optical"
    assert load_camera(models[0].to_dict()) == models[0]  # the written shape reads back
    short = from_intrinsics("610,612,321.5,244.25", 640, 480, depth_scale="tum")
    assert short.depth_scale == pytest.approx(0.0002) and short.distortion_model == "none"
    assert load_camera({**message, "depth_scale": None, "depth_units_per_metre": 5000}).depth_scale == 0.0002
    assert load_camera(message, depth_scale="tum").depth_scale == 0.0002  # the flag beats the file


@pytest.mark.parametrize(
    "change, words",
    [
        ({"k": [610.0, 0, 321.5, 0, 612.0, 244.25, 0, 0]}, "k must hold 9 numbers"),
        ({"k": [610.0, 2.0, 321.5, 0, 612.0, 244.25, 0, 0, 1]}, "no skew"),
        ({"d": [0.1, 0.2]}, "plumb_bob takes 5 coefficients"),
        ({"distortion_model": "fisheye_x"}, "distortion_model 'fisheye_x' is not one of"),
        ({"width": 640.5}, "width must be a whole number"),
        ({"depth_scale": -1}, "depth_scale must be positive"),
        ({"depth_scale": "inches"}, "depth scale 'inches'"),
        ({"k": None, "fx": 500}, "needs K"),
    ],
)
def test_a_bad_camera_model_is_one_line_naming_the_field(change, words):
    message = {"width": 640, "height": 480, "distortion_model": "plumb_bob", "d": [0.0] * 5}
    message |= {"k": [610.0, 0, 321.5, 0, 612.0, 244.25, 0, 0, 1]}
    message |= change
    message = {k: v for k, v in message.items() if v is not None}
    with pytest.raises(CameraModelError, match="camera: .*" + words.replace("(", r"\(")):
        load_camera(message)


def test_rays_undo_plumb_bob_distortion():
    """A point projected by the textbook Brown-Conrady formula (written out here) lies on its pixel's ray."""
    k1, k2, p1, p2, k3 = 0.12, -0.25, 0.0015, -0.0008, 0.07
    model = load_camera(
        {"width": 640, "height": 480, "k": [600.0, 0, 320, 0, 600.0, 240, 0, 0, 1]}
        | {"distortion_model": "plumb_bob", "d": [k1, k2, p1, p2, k3]}
    )
    rng = np.random.default_rng(0)
    points = np.stack([rng.uniform(-0.3, 0.3, 50), rng.uniform(-0.2, 0.2, 50), rng.uniform(0.6, 1.2, 50)], 1)
    x, y = points[:, 0] / points[:, 2], points[:, 1] / points[:, 2]
    r2 = x * x + y * y
    radial = 1 + k1 * r2 + k2 * r2**2 + k3 * r2**3
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    pixels = np.stack([600 * xd + 320, 600 * yd + 240], axis=1)
    assert np.abs(model.undistort(pixels) - np.stack([x, y], 1)).max() < 1e-6
    assert np.abs(model.project(points) - pixels).max() < 1e-6
    straight = model.undistort(np.array([[320.0, 240.0]]))
    assert np.abs(straight).max() < 1e-9  # the principal point looks straight ahead


# -- depth images -------------------------------------------------------------------------------------


def test_each_depth_format_reads_as_the_same_metres(tmp_path):
    metres = np.full((H, W), 0.8123, dtype=np.float64)
    metres[10:20, 10:20] = 1.25
    metres[0, :5] = 0.0  # a stereo camera's hole
    Image.fromarray(np.rint(metres * 1000).astype(np.uint16)).save(tmp_path / "mm.png")
    Image.fromarray(np.rint(metres * 5000).astype(np.uint16)).save(tmp_path / "tum.png")
    Image.fromarray(metres.astype(np.float32)).save(tmp_path / "m.tiff")
    np.save(tmp_path / "m.npy", metres.astype(np.float32))
    realsense, tum = camera(), load_camera(camera_info(depth_units_per_metre=5000))
    read = {
        "mm": read_depth(tmp_path / "mm.png", realsense),
        "tum": read_depth(tmp_path / "tum.png", tum),
        "tiff": read_depth(tmp_path / "m.tiff", realsense),  # float depth is metres: the scale is not applied
        "npy": read_depth(tmp_path / "m.npy", tum),
    }
    for name, depth in read.items():
        assert depth.dtype == np.float32 and np.isnan(depth[0, :5]).all(), name
        assert np.nanmax(np.abs(depth - metres)) < 0.0006, name
    # the old guess (a maximum over 50 means millimetres) would have read TUM's units as 5x too far
    assert np.nanmax(np.asarray(Image.open(tmp_path / "tum.png"))) / 1000 > 4 * 1.25


def test_depth_that_cannot_be_read_right_is_refused(tmp_path):
    Image.fromarray(np.full((H, W), 800, np.uint16)).save(tmp_path / "mm.png")
    with pytest.raises(
        ImageError, match=r"no depth_scale: set it \(--depth-scale mm, or depth_scale 0\.001, for millimetres"
    ):
        read_depth(tmp_path / "mm.png", load_camera(camera_info()))
    Image.fromarray(np.full((H, W, 3), 80, np.uint8)).save(tmp_path / "rgb.png")
    with pytest.raises(ImageError, match="a RGB image is no depth image"):
        read_depth(tmp_path / "rgb.png", camera())
    with pytest.raises(ImageError, match="320 x 240 pixels, but the camera model is 640 x 480"):
        read_depth(tmp_path / "mm.png", from_intrinsics("500,500,320,240", 640, 480, 0.001))
    with pytest.raises(ImageError, match="no such depth image"):
        read_depth(tmp_path / "missing.png", camera())


# -- objects in metres --------------------------------------------------------------------------------


def test_a_box_of_known_size_is_placed_and_measured_within_a_centimetre():
    scene = scene_of([TALL, LOW])
    frame = RGBDFrame.read(np.rint(ray_cast([TALL, LOW]) * 1000).astype(np.uint16), camera())
    placed = locate_objects(scene, frame)
    for obj, ((x, y, z), size) in zip(placed.objects, [TALL, LOW], strict=True):
        assert obj.geometry["depth"] == "measured"
        assert np.abs(np.array(obj.position) - [x, y, z]).max() < 0.01, obj.id
        assert np.abs(np.array(obj.extent) - size).max() < 0.01, obj.id
        # the middle of the object in the camera's optical frame, as the camera sees it
        middle = (np.array([x, y, z + size[2] / 2]) - CAMERA) @ world_to_camera().T
        assert np.abs(np.array(obj.geometry["centre_camera"]) - middle).max() < 0.01
    assert placed.has_positions
    assert placed.to_dict()["table_frame"]["anchored_to"] == "camera"


def test_with_a_camera_to_base_transform_the_table_frame_is_the_robots():
    """The base stands 30 cm behind the camera's foot and faces +y (base x), as ROS's REP 103 has it."""
    base_origin = np.array([0.0, -0.3, 0.0])
    world_to_base = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    rotation = world_to_base @ world_to_camera().T
    to_base = RigidTransform(rotation, world_to_base @ (CAMERA - base_origin))
    assert np.allclose(load_transform(to_base.to_dict()).rotation, rotation, atol=1e-6)  # round trip
    frame = RGBDFrame.read(ray_cast([TALL]), camera(), to_base)
    obj = locate_objects(scene_of([TALL]), frame).objects[0]
    (x, y, z), size = TALL
    assert np.abs(np.array(obj.position) - [x, y + 0.3, z]).max() < 0.01  # y counts from the base
    middle_base = world_to_base @ (np.array([x, y, size[2] / 2]) - base_origin)
    assert np.abs(np.array(obj.geometry["centre_base"]) - middle_base).max() < 0.01


def test_a_box_without_depth_says_so_and_gets_no_position():
    depth = ray_cast([TALL, LOW])
    x0, y0, x1, y1 = (int(v) for v in pixel_box(LOW, margin=4))
    depth[y0:y1, x0:x1] = 0.0  # the camera saw nothing there (a black or shiny object)
    scene = scene_of([TALL, LOW], extra={"box-2": {"position": [0.0, 0.55, 0.0]}})  # a stale guess
    placed = locate_objects(scene, RGBDFrame.read(depth, camera()))
    lost = placed.objects[1]
    assert lost.position is None and "extent" not in placed.to_dict()["objects"][1]
    assert lost.geometry["depth"] == "unknown" and "0 of" in lost.geometry["reason"]
    assert "position" not in placed.to_dict()["objects"][1]  # the stale position is dropped, not kept
    assert placed.objects[0].geometry["depth"] == "measured"
    assert not placed.has_positions  # relations fall back to the boxes of every object


def test_background_in_the_box_is_not_the_object():
    """A loose box also holds table and the front of a neighbour; the object is what fills its middle."""
    neighbour = ((0.19, 0.55, 0.0), (0.08, 0.08, 0.15))
    depth = ray_cast([TALL, neighbour])
    loose = pixel_box(TALL, margin=14)
    scene = seeask.Scene.from_dict(
        {"image": {"width": W, "height": H}, "objects": [{"id": "target", "label": "box", "box": loose}]}
    )
    obj = locate_objects(scene, RGBDFrame.read(depth, camera())).objects[0]
    assert np.abs(np.array(obj.position) - TALL[0]).max() < 0.01
    assert np.abs(np.array(obj.extent) - TALL[1]).max() < 0.012


def test_a_box_of_bare_table_is_flat_not_an_object():
    empty = ((-0.05, 0.75, 0.0), (0.06, 0.06, 0.06))
    scene = scene_of([TALL, empty], ids=["box", "ghost"])
    obj = locate_objects(scene, RGBDFrame.read(ray_cast([TALL]), camera())).objects[1]
    assert obj.geometry["depth"] == "flat" and "stands more than" in obj.geometry["reason"]
    assert obj.position[2] == 0.0 and obj.extent[2] < 0.005


def test_a_mask_picks_the_object_even_when_a_neighbour_fills_the_box():
    front = ((0.10, 0.53, 0.0), (0.10, 0.04, 0.08))  # a low wide board touching the target's front
    depth = ray_cast([TALL, front])
    scene = scene_of([TALL], ids=["target"])
    boxed = locate_objects(scene, RGBDFrame.read(depth, camera())).objects[0]
    rotation = world_to_camera()
    vs, us = np.mgrid[0:H, 0:W].astype(float)
    points = np.stack([(us - CX) / F, (vs - CY) / F, np.ones_like(us)], -1) * depth[..., None]
    world = points @ rotation + CAMERA
    (x, y, _), (sx, sy, sz) = TALL
    inside = (np.abs(world[..., 0] - x) < sx / 2 + 1e-3) & (np.abs(world[..., 1] - y) < sy / 2 + 1e-3)
    mask = inside & (world[..., 2] > 1e-3)  # the target's own visible pixels
    masked = locate_objects(scene, RGBDFrame.read(depth, camera(), masks={"target": mask})).objects[0]
    assert np.abs(np.array(masked.position) - TALL[0]).max() < 0.01
    assert abs(masked.extent[2] - sz) < 0.01
    # without the mask the touching board joins the target in depth: what a mask is for
    assert boxed.extent[1] > TALL[1][1] + 0.02
    with pytest.raises(ImageError, match="the mask of target is"):
        RGBDFrame.read(depth, camera(), masks={"target": mask[:-1]})


def test_a_scene_placed_in_3d_saves_and_loads_without_warnings(tmp_path):
    placed = locate_objects(scene_of([TALL, LOW]), RGBDFrame.read(ray_cast([TALL, LOW]), camera()))
    placed.save(tmp_path / "scene.json")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = seeask.Scene.load(tmp_path / "scene.json")
    assert again.objects[0].position == placed.objects[0].position
    assert seeask.ground(again, "the box on the left")["box-2"] > 0.5  # relations read the positions


# -- a rendered simulator frame in each depth format --------------------------------------------------


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    return render_frames(tmp_path_factory.mktemp("rgbd-frames"), seed=3)


def test_a_rendered_frame_in_each_depth_format_gives_the_same_positions_within_a_centimetre(rendered):
    scene = seeask.Scene.load(rendered / "scene.json")
    truth = json.loads((rendered / "truth.json").read_text())
    formats = {
        "realsense mm": ("depth-mm.png", "camera-mm.json"),
        "tum 5000/m": ("depth-tum.png", "camera-tum.json"),
        "float metres": ("depth-m.tiff", "camera-mm.json"),
    }
    positions = {}
    for name, (depth, info) in formats.items():
        placed = locate_objects(scene, RGBDFrame.read(rendered / depth, load_camera(rendered / info)))
        assert all(o.geometry["depth"] == "measured" for o in placed.objects), name
        positions[name] = np.array([o.position for o in placed.objects])
    first = positions["realsense mm"]
    for name, found in positions.items():
        assert np.abs(found - first).max() < 0.01, name
    # and they are where the world put them (footprint centre, base height; the world frame is the table
    # frame below the camera)
    true = np.array([truth[o.id]["position"] for o in scene.objects])
    errors = np.linalg.norm(first - true, axis=1)
    assert np.median(errors) < 0.01 and errors.max() < 0.02, errors


def test_a_rendered_frame_with_the_robots_transform_gives_base_frame_centres(rendered):
    scene = seeask.Scene.load(rendered / "scene.json")
    truth = json.loads((rendered / "truth.json").read_text())
    to_base = load_transform(json.loads((rendered / "camera-to-base.json").read_text()))
    frame = RGBDFrame.read(rendered / "depth-mm.png", load_camera(rendered / "camera-mm.json"), to_base)
    placed = locate_objects(scene, frame)
    for obj in placed.objects:
        x, y, z = truth[obj.id]["position"]
        # the Panda's base: 8 cm into the table from the camera's foot, x forward (world y), y left
        assert np.abs(np.array(obj.position) - [x, y - 0.08, z]).max() < 0.02, obj.id
        centre = np.array(obj.geometry["centre_base"])
        assert np.abs(centre[:2] - [y - 0.08, -x]).max() < 0.02, obj.id


def test_seeask_perceive_places_the_detections_the_same_from_each_depth_format(rendered, monkeypatch, capsys):
    """The command line as a robot engineer runs it: the photo, its depth in each format and the camera
    (a CameraInfo file with the format's scale, or the short form with --depth-scale); the same
    detections land at the same 3D positions within 1 cm."""
    from test_cli import run_main

    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    to_base = str(rendered / "camera-to-base.json")
    runs = {
        "realsense mm": ["--depth", "depth-mm.png", "--camera", "camera-mm.json"],
        "tum 5000/m": ["--depth", "depth-tum.png", "--camera", "camera-tum.json"],
        "float metres": ["--depth", "depth-m.tiff", "--intrinsics", "560,560,319.5,239.5"],
        "short form mm": [
            "--depth",
            "depth-mm.png",
            "--intrinsics",
            "560,560,319.5,239.5",
            "--depth-scale",
            "mm",
        ],
    }
    placed = {}
    for name, options in runs.items():
        options = [str(rendered / o) if o.endswith((".png", ".json", ".tiff")) else o for o in options]
        out = rendered / f"perceived-{len(placed)}.json"
        args = ["perceive", str(rendered / "rgb.png"), *options, "--camera-to-base", to_base, "-o", str(out)]
        code, _, err = run_main(monkeypatch, capsys, *args)
        assert code == 0, (name, err)
        scene = seeask.Scene.load(out)
        placed[name] = {o.id: np.array(o.position) for o in scene.objects if o.position is not None}
        assert len(placed[name]) >= 5 and "centre_base" in scene.objects[0].geometry, name
    library = seeask.perceive(
        rendered / "rgb.png",
        depth=rendered / "depth-tum.png",
        camera=rendered / "camera-tum.json",
        camera_to_base=json.loads((rendered / "camera-to-base.json").read_text()),
    )  # the same through the library call
    placed["seeask.perceive"] = {
        o.id: np.array(o.position) for o in library.objects if o.position is not None
    }
    with pytest.raises(CameraModelError, match="camera model"):
        seeask.perceive(rendered / "rgb.png", depth=rendered / "depth-tum.png")
    first = placed["realsense mm"]
    for name, found in placed.items():
        assert found.keys() == first.keys(), name
        assert max(np.abs(found[k] - first[k]).max() for k in first) < 0.01, name
    code, _, err = run_main(
        monkeypatch, capsys, "perceive", str(rendered / "rgb.png"), "--depth", str(rendered / "depth-mm.png")
    )
    assert code == 2 and "--depth needs the camera" in err
    code, _, err = run_main(
        monkeypatch,
        capsys,
        "perceive",
        str(rendered / "rgb.png"),
        "--depth",
        str(rendered / "depth-mm.png"),
        "--intrinsics",
        "560,560,319.5,239.5",
    )
    assert code == 2 and "no depth_scale" in err and "Traceback" not in err
