"""Issue 24, nouns learned in the dialogue: a word no label names may name an object of a kind the detector
cannot name; the robot says so, points, and learns the word from the answer; learned words are part of
the session's transcript, and with --remember-words they are kept for later sessions.

The photo dialogue runs the packaged COCO detector on OpenCV's desk photo (seeask/perception/data/photos
/stuff.jpg), on which COCO has no pencil. The person knows where the pencil is from the hand-drawn labels
of tabletop.json (drawn by a person, with no code of SeeAsk) and sees where the robot points.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import httpx
import numpy as np
import pytest
from fastapi.testclient import TestClient
from live_server import live_server
from test_cli import run_main

import seeask
from seeask.app.server import create_app
from seeask.app.sessions import SessionStore, open_store
from seeask.app.word_store import WordStore
from seeask.language.nouns import default_matcher
from seeask.perception.centernet import NAME as PACKAGED_DETECTOR
from seeask.perception.unnamed import unnamed_fit

PHOTOS = Path(seeask.__file__).parent / "perception" / "data" / "photos"


def labelled_box(photo: str, name: str) -> np.ndarray:
    entry = next(
        p for p in json.loads((PHOTOS / "tabletop.json").read_text())["photos"] if p["file"] == photo
    )
    return np.array(next(o["box"] for o in entry["objects"] if o["name"] == name), dtype=float)


def iou(a, b) -> float:
    x0, y0 = max(a[0], b[0]), max(a[1], b[1])
    x1, y1 = min(a[2], b[2]), min(a[3], b[3])
    inter = max(0.0, x1 - x0) * max(0.0, y1 - y0)
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


@pytest.fixture(scope="module")
def desk() -> seeask.Scene:
    """The packaged detector's scene of the desk photo (no open-vocabulary weights: the fallback)."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("HF_HUB_OFFLINE", "1")
        mp.setenv("HF_ENDPOINT", "http://127.0.0.1:9")
        scene = seeask.perceive(PHOTOS / "stuff.jpg")
    assert scene.model_extra["detector"] == PACKAGED_DETECTOR
    return scene


def pointed_box(scene: seeask.Scene, action) -> list[float]:
    """Where the robot points, as a person sees it: the box of the object at the end of its finger."""
    return list(scene.objects[scene.index(action.target)].box)


def the_person_who_wants_the_pencil(scene: seeask.Scene, action) -> str:
    pencil = labelled_box("stuff.jpg", "pencil")
    return "yes" if iou(pointed_box(scene, action), pencil) >= 0.5 else "no"


def test_the_desk_photo_names_no_pencil(desk):
    assert not any("pencil" in obj.label_distribution for obj in desk.objects)
    # every desk object carries "unknown" mass (issue 25), so even a COCO word such as "elephant" may name
    # one of them (docs/scene-format.md); a word no one knows names nothing
    with pytest.raises(seeask.InstructionError, match="nothing in the scene looks like 'asdf'"):
        seeask.Agent(desk).instruct("give me the asdf")


def test_give_me_the_pencil_is_learned_by_pointing_and_grounds_at_once_next_time(desk):
    agent = seeask.Agent(desk)
    action = agent.instruct("give me the pencil")
    assert action.text.startswith("I don't know what a pencil looks like. Is it this one?")
    questions = 0
    while action.kind != "grasp":
        assert action.kind == "point"
        questions += 1
        action = agent.answer(the_person_who_wants_the_pencil(desk, action))
    pencil = labelled_box("stuff.jpg", "pencil")
    assert questions <= 2 and iou(pointed_box(desk, action), pencil) >= 0.5
    assert action.text == "Grasping the pencil."
    assert agent.words == {"pencil": [action.target]}
    again = agent.instruct("give me the pencil")
    assert (again.kind, again.target, again.text) == ("grasp", action.target, "Grasping the pencil.")


