"""Issue 24's replies that are not answers, and corrections after the grasp, as a person meets them: on
the Agent, in the dialogue log and its replay, in sessions that survive a restart, over HTTP and on the
terminal. Scenes and phrasings are our own; the "person" decides from what a person sees (the words the
robot says, where it points, the colours of the objects), never from ids or beliefs."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest
from fastapi.testclient import TestClient
from live_server import live_server

import seeask
from seeask.app.server import create_app
from seeask.app.sessions import open_store
from seeask.dialogue_log import Dialogue, dialogues
from seeask.pomdp.repairs import leaning_on


def table(*objects: tuple[str, str, float]) -> seeask.Scene:
    """Objects (label, colour, x in pixels), all on one row of a 900 x 400 photo."""
    data = {"image": {"width": 900, "height": 400}, "objects": []}
    for i, (label, color, x) in enumerate(objects):
        data["objects"].append(
            {
                "id": f"{color}-{label}-{i}",
                "label": label,
                "box": [x, 150, x + 90, 290],
                "attributes": {"color": color},
            }
        )
    return seeask.Scene.from_dict(data)


# two cups of no colour the detector could read, either side of a purple bottle that is not really there
GHOST = {
    "image": {"width": 900, "height": 400},
    "objects": [
        {"id": "cup-a", "label": "cup", "box": [100, 150, 190, 290]},
        {"id": "bottle", "label": "bottle", "box": [400, 100, 460, 290], "attributes": {"color": "purple"}},
        {"id": "cup-b", "label": "cup", "box": [700, 150, 790, 290]},
        {"id": "bowl", "label": "bowl", "box": [380, 20, 520, 80], "attributes": {"color": "white"}},
    ],
}


def relative_question(agent: seeask.Agent, landmark: str) -> int:
    return next(
        i
        for i, q in enumerate(agent.questions)
        if q.kind == "where_relative" and agent.scene.ids[q.reference] == landmark
    )


def test_i_dont_see_that_lowers_a_false_detection_and_the_dialogue_moves_on():
    agent = seeask.Agent(seeask.Scene.from_dict(GHOST))
    agent.listen("give me the cup")
    asked = agent.ask(relative_question(agent, "bottle"))
    assert asked.text == "Where is it relative to the bottle?"
    action = agent.answer("I don't see that")
    assert action.text.startswith("Sorry, I'll leave the bottle out. ")
    assert agent.belief["bottle"] < 0.01
    seen = [action]
    while action.kind != "grasp":  # the person means the cup on the right, and says so as asked
        question = action.text.removeprefix("Sorry, I'll leave the bottle out. ")
        assert "bottle" not in question and action.target != "bottle"
        assert action.args.get("reference") != "bottle"
        if action.kind == "point" or action.question == "do_you_mean":
            reply = "yes" if action.target == "cup-b" else "no"
        elif action.question == "where_relative":
            reply = "right" if "bowl" in action.text else "I'm not sure"
        else:
            reply = "the one on the right"
        action = agent.answer(reply)
        seen.append(action)
    assert action.target == "cup-b" and len(seen) <= 5


def test_no_question_leans_on_a_detection_said_not_to_be_there():
    agent = seeask.Agent(seeask.Scene.from_dict(GHOST))
    bottle = agent.scene.index("bottle")
    leaning = leaning_on(agent.questions, agent.referring, {bottle})
    naming_it = {i for i, q in enumerate(agent.questions) if bottle in (q.reference, q.target)}
    assert naming_it and naming_it <= leaning
    assert all("bottle" in agent.questions[i].text or agent.questions[i].target == bottle for i in leaning)
    assert not leaning_on(agent.questions, agent.referring, set())


def test_a_denial_of_a_question_that_names_no_object_is_not_a_lowering():
    agent = seeask.Agent(table(("cup", "red", 100), ("cup", "blue", 400)))
    agent.listen("the cup")
    agent.ask(next(i for i, q in enumerate(agent.questions) if q.kind == "what_color"))
    with pytest.raises(seeask.AnswerError):
        agent.answer("I don't see that")
    assert agent.belief == pytest.approx({"red-cup-0": 0.5, "blue-cup-1": 0.5})


def test_a_colour_no_candidate_has_is_said_and_the_robot_goes_on():
    agent = seeask.Agent(table(("cup", "red", 100), ("cup", "blue", 400), ("bowl", "purple", 700)))
    first = agent.instruct("give me the cup")
    assert first.kind != "grasp"
    action = agent.answer("purple")
    assert action.text.startswith("None of them looks purple to me. ") and action.kind != "grasp"
    # the bowl is purple, but it is no candidate: "them" are the cups
    assert agent.belief["purple-bowl-2"] < 0.05


def test_a_colour_some_candidate_has_is_taken_without_a_remark():
    agent = seeask.Agent(table(("cup", "red", 100), ("cup", "purple", 400)))
    agent.instruct("give me the cup")
    action = agent.answer("the purple one")
    assert "None of them" not in action.text
    assert (action.kind, action.target) == ("grasp", "purple-cup-1")


@pytest.mark.parametrize(
    "correction", ["no wait, the other one", "not that one", "wrong one", "that's the wrong one"]
)
def test_after_a_wrong_grasp_a_correction_rules_it_out_and_goes_on(correction):
    agent = seeask.Agent(table(("cup", "red", 100), ("cup", "blue", 400), ("bowl", "white", 700)))
    wrong = agent.instruct("the cup on the left")
    assert (wrong.kind, wrong.target) == ("grasp", "red-cup-0")
    corrected = agent.instruct(correction)
    assert corrected.text.startswith("Sorry.")
    assert (corrected.kind, corrected.target) == ("grasp", "blue-cup-1")  # the belief it had: the cups
    assert agent.belief["red-cup-0"] < 1e-3


def test_a_correction_keeps_the_dialogue_it_corrects():
    agent = seeask.Agent(
        table(("cup", "red", 100), ("cup", "blue", 300), ("cup", "green", 500), ("bowl", "white", 700))
    )
    agent.instruct("the cup")
    action = agent.answer("on the left")
    while action.kind != "grasp":
        action = agent.answer("on the left")
    assert action.target == "red-cup-0"
    asked_before = agent.questions_asked
    again = agent.answer("no, not that one")  # said as an answer, as an HTTP client may send it
    assert again.target != "red-cup-0" and agent.questions_asked >= asked_before
    assert agent.belief["white-bowl-3"] < 0.05  # still about the cups: "no" named no other kind


def test_a_correction_that_names_another_kind_grounds_it_afresh():
    agent = seeask.Agent(table(("cup", "red", 100), ("cup", "blue", 400), ("banana", "yellow", 700)))
    agent.instruct("the red cup")
    fixed = agent.instruct("no wait, the banana")
    assert (fixed.kind, fixed.target) == ("grasp", "yellow-banana-2")


def test_with_nothing_grasped_the_other_one_still_needs_a_dialogue():
    agent = seeask.Agent(table(("cup", "red", 100), ("cup", "blue", 400)))
    with pytest.raises(seeask.InstructionError, match="needs an object already under discussion"):
        agent.instruct("the other one")


def test_a_correction_is_logged_in_its_dialogue_and_replays():
    scene = table(("cup", "red", 100), ("cup", "blue", 400), ("bowl", "white", 700))
    live = Dialogue(scene)
    live.say("instruct", "the cup on the left")
    live.say("instruct", "no wait, the other one")
    assert [t.kind for t in live.turns] == ["instruct", "correct"]
    (record,) = dialogues("d", "test", scene.to_dict(), {}, live.turns)
    assert record.outcome.grasped == "blue-cup-1" and len(record.turns) == 2
    replayed = Dialogue.replay(scene, None, live.turns)
    assert replayed.last_action == live.last_action and replayed.agent.belief == live.agent.belief


def test_a_correction_goes_on_in_a_session_after_a_restart(tmp_path):
    scene = table(("cup", "red", 100), ("cup", "blue", 400), ("bowl", "white", 700))
    first = open_store("sqlite", tmp_path)
    sid = first.create(scene, None, "test").id
    assert first.step(sid, "instruct", "the cup on the left").action.target == "red-cup-0"
    restarted = open_store("sqlite", tmp_path)  # another process on the same data folder
    step = restarted.step(sid, "instruct", "not that one")
    assert (step.action.kind, step.action.target) == ("grasp", "blue-cup-1") and restarted.replays == 1
    assert [t.kind for t in restarted.transcript(sid).turns] == ["instruct", "correct"]


def test_a_correction_over_http_as_the_page_sends_it():
    client = TestClient(create_app(open_store("memory")))
    session = client.post("/api/sessions", json={"example": "three_cups"}).json()
    sid = session["session_id"]
    grasped = client.post(f"/api/sessions/{sid}/instruct", json={"text": "the red cup"}).json()
    assert grasped["action"]["target"] == "cup-red" and grasped["finished"]
    # the page sends whatever follows a grasp to /instruct
    reply = client.post(f"/api/sessions/{sid}/instruct", json={"text": "no wait, the other one"})
    assert reply.status_code == 200, reply.json()
    body = reply.json()
    assert body["action"]["text"].startswith("Sorry.") and body["action"]["target"] != "cup-red"
    assert body["belief"]["cup-red"] < 1e-3 and max(body["belief"], key=body["belief"].get).startswith("cup-")
    turns = client.get(f"/api/sessions/{sid}/transcript").json()["turns"]
    assert [t["kind"] for t in turns] == ["instruct", "correct"]


def test_a_correction_on_the_terminal():
    typed = "the red cup\nnot that one\nthe green one\nyes\nyes\nquit\n"
    proc = subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", "chat", "seeask/examples/three_cups.json"],
        input=typed,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "grasped cup-red" in proc.stdout and "Robot: Sorry." in proc.stdout
    assert "grasped cup-green" in proc.stdout
    assert "needs an object" not in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Debian chromium is not installed")
def test_a_correction_on_the_page_in_headless_chromium():
    from playwright.sync_api import sync_playwright

    with live_server() as url, sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=shutil.which("chromium"), headless=True, args=["--no-sandbox", "--disable-gpu"]
        )
        page = browser.new_page(viewport={"width": 1280, "height": 800})
        page.goto(f"{url}/?scene=three_cups")
        page.wait_for_selector(".bar")
        page.wait_for_function(
            "document.querySelectorAll('#log .robot').length >= 1"
        )  # "What can I give you?"
        page.fill("#text", "give me the red cup")
        page.click("#send")
        assert page.wait_for_selector("#grasped", timeout=180_000).get_attribute("data-object") == "cup-red"
        robot = page.eval_on_selector_all("#log .robot", "els => els.length")
        page.fill("#text", "no wait, the other one")
        page.click("#send")
        page.wait_for_function(f"document.querySelectorAll('#log .robot').length > {robot}", timeout=120_000)
        said = page.eval_on_selector_all("#log .robot", "els => els.map(e => e.textContent)")
        assert page.query_selector("#log .err") is None
        assert said[-1].startswith("Robot: Sorry.")
        assert (
            page.query_selector(".bar.grasped") is None
            or page.get_attribute(".bar.grasped", "data-object") != "cup-red"
        )
        browser.close()
