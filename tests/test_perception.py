"""Real perception code on tiny models built here: detection into a Scene, proposals, caching, a chat."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import seeask
from seeask.perception.clip_scorer import ClipModel, ClipScorer
from seeask.perception.detector import OpenVocabularyDetector, non_max_suppression
from seeask.perception.images import blur_outside, crop, isolated_proposals, load_image
from seeask.perception.pipeline import Perceiver, instruction_nouns
from seeask.perception.tiny import build_tiny_models
from seeask.vocabulary import COLORS


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    return build_tiny_models(tmp_path_factory.mktemp("models"))


@pytest.fixture(scope="module")
def photo(tmp_path_factory):
    rng = np.random.default_rng(0)
    pixels = np.full((120, 160, 3), 200, dtype=np.uint8)
    pixels[30:70, 20:60] = [200, 30, 30]  # a red block
    pixels[60:110, 100:150] = [30, 60, 200]  # a blue block
    pixels += rng.integers(0, 20, pixels.shape, dtype=np.uint8)
    path = tmp_path_factory.mktemp("photos") / "table.png"
    Image.fromarray(pixels).save(path)
    return path


@pytest.fixture(scope="module")
def perceiver(tiny):
    detector, clip = tiny
    return Perceiver(detector=str(detector), clip=str(clip), device="cpu", threshold=0.0)


def test_detections_become_a_valid_scene(perceiver, photo):
    perception = perceiver.perceive(photo, "give me the teapot")
    scene = perception.scene
    assert 1 <= len(scene) <= 40
    assert scene.image.width == 160 and scene.image.height == 120
    for obj in scene.objects:
        x0, y0, x1, y1 = obj.box
        assert 0 <= x0 < x1 <= 160 and 0 <= y0 < y1 <= 120
        assert abs(sum(obj.label_distribution.values()) - 1) < 1e-3 and len(obj.label_distribution) <= 5
        kept = list(obj.attributes["color"].values())  # the scorer's top colours, most likely first
        assert kept == sorted(kept, reverse=True) and 0 < sum(kept) <= 1 + 1e-3
    colours = perception.scorer.attribute_distribution("color", COLORS)
    assert colours.shape == (len(scene), len(COLORS)) and np.allclose(colours.sum(axis=1), 1)
    top = [next(iter(o.attributes["color"])) for o in scene.objects]
    assert top == [COLORS[c] for c in colours.argmax(axis=1)]
    assert "teapot" in perception.scorer.vocabulary  # the instruction's noun joined the queries


def test_instruction_nouns_are_added_to_the_vocabulary():
    assert instruction_nouns("the kettle left of the blue toaster") == ["kettle", "toaster"]
    assert instruction_nouns("") == [] and instruction_nouns("hello") == []


def test_nms_removes_duplicates_class_agnostically():
    boxes = np.array([[0, 0, 10, 10], [1, 1, 11, 11], [50, 50, 60, 60]], dtype=float)
    keep = non_max_suppression(boxes, np.array([0.9, 0.8, 0.7]), iou=0.5)
    assert keep.tolist() == [0, 2]


def test_isolated_proposals_crop_and_blur(photo):
    image = load_image(photo)
    box = (20, 30, 60, 70)
    assert crop(image, box).size == (40, 40)
    blurred = np.asarray(blur_outside(image, box))
    original = np.asarray(image)
    assert np.array_equal(blurred[30:70, 20:60], original[30:70, 20:60])  # the object is left sharp
    assert np.abs(blurred[:20].astype(int) - original[:20]).mean() > 1  # the rest is blurred
    assert len(isolated_proposals(image, [box, (0, 0, 10, 10)])) == 4


def test_images_are_encoded_once_then_only_text(perceiver, photo):
    before = perceiver.clip.images_encoded
    perception = perceiver.perceive(photo)
    scorer = perception.scorer
    clip = scorer.clip
    scorer.match(["the red block"])
    encoded = clip.images_encoded
    assert encoded - before == 2 * len(perception.scene)  # crop and blurred context, once per object
    scorer.match(["something blue", "a mug"])
    scorer.attribute_yes("color", ["red", "blue"])
    agent = seeask.Agent(perception.scene, scorer=scorer)
    action = agent.instruct("give me the thing on the left")
    if action.kind != "grasp":
        agent.answer("the one on the left")
    assert clip.images_encoded == encoded  # no image was re-encoded by later questions and answers


def test_a_whole_chat_on_a_tiny_model(perceiver, photo):
    perception = perceiver.perceive(photo, "the red block")
    agent = seeask.Agent(perception.scene, scorer=perception.scorer)
    action = agent.instruct("give me the thing on the left")
    turns = 0
    while action.kind != "grasp":
        action = agent.answer("yes" if action.kind == "point" else "the one on the left")
        turns += 1
        assert turns <= 5
    assert action.target in perception.scene.ids


def test_missing_weights_are_one_clear_error(photo):
    detector = OpenVocabularyDetector("no-such-org/no-such-detector", device="cpu")
    with pytest.raises(seeask.ModelNotFoundError, match="no-such-org/no-such-detector") as info:
        detector.detect(load_image(photo), ["cup"])
    assert "SEEASK_DETECTOR" in str(info.value) and "\n" not in str(info.value)
    clip = ClipModel("no-such-org/no-such-clip", device="cpu")
    with pytest.raises(seeask.ModelNotFoundError, match="--clip"):
        clip.encode_texts(["a cup"])


def test_the_documented_entry_point_and_its_option_checks(photo, monkeypatch):
    """docs/perception.md calls seeask.perceive(image, ...); nonsense options are named, not run."""
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")  # however the machine's network is
    coffee = pytest.importorskip("skimage.data").coffee()
    scene = seeask.perceive(coffee)  # no weights here: the packaged detector
    assert "cup" in {obj.name for obj in scene.objects}
    with pytest.raises(seeask.SeeAskError, match=r"--threshold 1\.5: a detection score threshold"):
        seeask.perceive(photo, threshold=1.5)
    with pytest.raises(seeask.SeeAskError, match="--threshold -1"):
        seeask.perceive(photo, threshold=-1)
    with pytest.raises(seeask.SeeAskError, match="--device 'tpu'"):
        seeask.perceive(photo, device="tpu")


def test_unreadable_images_are_image_errors(tmp_path):
    bad = tmp_path / "not-an-image.jpg"
    bad.write_text("hello")
    with pytest.raises(seeask.SeeAskError, match="cannot read image"):
        load_image(bad)
    with pytest.raises(seeask.SeeAskError, match="no such image file"):
        load_image(tmp_path / "missing.png")


def test_cli_perceive_ground_and_chat_on_an_image(tiny, photo, tmp_path, monkeypatch, capsys):
    from test_cli import run_main

    detector, clip = tiny
    monkeypatch.setenv("SEEASK_DETECTOR", str(detector))
    monkeypatch.setenv("SEEASK_CLIP", str(clip))
    out = tmp_path / "scene.json"
    code, stdout, stderr = run_main(
        monkeypatch, capsys, "perceive", str(photo), "-o", str(out), "--threshold", "0"
    )
    assert code == 0, stderr
    scene = seeask.Scene.load(out)
    assert len(scene) >= 1 and scene.image_path is not None
    code, stdout, _ = run_main(
        monkeypatch, capsys, "ground", "the red thing", "--image", str(photo), "--json", "--threshold", "0"
    )
    assert code == 0 and abs(sum(__import__("json").loads(stdout).values()) - 1) < 1e-9
    typed = iter(["give me the thing on the left"] + ["the one on the left"] * 6 + ["quit"])
    monkeypatch.setattr("builtins.input", lambda prompt="": next(typed))
    code, stdout, stderr = run_main(monkeypatch, capsys, "chat", "--image", str(photo), "--threshold", "0")
    assert code == 0, stderr
    assert "Scene:" in stdout and "grasped" in stdout
    # without -o, stdout is the scene JSON alone (the summary is on stderr): `> scene.json` works
    code, stdout, stderr = run_main(monkeypatch, capsys, "perceive", str(photo), "--threshold", "0")
    assert code == 0 and "Scene:" in stderr
    assert seeask.Scene.from_dict(__import__("json").loads(stdout)).ids
    nowhere = str(tmp_path / "no" / "s.json")
    code, _, stderr = run_main(monkeypatch, capsys, "perceive", str(photo), "-o", nowhere)
    assert code == 2 and stderr.startswith("error: --output") and "Traceback" not in stderr
    monkeypatch.setenv("SEEASK_DETECTOR", "no-such-org/no-such-detector")
    code, _, stderr = run_main(monkeypatch, capsys, "perceive", str(photo))
    assert code == 2 and stderr.startswith("error: detector weights 'no-such-org/no-such-detector'")


def test_clip_scorer_scores_are_probabilities(perceiver, photo):
    perception = perceiver.perceive(photo)
    scorer: ClipScorer = perception.scorer
    m = scorer.match(["a red block", "a stapler"])
    assert m.shape == (2, len(perception.scene)) and np.all((m > 0) & (m < 1))
    d = scorer.attribute_distribution("color", ["red", "blue", "green"])
    assert np.allclose(d.sum(axis=1), 1)


def test_gpu_smoke_script_runs_on_the_cpu():
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parent.parent / "scripts" / "gpu_smoke.py"
    proc = subprocess.run(
        [sys.executable, str(script), "--device", "cpu", "--images", "1"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "perception:" in proc.stdout and "grasped" in proc.stdout


def test_grounding_dino_detections_through_the_same_path(tmp_path, photo):
    from seeask.perception.tiny import build_tiny_grounding_dino
    from seeask.vocabulary import HOUSEHOLD_OBJECTS

    folder = build_tiny_grounding_dino(tmp_path)
    detector = OpenVocabularyDetector(str(folder), device="cpu", threshold=0.0)
    queries = list(HOUSEHOLD_OBJECTS)  # longer than one prompt: the queries are chunked
    detections = detector.detect(load_image(photo), queries)
    assert len(detections) >= 1 and detections.label_probs.shape[1] == len(queries)
    assert np.allclose(detections.label_probs.sum(axis=1), 1)
    assert all(0 <= v <= 160 for v in detections.boxes[:, [0, 2]].ravel())
    assert all(label in queries for k in range(len(detections)) for label in detections.labels(k))


def test_every_named_model_that_fails_is_in_one_line(tmp_path, photo):
    """A folder that looks like a model but does not load, for both roles: both named, and a local path
    is never offered to `hf download`."""
    from seeask.perception.tiers import choose_tier

    folders = {}
    for role in ("detector", "clip"):
        folders[role] = tmp_path / role
        folders[role].mkdir()
        (folders[role] / "config.json").write_text("{}")  # valid JSON, no model in it
    with pytest.raises(seeask.ModelNotFoundError) as info:
        choose_tier(str(folders["detector"]), str(folders["clip"]), "cpu")
    message = str(info.value)
    assert (
        f"detector weights '{folders['detector']}'" in message
        and f"CLIP weights '{folders['clip']}'" in message
    )
    assert "the folder holds no loadable model" in message and "hf download" not in message
    assert "\n" not in message


def test_a_model_path_that_is_no_model_folder_says_what_it_is(tmp_path):
    from seeask.perception.models import why_unloadable

    (tmp_path / "photo.png").write_bytes(b"png")
    (tmp_path / "empty").mkdir()
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "config.json").write_text("{garbage")
    assert why_unloadable(str(tmp_path / "photo.png")) == "a file, not a folder saved with save_pretrained()"
    assert why_unloadable(str(tmp_path / "missing")) == "no such folder"
    assert "has no config.json" in why_unloadable(str(tmp_path / "empty"))
    assert "config.json is not valid JSON" in why_unloadable(str(tmp_path / "broken"))