def closed_desk(
    *labels: dict, colors: tuple[str, ...] = ("white", "black", "white", "black")
) -> seeask.Scene:
    """A desk as the packaged detector reports it: label distributions, scores and colours read from
    the pixels, left to right."""
    return seeask.Scene.from_dict(
        {
            "image": {"width": 800, "height": 300},
            "detector": PACKAGED_DETECTOR,
            "objects": [
                {"id": f"d{i}", "labels": dist, "score": 0.5, "box": [20 + 190 * i, 100, 170 + 190 * i, 200]}
                | {"attributes": {"color": {color: 0.8, "gray": 0.2}}}
                for i, (dist, color) in enumerate(zip(labels, colors, strict=False))
            ],
        }
    )


def test_a_word_outside_a_closed_vocabulary_hides_under_the_labels_nearest_it():
    scene = closed_desk(
        {"cup": 0.9, "bowl": 0.1}, {"knife": 0.5, "toothbrush": 0.3, "spoon": 0.2}, {"clock": 1.0}
    )
    fit = unnamed_fit(scene, "pen", default_matcher())
    assert int(np.argmax(fit)) == 1 and fit[1] > 2 * max(fit[0], fit[2])
    # a sure label keeps a share of the resemblance: found still, as the likeliest
    sure = closed_desk({"cup": 1.0}, {"scissors": 1.0}, {"clock": 1.0})
    assert int(np.argmax(unnamed_fit(sure, "pencil", default_matcher()))) == 1


def test_a_word_the_detector_could_name_or_no_one_knows_fits_nothing():
    scene = closed_desk({"cup": 0.9, "bowl": 0.1}, {"knife": 1.0})
    for word in ("elephant", "laptop", "zxqv"):
        assert not unnamed_fit(scene, word, default_matcher()).any(), word


def test_unknown_mass_counts_on_any_scene_and_an_annotated_scene_without_it_refuses():
    annotated = {
        "objects": [
            {"id": "a", "label": "cup", "box": [0, 0, 50, 50]},
            {"id": "b", "label": "bowl", "box": [60, 0, 110, 50]},
        ]
    }
    with pytest.raises(seeask.InstructionError, match="nothing in the scene looks like 'stapler'"):
        seeask.ground(seeask.Scene.from_dict(annotated), "the stapler")
    annotated["objects"][1] = {"id": "b", "labels": {"bowl": 0.2, "unknown": 0.8}, "box": [60, 0, 110, 50]}
    belief = seeask.ground(seeask.Scene.from_dict(annotated), "the stapler")
    assert belief["b"] > 0.9


def test_that_is_a_stapler_binds_the_word_to_the_object_under_discussion():
    scene = closed_desk({"cup": 0.9, "bowl": 0.1}, {"knife": 0.5, "toothbrush": 0.5}, {"clock": 1.0})
    agent = seeask.Agent(scene)
    first = agent.instruct("give me the pen")
    assert first.kind == "point" and first.target == "d1"
    action = agent.answer("no, that's a stapler")  # the thing pointed at is a stapler, not the pen
    assert agent.words == {"stapler": ["d1"]} and agent.belief["d1"] < 0.3
    assert action.kind == "point" and action.target != "d1"
    while action.kind != "grasp":
        action = agent.answer("yes" if action.target == "d2" else "no")
    assert action.target == "d2" and agent.words == {"pen": ["d2"], "stapler": ["d1"]}
    stapler = agent.instruct("the stapler please")
    assert (stapler.kind, stapler.target) == ("grasp", "d1")


def test_the_pencil_is_the_black_one_binds_the_word_to_the_object_described():
    colors = ("white", "white", "gray", "black")
    scene = closed_desk(
        {"cup": 0.9, "bowl": 0.1},
        {"knife": 0.5, "toothbrush": 0.5},
        {"clock": 1.0},
        {"scissors": 1.0},
        colors=colors,
    )
    agent = seeask.Agent(scene)
    first = agent.instruct("give me the pencil")
    assert first.kind == "point" and first.target == "d1"  # the knife-or-toothbrush: the pointing misses
    action = agent.answer("no, the pencil is the black one")
    assert agent.words == {"pencil": ["d3"]}
    assert (action.kind, action.target, action.text) == ("grasp", "d3", "Grasping the pencil.")


