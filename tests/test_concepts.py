import numpy as np

from seeask.perception.concepts import extract_concepts
from seeask.perception.simulated import SimulatedScorer
from seeask.scene import Scene
from seeask.vocabulary import ITSELF, REGIONS, RELATIONS

L, R, F, B = (RELATIONS.index(d) for d in ("left", "right", "front", "behind"))


def scene_of(boxes, positions=None):
    objs = [{"id": f"o{i}", "label": "cup", "box": b} for i, b in enumerate(boxes)]
    if positions:
        for o, p in zip(objs, positions, strict=True):
            o["position"] = p
    return Scene.from_dict({"image": {"width": 300, "height": 300}, "objects": objs})


def concepts(scene, viewpoint="robot"):
    return extract_concepts(scene, SimulatedScorer(scene), viewpoint)


def test_grid_cells_are_a_distribution_and_find_the_cell():
    c = concepts(scene_of([[10, 10, 60, 60], [120, 120, 180, 180], [250, 250, 290, 290], [80, 10, 220, 60]]))
    assert np.allclose(c.cells.sum(axis=(1, 2)), 1)
    assert c.cells[0, 0, 0] == 1.0  # back left
    assert c.cells[1, 1, 1] == 1.0  # centre
    assert c.cells[2, 2, 2] == 1.0  # front right
    assert c.cells[3, 0, 1] > 0.4 and c.cells[3, 0, 0] > 0.05  # straddles back left / back centre
    left = list(REGIONS).index("left")
    assert c.regions[0, left] == 1.0 and c.regions[2, left] == 0.0


def test_relations_from_the_shortest_vector_between_boxes():
    # o1 is right of o0 and overlaps it vertically: purely "right", whatever the centres say
    c = concepts(scene_of([[10, 100, 60, 200], [100, 150, 150, 260], [10, 250, 60, 290]]))
    assert c.relation[1, 0, R] == 1.0
    assert c.relation[0, 1, L] == 1.0
    assert c.relation[2, 0, F] == 1.0 and c.relation[0, 2, B] == 1.0  # image-down is towards the robot
    assert np.allclose(c.relation[np.arange(3), np.arange(3), ITSELF], 1.0)
    assert np.allclose(c.relation.sum(axis=2), 1.0)
    assert c.near[0, 1] > c.near[0, 2] and np.all(np.diag(c.near) == 0)  # gaps 40 px and 50 px


def test_user_viewpoint_swaps_left_right_and_front_back():
    scene = scene_of([[10, 100, 60, 200], [100, 150, 150, 260]])
    robot, user = concepts(scene, "robot"), concepts(scene, "user")
    assert robot.relation[1, 0, R] == 1.0 and user.relation[1, 0, L] == 1.0
    # workspace grid: o0 is in the left column and the back half from the robot; mirrored for the user
    assert robot.cells[0, :2, 0].sum() > 0.8 and np.allclose(user.cells, robot.cells[:, ::-1, ::-1])


def test_3d_positions_take_over_from_boxes():
    # boxes say o1 is right of o0; the table positions say it is behind it (y away from the robot)
    scene = scene_of([[10, 100, 60, 200], [100, 100, 150, 200]], positions=[[0, 0.2, 0], [0.01, 0.6, 0]])
    c = concepts(scene)
    assert c.relation[1, 0, B] > 0.9
