"""Real `seeask demo` processes on one data directory: several workers, concurrent answers, SIGKILL.

Each test starts its servers as child processes on free loopback ports (in their own process group,
killed by that group's id at the end) and talks to them over HTTP only.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import httpx
from live_server import free_port

import seeask
from seeask.dialogue_log import Dialogue
from seeask.sim.bench.episode import gesture_of, perceived_scene, run_episode, world_of
from seeask.sim.bench.methods import BY_NAME
from seeask.sim.bench.protocol import protocol_episodes
from seeask.sim.users.simulated_user import SimulatedUser
from seeask.sim.users.user_profiles import PROFILES

ROOT = Path(__file__).resolve().parent.parent
STARTUP_S = 600  # importing the models' libraries in each worker is slow on a busy 2-core machine
FRESH = httpx.Limits(max_keepalive_connections=0)  # a new connection per request: any worker may take it
INSTRUCTION = "give me the cup"


def reference(*said: str) -> list[dict]:
    """What one in-process agent on three_cups does given the instruction and then the answers ``said``
    in this order: the sequential run that sessions served by several workers must reproduce, whichever
    questions the agent chooses to ask."""
    live = Dialogue(seeask.Scene.load(ROOT / "examples" / "three_cups.json"))
    return [live.say("instruct", INSTRUCTION).to_dict()] + [live.say("answer", a).to_dict() for a in said]


@contextmanager
def demo_server(data_dir: Path, workers: int = 1):
    """`seeask demo` on a free port with its sessions in ``data_dir``; yields (url, process)."""
    port = free_port()
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    command = [sys.executable, "-m", "seeask.app.cli", "demo", "--port", str(port), "--workers", str(workers)]
    with tempfile.TemporaryFile() as log:  # a file, not a pipe: a full pipe would stall the server
        process = subprocess.Popen(
            [*command, "--data-dir", str(data_dir)],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=log,
            start_new_session=True,  # its own process group: the workers die with it
        )
        url = f"http://127.0.0.1:{port}"
        try:
            deadline = time.monotonic() + STARTUP_S
            while True:
                if process.poll() is not None:
                    log.seek(0)
                    raise RuntimeError(f"seeask demo exited: {log.read().decode()[-2000:]}")
                try:
                    if httpx.get(f"{url}/api/examples", timeout=5).status_code == 200:
                        break
                except httpx.HTTPError:
                    pass
                if time.monotonic() > deadline:
                    raise RuntimeError(f"seeask demo did not start within {STARTUP_S} s")
                time.sleep(0.2)
            yield url, process
        finally:
            kill(process)


def kill(process: subprocess.Popen, sig: int = signal.SIGTERM) -> None:
    if process.poll() is None:
        os.killpg(process.pid, sig)  # the group this test started, by its id
    process.wait(timeout=30)


def answers(client: httpx.Client, sid: str, text: str) -> dict:
    response = client.post(f"/api/sessions/{sid}/answer", json={"text": text})
    assert response.status_code == 200, response.text
    return response.json()


def started(client: httpx.Client) -> str:
    sid = client.post("/api/sessions", json={"example": "three_cups"}).json()["session_id"]
    step = client.post(f"/api/sessions/{sid}/instruct", json={"text": INSTRUCTION}).json()
    assert step["action"] == reference()[0] and step["action"]["kind"] == "ask"
    return sid


def test_two_servers_on_one_store_share_sessions_and_serialise_answers(tmp_path):
    with demo_server(tmp_path) as (url_a, _), demo_server(tmp_path) as (url_b, _):
        a, b = httpx.Client(base_url=url_a, timeout=120), httpx.Client(base_url=url_b, timeout=120)
        expected = reference("the one on the left", "yes")
        assert expected[2]["kind"] == "grasp" and expected[2]["target"] == "cup-red"  # the left cup is red
        sid = started(a)  # created on one worker...
        moved = answers(b, sid, "the one on the left")  # ...answered on the other
        assert moved["action"] == expected[1] != expected[0]  # it moved on from the colour question
        assert a.get(f"/api/sessions/{sid}").json()["action"] == moved["action"]
        assert answers(a, sid, "yes")["action"] == expected[2]

        unsure = ("I'm not sure", "I don't know")
        in_turn = {order: reference(*order) for order in (unsure, unsure[::-1])}
        lost_update = {text: reference(text)[1] for text in unsure}  # an answer to the colour question
        for _ in range(3):  # two answers at once, one through each server, to a fresh session each time
            sid = started(a)
            barrier, replies = threading.Barrier(2), {}

            def send(client, text, sid=sid, barrier=barrier, replies=replies):
                barrier.wait()
                replies[text] = answers(client, sid, text)

            threads = [
                threading.Thread(target=send, args=(a, unsure[0])),
                threading.Thread(target=send, args=(b, unsure[1])),
            ]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            turns = a.get(f"/api/sessions/{sid}/transcript").json()["turns"]
            assert [t["kind"] for t in turns] == ["instruct", "answer", "answer"]  # both applied
            first, second = turns[1], turns[2]
            assert {first["user"], second["user"]} == set(unsure)
            # in turn: the second answer met the question the first one led to, never the colour question
            expected = in_turn[first["user"], second["user"]]
            assert [first["action"], second["action"]] == expected[1:]
            assert [first["robot"], second["robot"]] == [expected[1]["text"], expected[2]["text"]]
            assert second["action"] != lost_update[second["user"]]
            for turn in (first, second):
                assert replies[turn["user"]]["action"] == turn["action"]


def test_demo_with_two_workers_serves_one_session_from_either(tmp_path):
    with (
        demo_server(tmp_path, workers=2) as (url, supervisor),
        httpx.Client(base_url=url, limits=FRESH, timeout=120) as c,
    ):
        expected = reference("the one on the left", "yes")
        assert expected[2]["kind"] == "grasp" and expected[2]["target"] == "cup-red"
        crossed = None
        for _ in range(30):
            created = c.post("/api/sessions", json={"example": "three_cups"})
            sid = created.json()["session_id"]
            c.post(f"/api/sessions/{sid}/instruct", json={"text": INSTRUCTION})
            answered = c.post(f"/api/sessions/{sid}/answer", json={"text": "the one on the left"})
            assert answered.status_code == 200 and answered.json()["action"] == expected[1]
            if answered.headers["x-seeask-worker"] != created.headers["x-seeask-worker"]:
                crossed = sid
                break
        assert crossed is not None, "thirty sessions were all created and answered by one worker"
        done = c.post(f"/api/sessions/{crossed}/answer", json={"text": "yes"}).json()
        assert done["finished"] and done["action"] == expected[2]
        # the supervisor killed outright (no cleanup runs) takes its workers with it: no orphans
        workers = {int(created.headers["x-seeask-worker"]), int(answered.headers["x-seeask-worker"])}
        os.kill(supervisor.pid, signal.SIGKILL)
        supervisor.wait(timeout=30)
        deadline = time.monotonic() + 30
        while any(_alive(pid) for pid in workers) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not any(_alive(pid) for pid in workers), f"workers {workers} outlived their supervisor"


def _alive(pid: int) -> bool:
    """Running, and not merely a zombie waiting for whoever adopted it to reap it."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(") ")[1][0] != "Z"
    except (FileNotFoundError, IndexError):
        return False


