"""GraspPlan and the poses handed to a robot: grasps planned from depth alone, pointing poses, transforms."""

from __future__ import annotations

import json

import numpy as np
import pytest
from synthetic_rgbd import CAMERA, camera_info, pixel_box, ray_cast, world_to_camera
from test_users import import_graph, reachable

import seeask
from seeask.robot.camera import load_camera
from seeask.robot.grasp_plan import GraspPlan
from seeask.robot.grasp_planner import STROKE_M, plan_grasp, stored_plan, with_grasp_plans
from seeask.robot.pointing import point_pose
from seeask.robot.rgbd import RGBDFrame, locate_objects
from seeask.robot.transform import (
    RigidTransform,
    TransformError,
    load_transform,
    matrix_to_quaternion,
    quaternion_to_matrix,
)

NARROW = ((0.10, 0.60, 0.0), (0.04, 0.12, 0.10))  # 4 cm across, 12 cm long, 10 cm high
WIDE = ((-0.15, 0.55, 0.0), (0.12, 0.12, 0.05))  # 12 cm both ways: wider than the hand opens
BASE_ORIGIN = np.array([0.0, -0.3, 0.0])
WORLD_TO_BASE = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # base x forward = world y


def placed(boxes, ids, detected=None):
    """The scene and frame of ray-cast ``boxes``; ``detected`` (default: all) are the detections' boxes."""
    to_base = RigidTransform(WORLD_TO_BASE @ world_to_camera().T, WORLD_TO_BASE @ (CAMERA - BASE_ORIGIN))
    frame = RGBDFrame.read(ray_cast(boxes), load_camera(camera_info()), to_base)
    seen = boxes if detected is None else detected
    objects = [{"id": i, "label": "box", "box": pixel_box(b)} for i, b in zip(ids, seen, strict=True)]
    scene = seeask.Scene.from_dict({"image": {"width": 320, "height": 240}, "objects": objects})
    return locate_objects(scene, frame), frame


def cup(x, y, size=0.08, height=0.10, wall=0.005):
    """An open box of four thin walls standing on the table, as ray_cast's boxes."""
    half = size / 2
    return [
        ((x, y - half + wall / 2, 0.0), (size, wall, height)),
        ((x, y + half - wall / 2, 0.0), (size, wall, height)),
        ((x - half + wall / 2, y, 0.0), (wall, size - 2 * wall, height)),
        ((x + half - wall / 2, y, 0.0), (wall, size - 2 * wall, height)),
    ]


def to_world_from_base(p):
    return WORLD_TO_BASE.T @ np.asarray(p) + BASE_ORIGIN


def test_a_top_grasp_closes_across_the_narrow_side_from_above():
    scene, frame = placed([NARROW, WIDE], ["narrow", "wide"])
    plan = plan_grasp(scene, frame, "narrow")
    assert plan.graspable and plan.base is not None and plan.camera is not None and plan.best.kind == "top"
    (x, y, _), (sx, _, sz) = NARROW
    grasp = to_world_from_base(plan.base.grasp.position)
    assert np.abs(grasp[:2] - [x, y]).max() < 0.01  # over the middle of its footprint
    assert abs(grasp[2] - (sz - 0.025)) < 0.01  # fingertips 2.5 cm below its top
    hand = plan.base.grasp.rotation
    down = WORLD_TO_BASE.T @ hand[:, 2]
    closing = WORLD_TO_BASE.T @ hand[:, 1]
    assert down @ [0, 0, -1] > 0.99  # the best grasp comes straight down
    assert abs(closing @ [1, 0, 0]) > 0.99  # the fingers close across x, its 4 cm side
    assert np.allclose(plan.base.approach, hand[:, 2], atol=1e-4)
    pre = to_world_from_base(plan.base.pre_grasp.position)
    assert np.allclose(pre, grasp + np.array([0, 0, 0.10]), atol=0.005)  # backed off 10 cm up the approach
    assert sx < plan.gripper_opening_m <= STROKE_M and 0 < plan.score <= 1
    # the camera-frame grasp is the same grasp: the camera's optical frame into the world
    in_camera = np.array(plan.camera.grasp.position) @ world_to_camera() + CAMERA
    assert np.allclose(in_camera, grasp, atol=1e-3)
    assert (
        plan.camera.grasp.frame_id == "camera_color_optical_frame" and plan.base.grasp.frame_id == "base_link"
    )
    # the alternatives: tilted away from the robot and the fingers the other way round, scored lower
    tilts = [np.degrees(np.arccos(-(WORLD_TO_BASE.T @ o.base.approach)[2])) for o in plan.options]
    assert sorted({round(t) for t in tilts}) == [0, 25, 45]
    assert all(a.score >= b.score for a, b in zip(plan.options, plan.options[1:], strict=False))