def test_a_wrong_grasp_takes_back_the_word_it_was_taught_for():
    scene = closed_desk({"knife": 0.5, "toothbrush": 0.5}, {"scissors": 1.0}, {"clock": 1.0})
    agent = seeask.Agent(scene)
    first = agent.instruct("give me the pencil")
    wrong = agent.answer("yes")  # said yes too soon
    assert wrong.kind == "grasp" and agent.words == {"pencil": [first.target]}
    again = agent.instruct("no wait, not that one")
    assert again.kind == "point" and again.target != first.target and agent.words == {}


def desk_session(store: SessionStore, desk: seeask.Scene) -> str:
    sid = store.create(desk, None, "desk photo").id
    step = store.step(sid, "instruct", "give me the pencil")
    while step.action.kind != "grasp":
        step = store.step(sid, "answer", the_person_who_wants_the_pencil(desk, step.action))
    return sid


def test_learned_words_are_in_the_transcript_and_survive_a_restart(desk, tmp_path):
    sid = desk_session(open_store("sqlite", tmp_path), desk)
    turns = open_store("sqlite", tmp_path).transcript(sid).turns
    assert list(turns[-1].words) == ["pencil"]
    restarted = open_store("sqlite", tmp_path)  # a new process: the agent is rebuilt from the transcript
    step = restarted.step(sid, "instruct", "the pencil")
    assert step.action.kind == "grasp" and step.action.target == turns[-1].words["pencil"][0]
    assert restarted.replays == 1


def test_words_are_kept_only_when_asked_and_a_later_session_starts_with_them(desk, tmp_path):
    desk_session(open_store("sqlite", tmp_path / "plain"), desk)
    assert not (tmp_path / "plain" / "words.sqlite3").exists()  # off by default
    desk_session(open_store("sqlite", tmp_path, remember_words=True), desk)
    (kept,) = WordStore(tmp_path).entries()
    assert (kept.word, kept.seen.label) == ("pencil", "scissors")
    later = open_store("sqlite", tmp_path, remember_words=True)
    sid = later.create(desk, None, "desk photo again").id
    step = later.step(sid, "instruct", "give me the pencil")
    assert step.action.kind == "grasp" and step.action.text == "Grasping the pencil."
    assert later.transcript(sid).words == step.words


def test_kept_words_are_listed_and_forgotten_on_the_command_line(desk, tmp_path, monkeypatch, capsys):
    WordStore(tmp_path).keep(desk, {"pencil": [desk.objects[0].id]})
    code, out, _ = run_main(monkeypatch, capsys, "words", "list", "--data-dir", str(tmp_path), "--json")
    assert code == 0 and [e["word"] for e in json.loads(out)] == ["pencil"]
    code, out, _ = run_main(monkeypatch, capsys, "words", "forget", "pencil", "--data-dir", str(tmp_path))
    assert code == 0 and "forgot 'pencil' (1 entry)" in out
    code, _, err = run_main(monkeypatch, capsys, "words", "forget", "pencil", "--data-dir", str(tmp_path))
    assert code == 2 and err.startswith("error: no kept word 'pencil'; no words are kept")
    code, _, err = run_main(monkeypatch, capsys, "words", "list", "--data-dir", str(tmp_path / "typo"))
    assert code == 2 and "no kept words there" in err


