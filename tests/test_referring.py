"""The robot's descriptions single out their object (issue 8): in a row of three cups, no two are "the cup
on the right", and no description leans on a landmark of its own kind ("the spoon to the right of the spoon
on the left").

Each description is read back two ways: by the grounder over the whole scene, and by the spoken user of
tests/spoken_user.py, a reader that shares no code with the agent (labels, colours, image thirds, ranks
among the objects named, landmarks by box centres).
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from spoken_user import SpokenUser

import seeask
from seeask.config import AgentConfig


def _row(label: str, n: int, *, x0: int = 100, dx: int = 150, y: int = 300, colors=None) -> list[dict]:
    out = []
    for i in range(n):
        obj = {"id": f"{label}-{i + 1}", "label": label, "box": [x0 + dx * i, y, x0 + dx * i + 80, y + 100]}
        if colors:
            obj["attributes"] = {"color": {colors[i]: 1.0}}
        out.append(obj)
    return out


def _column(label: str, n: int, *, x: int = 600, y0: int = 120, dy: int = 150) -> list[dict]:
    return [
        {"id": f"{label}-{i + 1}", "label": label, "box": [x, y0 + dy * i, x + 60, y0 + dy * i + 90]}
        for i in range(n)
    ]


ROWS = {
    "three_cups": {"image": {"width": 640, "height": 480}, "objects": _row("cup", 3)},
    "four_cups_and_a_fork": {
        "image": {"width": 1280, "height": 480},
        "objects": [
            *_row("cup", 4, x0=400, dx=100),
            {"id": "fork-1", "label": "fork", "box": [900, 100, 940, 200]},
        ],
    },
    "three_spoons_and_a_bowl": {
        "image": {"width": 800, "height": 480},
        "objects": [*_row("spoon", 3), {"id": "bowl-1", "label": "bowl", "box": [600, 300, 700, 400]}],
    },
    "five_mugs_in_the_centre_of_a_wide_photo": {
        "image": {"width": 1920, "height": 1080},
        "objects": _row("mug", 5, x0=700, dx=110, y=500),
    },
    "bottles_front_to_back": {
        "image": {"width": 1280, "height": 720},
        "objects": _column("bottle", 3, y0=80, dy=200),
    },
    "two_rows_of_bowls": {
        "image": {"width": 1280, "height": 720},
        "objects": [
            *_row("bowl", 3, x0=100, dx=450, y=150),
            *[{**o, "id": f"bowl-{i + 4}"} for i, o in enumerate(_row("bowl", 3, x0=100, dx=450, y=450))],
        ],
    },
    "red_and_blue_cups": {
        "image": {"width": 1280, "height": 480},
        "objects": _row("cup", 5, x0=200, dx=180, colors=["red", "blue", "red", "blue", "red"]),
    },
}


@pytest.fixture(scope="module", params=sorted(ROWS))
def row_agent(request) -> seeask.Agent:
    return seeask.Agent(seeask.Scene.from_dict(ROWS[request.param]))


def test_every_description_grounds_back_to_its_object_by_a_margin(row_agent):
    scene = row_agent.scene
    for x in range(len(scene)):
        text = row_agent.referring.describe(x).text
        p = row_agent.grounder.ground(text)
        others = np.delete(p, x)
        assert int(np.argmax(p)) == x and p[x] - others.max() > 0.5, (scene.ids[x], text, p.round(2))


def test_every_description_names_its_object_to_an_independent_reader(row_agent):
    scene = row_agent.scene
    texts = [row_agent.referring.describe(x).text for x in range(len(scene))]
    assert len(set(texts)) == len(texts), texts  # never two objects with the same words
    for x, text in enumerate(texts):
        assert SpokenUser(scene, scene.ids[x]).resolve(text) == x, (scene.ids[x], text)


def test_no_description_leans_on_a_landmark_of_its_own_kind(row_agent):
    scene = row_agent.scene
    for x in range(len(scene)):
        text = row_agent.referring.describe(x).text
        assert len(re.findall(rf"\b{scene.objects[x].name}\b", text)) == 1, text


def test_the_middle_of_three_cups_is_the_middle_cup_not_a_second_cup_on_the_right():
    agent = seeask.Agent(seeask.Scene.from_dict(ROWS["three_cups"]))
    texts = [agent.referring.describe(x).text for x in range(3)]
    assert texts[1] == "the middle cup"
    assert texts[0] != texts[2]


def test_a_landmark_of_another_kind_is_used_when_the_kind_has_no_rank_to_tell(example_scenes):
    """Two cups side by side in depth, each beside a different plate: colour and rank fail, relations help."""
    scene = seeask.Scene.from_dict(
        {
            "image": {"width": 1280, "height": 720},
            "objects": [
                {"id": "cup-1", "label": "cup", "box": [300, 300, 360, 380]},
                {"id": "cup-2", "label": "cup", "box": [900, 300, 960, 380]},
                {"id": "fork-1", "label": "fork", "box": [1000, 300, 1030, 400]},
            ],
        }
    )
    agent = seeask.Agent(scene)
    near_fork = agent.referring.describe(1).text
    assert SpokenUser(scene, "cup-2").resolve(near_fork) == 1, near_fork
    with_relations_off = seeask.Agent(scene, AgentConfig(relations=False))
    assert "fork" not in with_relations_off.referring.describe(1).text


@pytest.mark.parametrize("name", ["three_cups", "kitchen_utensils", "office_desk", "annotated_photo"])
def test_example_scenes_descriptions_read_back_to_their_object(example_scenes, name):
    scene = example_scenes[name]
    agent = seeask.Agent(scene)
    for x in range(len(scene)):
        text = agent.referring.describe(x).text
        assert int(np.argmax(agent.grounder.ground(text))) == x, text
