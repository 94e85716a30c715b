"""The pointing pose on the simulated table: a gesture the Panda can hold, aimed at the object, not hiding it.

The node publishes ``~/point_pose`` (``seeask.robot.pointing``) from what depth measured; here the Panda
takes that pose (IK on the simulated arm, ``seeask.sim.arm.gesture``) and the checks read the gesture
the arm actually makes: its hand's ray against the world's true object centre, and what the robot's
camera still sees of the object with the arm in place.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from synthetic_rgbd import render_frames

import seeask
from seeask.robot.camera import load_camera
from seeask.robot.pointing import point_pose
from seeask.robot.rgbd import RGBDFrame, locate_objects
from seeask.robot.transform import load_transform

pytest.importorskip("pybullet", reason="the simulated arm needs pybullet (pip install -e '.[render]')")


@pytest.mark.parametrize("seed", [7, 3])
def test_the_arm_can_point_at_every_object_through_its_middle_without_hiding_it(tmp_path, seed):
    from seeask.sim.arm.gesture import show_pointing
    from seeask.sim.world.render import render
    from seeask.sim.world.tabletop import generate_world

    frames = render_frames(tmp_path, seed=seed)
    to_base = load_transform(json.loads((frames / "camera-to-base.json").read_text()))
    frame = RGBDFrame.read(frames / "depth-mm.png", load_camera(frames / "camera-mm.json"), to_base)
    scene = locate_objects(seeask.Scene.load(frames / "scene.json"), frame)
    world = generate_world(seed)
    seen = {oid: int(mask.sum()) for oid, mask in render(world).masks.items()}
    for obj in scene.objects:
        view = show_pointing(world, point_pose(scene, obj.id).base)
        assert view.reached, f"{obj.id}: no IK solution for the pointing pose"
        truth = world.objects[world.index(obj.id)]
        centre = np.array([*truth.position[:2], truth.position[2] + truth.category.size[2] / 2])
        miss = float(np.linalg.norm(np.cross(centre - view.hand, view.aim)))
        assert miss < 0.02 and (centre - view.hand) @ view.aim > 0.15, (obj.id, miss)
        assert view.visible[obj.id] >= 0.9 * seen[obj.id], (obj.id, view.visible[obj.id], seen[obj.id])