def test_an_open_top_is_taken_by_its_rim_nearest_the_robot():
    """Depth sees into an open box (a cup of four thin walls): the fingers straddle the near wall."""
    walls = cup(0.05, 0.55)
    whole = ((0.05, 0.55, 0.0), (0.08, 0.08, 0.10))
    scene, frame = placed(walls, ["a", "b", "c", "d"], detected=[whole] * 4)
    plan = plan_grasp(scene, frame, "a")
    assert plan.graspable and plan.best.kind == "rim", plan.detail
    assert "open at the top" in plan.detail
    grasp = to_world_from_base(plan.base.grasp.position)
    assert abs(grasp[1] - (0.55 - 0.04)) < 0.012  # on the wall nearest the robot (the base is at y -0.3)
    assert 0.06 < grasp[2] < 0.09  # 2 cm below the rim
    assert plan.gripper_opening_m < 0.05  # around the wall, not the whole cup
    solid = plan_grasp(*placed([whole], ["solid"]), "solid")
    assert solid.best.kind == "top"  # the same outline, closed: from above across it


def test_what_the_hand_cannot_take_gets_a_reason_not_a_pose():
    scene, frame = placed([NARROW, WIDE], ["narrow", "wide"])
    wide = plan_grasp(scene, frame, "wide")
    assert not wide.graspable and wide.camera is None and wide.base is None and wide.score == 0.0
    measured = float(wide.reason.split()[2])  # "too wide: 11.5 cm across ..."
    assert wide.reason.startswith("too wide:") and abs(measured - 12) < 1
    assert f"opens {STROKE_M * 100:.0f} cm" in wide.reason
    depth = ray_cast([NARROW, WIDE])
    x0, y0, x1, y1 = (int(v) for v in pixel_box(NARROW, 4))
    depth[y0:y1, x0:x1] = np.nan
    blind = RGBDFrame(depth.astype(np.float32), frame.camera, frame.camera_to_base)
    scene = locate_objects(scene, blind)
    lost = plan_grasp(scene, blind, "narrow")
    assert not lost.graspable and lost.reason.startswith("its depth is unknown")


def test_a_hand_that_would_meet_a_neighbour_is_ranked_after_the_clear_ones():
    """A tall board between the robot and the target: straight down the hand keeps clear of it, tilted
    towards the robot (to reach farther) the palm would meet it, so those grasps come last."""
    target = ((0.0, 0.6, 0.0), (0.03, 0.12, 0.04))
    board = ((0.0, 0.50, 0.0), (0.16, 0.02, 0.15))
    scene, frame = placed([target, board], ["target", "board"])
    plan = plan_grasp(scene, frame, "target")
    assert plan.best.clear and not all(o.clear for o in plan.options)
    assert all(a.clear or not b.clear for a, b in zip(plan.options, plan.options[1:], strict=False))
    blocked = [o for o in plan.options if not o.clear]
    assert all((WORLD_TO_BASE.T @ o.base.approach)[2] > -0.95 for o in blocked)  # the tilted ones