def test_kept_words_over_http(desk, tmp_path):
    client = TestClient(create_app(open_store("memory", tmp_path, remember_words=True)))
    sid = client.post("/api/sessions", json={"scene": desk.to_dict()}).json()["session_id"]
    step = client.post(f"/api/sessions/{sid}/instruct", json={"text": "give me the pencil"}).json()
    while not step["finished"]:
        pointed = desk.objects[desk.index(step["action"]["target"])].box
        reply = "yes" if iou(pointed, labelled_box("stuff.jpg", "pencil")) >= 0.5 else "no"
        step = client.post(f"/api/sessions/{sid}/answer", json={"text": reply}).json()
    assert list(step["words"]) == ["pencil"]
    listed = client.get("/api/words").json()["words"]
    assert [(w["word"], w["label"]) for w in listed] == [("pencil", "scissors")]
    assert client.delete("/api/words/pencil").json() == {"word": "pencil", "forgot": 1}
    assert client.delete("/api/words/pencil").status_code == 404
    plain = TestClient(create_app(open_store("memory")))
    assert plain.get("/api/words").status_code == 404


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Debian chromium is not installed")
def test_the_page_learns_the_pencil_of_an_uploaded_photo_and_shows_the_word(monkeypatch):
    from playwright.sync_api import sync_playwright

    monkeypatch.setenv("HF_HUB_OFFLINE", "1")  # the packaged detector, as on a machine without weights
    pencil = labelled_box("stuff.jpg", "pencil")
    with live_server() as url, sync_playwright() as p, httpx.Client(base_url=url, timeout=60) as api:
        browser = p.chromium.launch(
            executable_path=shutil.which("chromium"), headless=True, args=["--no-sandbox", "--disable-gpu"]
        )
        page = browser.new_page(viewport={"width": 1280, "height": 800})
        page.goto(f"{url}/?scene=three_cups")
        page.wait_for_selector(".bar")
        page.set_input_files("#photo", str(PHOTOS / "stuff.jpg"))
        page.wait_for_function(
            "document.getElementById('status').textContent.startsWith('photo')", timeout=180_000
        )
        sid = page.get_attribute("#view", "data-session")
        boxes = {o["id"]: o["box"] for o in api.get(f"/api/sessions/{sid}").json()["objects"]}
        text = "give me the pencil"
        for _ in range(4):
            robot = page.eval_on_selector_all("#log .robot", "els => els.length")
            page.fill("#text", text)
            page.click("#send")
            page.wait_for_function(
                f"document.querySelectorAll('#log .robot').length > {robot}", timeout=180_000
            )
            said = page.eval_on_selector_all("#log .robot", "els => els.map(e => e.textContent)")[robot]
            pointed = re.search(r"\(pointing at (\S+)\)$", said)
            if pointed is None:
                break
            text = "yes" if iou(boxes[pointed.group(1)], pencil) >= 0.5 else "no"
        assert page.query_selector("#log .err") is None
        grasped = page.get_attribute("#grasped", "data-object")
        assert iou(boxes[grasped], pencil) >= 0.5
        assert page.is_visible("#words-panel")
        assert page.get_attribute(".word", "data-word") == "pencil"
        assert page.get_attribute(".word", "data-objects") == grasped
        browser.close()


def test_the_terminal_keeps_a_taught_word_for_the_next_chat_when_asked(desk, tmp_path):
    scene = tmp_path / "desk.json"
    desk.save(scene)

    def chat(typed: str, *options: str) -> str:
        args = [sys.executable, "-m", "seeask.app.cli", "chat", str(scene), *options]
        proc = subprocess.run(args, input=typed, capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr
        return proc.stdout

    kept = ("--data-dir", str(tmp_path), "--remember-words")
    first = chat("give me the pencil\nyes\nquit\n", *kept)
    assert (
        "I don't know what a pencil looks like. Is it this one?" in first and "Grasping the pencil." in first
    )
    second = chat("give me the pencil\nquit\n", *kept)
    assert "Words I remember here: pencil" in second
    assert second.count("Robot:") == 1 and "Robot: Grasping the pencil." in second
    forgetful = chat("give me the pencil\nquit\n")  # without --remember-words: a new session knows nothing
    assert "I don't know what a pencil looks like." in forgetful
