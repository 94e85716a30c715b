"""`seeask chat --image` and `seeask ground --image` take the photo's depth as `seeask perceive` does
(the same options, read by the same code): things the detector cannot see stand out in depth."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import pytest
from synthetic_rgbd import render_frames
from test_cli import run_main


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    """World 7 rendered with its depth: 12 things, a knife, a remote and a wine glass among them."""
    return render_frames(tmp_path_factory.mktemp("depth-option-frames"), seed=7)


def depth_options(frames) -> list[str]:
    return ["--depth", str(frames / "depth-mm.png"), "--camera", str(frames / "camera-mm.json")]


def chat_scene_line(*args: str) -> str:
    """The scene line `seeask chat` prints for a photo, as a person who types quit at once sees it."""
    proc = subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", "chat", *args],
        input="quit\n",
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "HF_HUB_OFFLINE": "1"},
    )
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr
    return next(line for line in proc.stdout.splitlines() if line.startswith("Scene:"))


def test_chat_with_depth_shows_the_things_the_photo_alone_misses(frames):
    truth = json.loads((frames / "truth.json").read_text())
    photo_only = chat_scene_line("--image", str(frames / "rgb.png"))
    with_depth = chat_scene_line("--image", str(frames / "rgb.png"), *depth_options(frames))

    def count(line: str) -> int:
        return int(re.match(r"Scene: (\d+) objects", line).group(1))

    assert count(photo_only) < count(with_depth) == len(truth), (photo_only, with_depth)


def test_ground_with_depth_grounds_on_the_things_found_in_depth(frames, monkeypatch, capsys):
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    photo = ["ground", "--image", str(frames / "rgb.png"), "the thing", "--json"]
    code, out, err = run_main(monkeypatch, capsys, *photo)
    assert code == 0, err
    alone = json.loads(out)
    code, out, err = run_main(monkeypatch, capsys, *photo, *depth_options(frames))
    assert code == 0, err
    seen = json.loads(out)
    assert set(alone) < set(seen) and all(k.startswith("object-") for k in set(seen) - set(alone))


@pytest.mark.parametrize("command", ["chat", "ground"])
def test_a_bad_depth_file_is_one_error_line(frames, tmp_path, monkeypatch, capsys, command):
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    broken = tmp_path / "depth.png"
    broken.write_text("not a depth image")
    photo = [
        "--image",
        str(frames / "rgb.png"),
        "--depth",
        str(broken),
        "--camera",
        str(frames / "camera-mm.json"),
    ]
    args = [command, *photo, *(["the cup"] if command == "ground" else [])]
    code, out, err = run_main(monkeypatch, capsys, *args)
    lines = err.strip().splitlines()
    assert code == 2 and lines[-1].startswith("error: ") and "depth" in lines[-1], err
    assert "Traceback" not in err and "Scene:" not in out
    code, _, err = run_main(monkeypatch, capsys, command, *photo[:2], "--depth", str(frames / "depth-mm.png"))
    assert code == 2 and "--depth needs the camera" in err


def test_depth_without_a_photo_says_what_it_goes_with(frames, monkeypatch, capsys):
    scene = str(frames / "scene.json")
    code, _, err = run_main(monkeypatch, capsys, "chat", scene, *depth_options(frames))
    assert code == 2 and "--depth goes with --image" in err
    code, _, err = run_main(monkeypatch, capsys, "chat", scene, "--intrinsics", "560,560,319.5,239.5")
    assert code == 2 and "go with --depth" in err