def test_a_grasp_plan_is_plain_data_that_round_trips():
    scene, frame = placed([NARROW], ["narrow"])
    plan = plan_grasp(scene, frame, "narrow")
    again = GraspPlan.from_dict(json.loads(json.dumps(plan.to_dict())))
    assert again == plan and len(again.options) > 1
    refused = GraspPlan.refused("cup-1", "too wide", "test")
    assert GraspPlan.from_dict(refused.to_dict()) == refused and not refused.to_dict()["graspable"]
    with pytest.raises(ValueError, match="a reason and no poses"):
        GraspPlan("cup-1", plan.options, "too wide", "test")
    with pytest.raises(ValueError, match="positive gripper opening"):
        GraspPlan("cup-1", (), None, "test")
    kept = with_grasp_plans(scene, frame)  # a scene carries every object's plan, as a photo session does
    assert stored_plan(seeask.Scene.from_dict(kept.to_dict()), "narrow").best == plan.best
    assert stored_plan(scene, "narrow") is None


def test_the_pointing_pose_aims_through_the_object_from_beside_the_line_of_sight():
    scene, _ = placed([NARROW, WIDE], ["narrow", "wide"])
    for target, ((x, y, z), size) in zip(["narrow", "wide"], [NARROW, WIDE], strict=True):
        pose = point_pose(scene, target)
        hand = to_world_from_base(pose.base.position)
        aim = WORLD_TO_BASE.T @ pose.base.rotation[:, 2]
        middle = np.array([x, y, z + size[2] / 2])
        miss = np.linalg.norm(np.cross(middle - hand, aim))  # the ray's distance from the object's middle
        assert miss < 0.01 and (middle - hand) @ aim > 0.2  # it points at it, from 22 cm away
        sight = (middle - CAMERA) / np.linalg.norm(middle - CAMERA)
        off_sight = np.linalg.norm(np.cross(hand - CAMERA, sight))
        assert off_sight > 0.1  # the hand stands well off the camera's line of sight to the object
        assert middle[2] + 0.05 < hand[2] < middle[2] + 0.1  # a little above it: low, under the sight line
        assert (hand[0] - x) * x < 0  # on its side towards the middle of the table
        camera_hand = np.array(pose.camera.position) @ world_to_camera() + CAMERA
        assert np.allclose(camera_hand, hand, atol=1e-3)


def test_quaternions_and_transforms_in_the_shapes_ros_uses():
    rng = np.random.default_rng(1)
    for _ in range(50):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        r = quaternion_to_matrix(q)
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-9) and np.linalg.det(r) > 0
        back = matrix_to_quaternion(r)
        assert np.allclose(back, q if q[3] >= 0 else -q, atol=1e-9)
    # a quarter turn about z: x goes to y
    quarter = [0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]
    as_list = load_transform([1.0, 2.0, 3.0, *quarter])
    as_dict = load_transform(
        {"translation": {"x": 1.0, "y": 2.0, "z": 3.0}, "rotation": dict(zip("xyzw", quarter, strict=True))}
    )
    matrix = np.eye(4)
    matrix[:3, :3], matrix[:3, 3] = as_list.rotation, [1, 2, 3]
    for t in (as_list, as_dict, load_transform(matrix.tolist())):
        assert np.allclose(t.apply([1.0, 0.0, 0.0]), [1.0, 3.0, 3.0])
    with pytest.raises(TransformError, match="unit length"):
        load_transform([0, 0, 0, 0, 0, 0, 2.0])
    with pytest.raises(TransformError, match="not a rotation"):
        load_transform(np.diag([1.0, 1.0, -1.0, 1.0]).tolist())
    with pytest.raises(TransformError, match="7 numbers"):
        load_transform([1, 2, 3])


def test_the_robot_package_knows_nothing_of_the_simulator_or_the_apps():
    """What a real robot runs imports no simulator constant and no application code, at any depth."""
    graph = import_graph()
    robot = [name for name in graph if name.startswith("seeask.robot")]
    assert "seeask.robot.grasp_planner" in robot and "seeask.robot.rgbd" in robot
    for module in robot:
        for reached, chain in reachable(graph, module).items():
            assert not reached.startswith(("seeask.sim", "seeask.app")), " -> ".join(chain)