def _dialogues_worth_interrupting(count: int) -> list:
    """Paper-protocol episodes where SeeAsk asks at least twice and every answer is usable, with the
    uninterrupted run of each (in-process, the reference)."""
    chosen = []
    for spec in protocol_episodes("paper", 0):
        result = run_episode(spec, BY_NAME["SeeAsk"], "paper")
        if result.questions >= 2 and result.unusable_answers == 0 and result.failure is None:
            chosen.append((spec, result))
            if len(chosen) == count:
                return chosen
    raise AssertionError(f"fewer than {count} episodes ask twice")


def _reply(user, step: dict, scene) -> str:
    """The user's answer to the robot's last action, seeing where it points."""
    action = seeask.Action(**step["action"])
    return user.reply(action, gesture_of(action, scene))


def test_sessions_survive_sigkill_with_the_outcomes_of_an_uninterrupted_run(tmp_path):
    profiles = {p.name: p for p in PROFILES}
    episodes = _dialogues_worth_interrupting(20)
    users, scenes, sessions, robot_said, actions = [], [], [], [], []
    with demo_server(tmp_path) as (url, process), httpx.Client(base_url=url, timeout=120) as c:
        for spec, reference in episodes:
            world = world_of(spec)
            scene = perceived_scene(spec, "paper", closed_vocabulary=False)
            user = SimulatedUser(world, spec.target, profiles[spec.profile], seed=spec.seed + 1)
            created = c.post("/api/sessions", json={"scene": scene.to_dict()})
            assert created.status_code == 201, created.text
            sid = created.json()["session_id"]
            step = c.post(f"/api/sessions/{sid}/instruct", json={"text": reference.instruction}).json()
            said = [step["action"]["text"]]
            for _ in range(reference.questions // 2):  # halfway: half of the questions answered
                step = answers(c, sid, _reply(user, step, scene))
                said.append(step["action"]["text"])
            users.append(user)
            scenes.append(scene)
            sessions.append(sid)
            robot_said.append(said)
            actions.append(step["action"])
        kill(process, signal.SIGKILL)
        assert process.returncode == -signal.SIGKILL

    with demo_server(tmp_path) as (url, _), httpx.Client(base_url=url, timeout=120) as c:
        for (spec, reference), user, scene, sid, said, action in zip(
            episodes, users, scenes, sessions, robot_said, actions, strict=True
        ):
            assert c.get(f"/api/sessions/{sid}").json()["action"] == action  # rebuilt where it stopped
            step = {"action": action, "finished": False}
            while not step["finished"]:
                step = answers(c, sid, _reply(user, step, scene))
                said.append(step["action"]["text"])
            assert step["action"]["target"] == reference.grasped_detection, spec  # the robot names detections
            assert said == [text for who, text in reference.transcript if who == "robot"], spec
            turns = c.get(f"/api/sessions/{sid}/transcript").json()["turns"]
            assert turns[-1]["questions_asked"] == reference.questions
    assert sum(r.success for _, r in episodes) > 10  # the dialogues are real ones, mostly won


def test_demo_refuses_bad_worker_counts(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", "demo", "--workers", "0", "--data-dir", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2 and "--workers must be at least 1" in done.stderr
    memory = subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", "demo", "--workers", "2", "--store", "memory"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert memory.returncode == 2 and "cannot share the memory store" in memory.stderr
