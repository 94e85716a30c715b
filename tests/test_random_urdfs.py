"""Tables of pybullet's random URDFs: objects no part of SeeAsk was tuned on, resting where the world says."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pybullet", reason="random URDF worlds need pybullet (pip install -e '.[render]')")

from seeask.sim.world.random_urdfs import LABEL, SIDE_M, generate_urdf_world


def test_a_random_urdf_world_is_seeded_sized_for_a_table_and_drawn_from_the_shipped_files():
    world = generate_urdf_world(4, n_objects=6)
    again = generate_urdf_world(4, n_objects=6)
    assert [(o.urdf.name, o.position, o.yaw) for o in world.objects] == [
        (o.urdf.name, o.position, o.yaw) for o in again.objects
    ]
    assert len({o.urdf.name for o in world.objects}) == 6
    for obj in world.objects:
        assert obj.category.name == LABEL and obj.urdf.path.endswith(".urdf")
        w, d, h = obj.category.size
        assert SIDE_M[0] - 0.005 <= max(w, d, h) <= SIDE_M[1] + 0.005  # its longest side, as scaled
    assert generate_urdf_world(5, n_objects=6).objects[0].urdf.name != world.objects[0].urdf.name


def test_the_objects_rest_where_the_world_puts_them_and_the_camera_sees_each():
    from seeask.sim.arm.grasp import _tilt
    from seeask.sim.arm.physics import build_table
    from seeask.sim.world.render import render

    world = generate_urdf_world(2, n_objects=6)
    table = build_table(world)
    try:
        for obj in world.objects:
            position, orientation = table.pose(obj.id)
            assert np.linalg.norm(position - np.array(obj.position)) < 0.015, obj.id
            start = table.pb.getQuaternionFromEuler([0, 0, obj.yaw])
            _, rest = table.pb.multiplyTransforms([0, 0, 0], start, [0, 0, 0], obj.urdf.rest)
            assert np.degrees(_tilt(rest, orientation)) < 10, obj.id  # it lies as it came to rest alone
    finally:
        table.close()
    masks = render(world).masks
    for i, obj in enumerate(world.objects):
        mask = masks[obj.id]
        assert mask.sum() > 50, obj.id
        ys, xs = np.nonzero(mask)
        x0, y0, x1, y1 = world.box(i)  # the projected box of its size and turn holds what the camera sees
        assert x0 - 3 <= xs.min() and xs.max() <= x1 + 3 and y0 - 3 <= ys.min() and ys.max() <= y1 + 3, obj.id
