"""`seeask bench perception --any-object`: rendered random_urdfs meshes and noisy depth reach perception.

The benchmark is only evidence for issue 25's "any object" recall if the worlds it scores really hold
pybullet's generated meshes and if ``Perceiver.perceive`` really gets the camera's noisy depth; these
tests watch what the perceiver is handed on a tiny run, and check that the table in docs/perception.md
is the one the committed JSON gives.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pybullet_data
import pytest

from seeask.app.bench.any_object import markdown, measure
from seeask.errors import SeeAskError
from seeask.perception.pipeline import Perceiver
from seeask.sim.world.random_urdfs import generate_urdf_world
from seeask.sim.world.render import render
from seeask.sim.world.tabletop import generate_world

ROOT = Path(__file__).resolve().parent.parent


class RecordingPerceiver(Perceiver):
    """The packaged perceiver, keeping every photo and depth it was given."""

    def __init__(self):
        super().__init__()
        self.given = []

    def perceive(self, image, instruction=None, depth=None):
        self.given.append((np.asarray(image).copy(), depth))
        return super().perceive(image, instruction, depth=depth)


@pytest.fixture(scope="module")
def perceiver():
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("HF_HUB_OFFLINE", "1")  # the packaged tier, as on a machine without weights
        return RecordingPerceiver()


def test_the_random_urdf_worlds_are_rendered_from_pybullets_meshes_and_perceived_with_noisy_depth(perceiver):
    perceiver.given.clear()
    report = measure([3], kinds=("random-urdfs",), perceiver=perceiver)
    world = generate_urdf_world(3)
    meshes = Path(pybullet_data.getDataPath()) / "random_urdfs"
    assert all(Path(o.urdf.path).is_relative_to(meshes) for o in world.objects)
    frame = render(world)
    [(image, depth)] = perceiver.given
    assert np.array_equal(image, frame.rgb)  # the photo perceived is the render of those meshes
    visible = sum(mask.any() for mask in frame.masks.values())
    assert report["kinds"]["random-urdfs"]["objects"] == visible >= 6
    # the depth given is the camera's: near the exact depth, in whole millimetres, missing at edges
    assert depth.shape == frame.depth.shape
    both = np.isfinite(depth) & np.isfinite(frame.depth)
    assert 0.001 < np.isnan(depth[np.isfinite(frame.depth)]).mean() < 0.2
    error = np.abs(depth[both] - frame.depth[both])
    assert 0 < np.median(error) < 0.01
    assert np.allclose(depth[both] * 1000, np.round(depth[both] * 1000), atol=1e-3)


def test_no_depth_means_none_is_given_and_both_kinds_are_scored(perceiver):
    perceiver.given.clear()
    report = measure([0], depth="none", perceiver=perceiver)
    assert [depth for _, depth in perceiver.given] == [None, None]
    assert set(report["kinds"]) == {"catalogue", "random-urdfs"}
    for r in [*report["kinds"].values(), report["all"]]:
        assert 0 <= r["found"] <= r["objects"] and 0 < r["largest_box_share"] <= 1
    assert report["all"]["objects"] == sum(r["objects"] for r in report["kinds"].values())
    # recall per category of the world's truth: the categories of what is in view, whatever it was called
    frame = render(generate_world(0))
    in_view = [o.category.name for o in generate_world(0).objects if frame.masks[o.id].any()]
    catalogue = report["kinds"]["catalogue"]
    by_category = catalogue["by_category"]
    assert {name: c["objects"] for name, c in by_category.items()} == Counter(in_view)
    assert sum(c["found"] for c in by_category.values()) == catalogue["found"]
    missed = Counter(m["category"] for m in catalogue["misses"])
    assert all(c["objects"] - c["found"] == missed[name] for name, c in by_category.items())
    assert set(report["kinds"]["random-urdfs"]["by_category"]) == {"object"}
    for name, c in by_category.items():
        assert f"| {name} | {c['objects']} | {c['found']} | {c['recall']:.3f} |" in markdown(report)


def test_a_wrong_depth_or_world_kind_is_refused_by_name(perceiver):
    with pytest.raises(SeeAskError, match="--depth must be one of noisy, exact, none"):
        measure([0], depth="metric", perceiver=perceiver)
    with pytest.raises(SeeAskError, match="not shapenet"):
        measure([0], kinds=("shapenet",), perceiver=perceiver)


def test_the_command_writes_the_json_and_its_tables(tmp_path):
    out = tmp_path / "any.json"
    command = ["bench", "perception", "--worlds", "1", "--seed", "5", "--any-object", str(out)]
    done = subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", *command],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "PYTHONPATH": str(ROOT), "HF_HUB_OFFLINE": "1"},
    )
    assert done.returncode == 0, done.stderr
    report = json.loads(out.read_text())
    assert report["seeds"] == [5] and report["depth"] == "noisy"
    assert markdown(report) in out.with_suffix(".md").read_text()


def test_the_docs_table_is_the_committed_runs():
    report = json.loads((ROOT / "docs" / "perception-any-object.json").read_text())
    docs = (ROOT / "docs" / "perception.md").read_text()
    assert f"`{report['command']}`" in " ".join(docs.split())  # the command that wrote it, named
    assert markdown(report) in docs
