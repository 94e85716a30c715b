"""The HTTP API and the demo page through real HTTP on loopback: API, limits, isolation, load, browser."""

from __future__ import annotations

import io
import json
import re
import shutil
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
import numpy as np
import pytest
from live_server import live_server
from truthful_user import TruthfulUser

import seeask
from seeask.app.sessions import SessionStore
from seeask.errors import SceneWarning

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
README = Path(__file__).resolve().parent.parent / "README.md"


@pytest.fixture(scope="module")
def server():
    with live_server() as url:
        yield url


@pytest.fixture()
def client(server):
    with httpx.Client(base_url=server, timeout=120) as c:
        yield c


def new_session(client, **body):
    response = client.post("/api/sessions", json=body)
    assert response.status_code == 201, response.text
    return response.json()


def test_a_dialogue_over_http(client):
    session = new_session(client, example="three_cups")
    sid = session["session_id"]
    assert len(sid) >= 32 and {o["id"] for o in session["objects"]} >= {"cup-red", "cup-blue", "cup-green"}
    det = session["detections"][0]
    assert set(det) == {"id", "bbox", "results"} and set(det["bbox"]) == {"center", "size_x", "size_y"}
    step = client.post(f"/api/sessions/{sid}/instruct", json={"text": "give me the cup"}).json()
    assert set(step["action"]) == {"kind", "text", "question", "target", "args"}
    while not step["finished"]:
        step = client.post(f"/api/sessions/{sid}/answer", json={"text": "the blue one"}).json()
    assert step["action"]["kind"] == "grasp" and step["action"]["target"] == "cup-blue"
    state = client.get(f"/api/sessions/{sid}").json()
    assert state["history"][0] == {"speaker": "user", "text": "give me the cup"}
    assert client.delete(f"/api/sessions/{sid}").status_code == 204
    assert client.get(f"/api/sessions/{sid}").status_code == 404


def test_a_grasp_after_unhelpful_answers_admits_it_is_a_guess_over_http(client):
    sid = new_session(client, example="three_cups")["session_id"]
    step = client.post(f"/api/sessions/{sid}/instruct", json={"text": "give me the cup"}).json()
    asked = 0
    while not step["finished"]:
        asked += 1
        step = client.post(f"/api/sessions/{sid}/answer", json={"text": "I don't know"}).json()
    action = step["action"]
    assert asked == 5 and action["kind"] == "grasp"
    assert action["text"].startswith("I've used up my questions and I'm not sure; I'll try the")
    assert action["text"].endswith("(33%).") and action["args"]["confidence"] < 0.34


def test_an_answer_out_of_order_names_the_route_to_call_not_a_python_method(client):
    sid = new_session(client, example="three_cups")["session_id"]
    early = client.post(f"/api/sessions/{sid}/answer", json={"text": "yes"})
    assert early.status_code == 400
    assert early.json()["error"] == (
        f'no instruction yet: POST /api/sessions/{sid}/instruct first, with a body such as {{"text": "give me'
        ' the cup"}'
    )
    client.post(f"/api/sessions/{sid}/instruct", json={"text": "give me the blue cup"})
    late = client.post(f"/api/sessions/{sid}/answer", json={"text": "yes"})
    assert late.status_code == 400
    assert late.json()["error"] == (
        f"the dialogue is over (grasped 'cup-blue'): POST /api/sessions/{sid}/instruct with a new instruction"
        " to start anew"
    )
    assert "()" not in early.json()["error"] + late.json()["error"]


def test_the_readmes_http_example_is_what_the_api_answers(client):
    """The README's curl dialogue, replayed: each reply's kind, text, question and target as shown."""
    block = README.read_text().split("## HTTP API", 1)[1].split("```bash", 1)[1].split("```", 1)[0]
    said = re.findall(r"-d '(\{\"text\": [^']+\})'", block)
    shown = re.findall(
        r'# \{"action": \{"kind": "(\w+)", "text": "([^"]+)", "question": ([^,]+), "target": ([^,]+),', block
    )
    assert len(said) == len(shown) == 2, block
    sid = new_session(client, example=re.search(r'"example": "(\w+)"', block).group(1))["session_id"]
    for k, (body, (kind, text, question, target)) in enumerate(zip(said, shown, strict=True)):
        route = "instruct" if k == 0 else "answer"
        action = client.post(f"/api/sessions/{sid}/{route}", json=json.loads(body)).json()["action"]
        assert (action["kind"], action["text"]) == (kind, text)
        assert (action["question"], action["target"]) == (json.loads(question), json.loads(target))


def test_the_readme_lists_the_reasons_a_grasp_report_may_give(client):
    from seeask.robot.executor import REASONS

    listed = re.search(
        r"`reason` of a GraspResult, and of a robot's `report` over HTTP, is one of (.*?) \(",
        " ".join(README.read_text().split()),
    )
    assert listed and re.findall(r"`(\w+)`", listed.group(1)) == list(REASONS)
    schema = client.get("/openapi.json").json()["components"]["schemas"]["GraspReport"]
    assert schema["properties"]["reason"]["enum"] == list(REASONS)


def test_a_scene_json_and_a_generated_world(client):
    scene = json.loads((EXAMPLES / "mugs_and_bowls.json").read_text())
    scene["image"] = {"width": 640, "height": 480, "path": "/etc/passwd"}
    session = new_session(client, scene=scene)
    assert session["image"]["url"] is None  # the path in the request was dropped, never read
    assert session["warnings"] == []
    scene["objects"][0]["lable"] = "mug"  # a client never sees a Python warning: the response says it
    with pytest.warns(SceneWarning):  # the server's own log gets the warning as well
        warned = new_session(client, scene=scene)
    assert warned["warnings"] == ["scene: kept but not used: objects[0].lable (did you mean 'label'?)"]
    generated = new_session(client, seed=3)
    assert generated["source"] == "generated world 3"
    image = client.get(generated["image"]["url"])
    assert image.status_code == 200 and image.content[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("method", "path", "body", "status", "message"),
    [
        ("post", "/api/sessions", {"example": "../../etc/passwd"}, 400, "unknown example"),
        ("post", "/api/sessions", {"example": "three_cups", "seed": 1}, 400, "give one of"),
        (
            "post",
            "/api/sessions",
            {"scene": {"objects": []}},
            400,
            "objects: a scene needs at least one object",
        ),
        (
            "post",
            "/api/sessions",
            {"scene": {"objects": [{"id": "a", "label": "cup", "box": [9, 1, 2, 3]}]}},
            400,
            "objects[0].box: x1 (2) must be greater than x0 (9)",
        ),
        ("post", "/api/sessions", {"path": "/etc/passwd"}, 422, "path"),
        ("post", "/api/sessions/not-a-session/answer", {"text": "yes"}, 404, "no such session"),
    ],
)
def test_errors_are_json_and_name_the_problem(client, method, path, body, status, message):
    response = getattr(client, method)(path, json=body)
    assert response.status_code == status
    assert message in response.json()["error"]


@pytest.mark.parametrize(
    ("content", "content_type", "message"),
    [
        (b'{"text":\n x}', "application/json", "request body is not valid JSON (line 2, column 2)"),
        (b"", "application/json", "request body is missing"),
        (b'{"text": "the cup"}', None, "the request has no content type"),
        (b"text=cup", "application/x-www-form-urlencoded", "'application/x-www-form-urlencoded' is not JSON"),
        (b"[1, 2]", "application/json", "request body must be a JSON object"),
        (b'{"txt": "the cup"}', "application/json", "field 'text' is missing"),
        (b'{"text": 5}', "application/json", "field 'text': Input should be a valid string"),
        (b'{"text": "the cup", "x": 1}', "application/json", "unknown field 'x'"),
    ],
)
def test_malformed_requests_are_named(client, content, content_type, message):
    sid = new_session(client, example="three_cups")["session_id"]
    headers = {"content-type": content_type} if content_type else {}
    response = client.post(f"/api/sessions/{sid}/instruct", content=content, headers=headers)
    assert response.status_code == 422
    assert message in response.json()["error"]


def test_the_remaining_error_messages(client):
    sid = new_session(client, example="three_cups")["session_id"]
    no_image = client.get(f"/api/sessions/{sid}/image")
    assert no_image.status_code == 404 and no_image.json()["error"] == "this session's scene has no image"
    many = {"objects": [{"id": f"o{i}", "label": "cup", "box": [i, 0, i + 1, 1]} for i in range(61)]}
    too_many = client.post("/api/sessions", json={"scene": many})
    assert too_many.status_code == 400
    assert too_many.json()["error"] == "a scene may have at most 60 objects, this one has 61"
    lost = client.get("/api/sessions/not-a-session")
    assert lost.status_code == 404 and "create one with POST /api/sessions" in lost.json()["error"]
    huge = client.post(
        "/api/sessions",
        content=b"{" + b" " * (21 * 1024 * 1024) + b"}",
        headers={"content-type": "application/json"},
    )
    assert huge.status_code == 413 and "is over the limit of 20971520 bytes" in huge.json()["error"]


def test_limits_on_text_and_body(client):
    sid = new_session(client, example="three_cups")["session_id"]
    long = client.post(f"/api/sessions/{sid}/instruct", json={"text": "cup " * 600})
    assert long.status_code == 422 and "at most 2048 characters" in long.json()["error"]
    huge = client.post(
        "/api/sessions",
        content=b"{" + b" " * (21 * 1024 * 1024) + b"}",
        headers={"content-type": "application/json"},
    )
    assert huge.status_code == 413
    nonsense = client.post(f"/api/sessions/{sid}/instruct", json={"text": "asdf qwerty"})
    assert nonsense.status_code == 400 and "nothing in the scene looks like" in nonsense.json()["error"]
    early = client.post(f"/api/sessions/{sid}/answer", json={"text": "yes"})
    assert early.status_code == 400 and "instruct" in early.json()["error"]


def test_a_photo_without_weights_is_a_clear_503(client, monkeypatch):
    from PIL import Image

    monkeypatch.setenv("SEEASK_DETECTOR", "no-such-org/no-such-detector")
    buffer = io.BytesIO()
    Image.new("RGB", (64, 48), (200, 30, 30)).save(buffer, format="PNG")
    response = client.post(
        "/api/sessions/photo", files={"image": ("table.png", buffer.getvalue(), "image/png")}
    )
    assert response.status_code == 503 and "no-such-org/no-such-detector" in response.json()["error"]
    broken = client.post("/api/sessions/photo", files={"image": ("x.png", b"not an image", "image/png")})
    assert broken.status_code == 400 and "not a readable image" in broken.json()["error"]
    boundary = "seeask-test-boundary"
    head = (
        f'--{boundary}\r\ncontent-disposition: form-data; name="image"; filename="big.png"\r\n'
        "content-type: image/png\r\n\r\n"
    ).encode()
    chunks = [head, *[b"0" * (1024 * 1024)] * 21, f"\r\n--{boundary}--\r\n".encode()]
    oversized = client.post(  # chunked, so no content-length: the endpoint's own limit answers
        "/api/sessions/photo",
        content=iter(chunks),
        headers={"content-type": f"multipart/form-data; boundary={boundary}"},
    )
    assert oversized.status_code == 413 and "the image is over the limit" in oversized.json()["error"]


def test_a_photo_sent_as_a_raw_body_is_told_how_to_upload_it(client):
    raw = client.post("/api/sessions/photo", content=b"\xff\xd8\xff", headers={"content-type": "image/jpeg"})
    assert raw.status_code == 422
    assert "multipart/form-data upload in the field 'image'" in raw.json()["error"]
    assert "'image/jpeg' body" in raw.json()["error"]


def test_openapi_names_the_errors_each_route_answers_with(client):
    paths = client.get("/openapi.json").json()["paths"]
    photo = paths["/api/sessions/photo"]["post"]["responses"]
    assert {"201", "400", "413", "415", "429", "503"} <= set(photo)
    assert photo["415"]["content"]["application/json"]["schema"] == {"$ref": "#/components/schemas/ErrorOut"}
    assert {"400", "404", "409"} <= set(paths["/api/sessions/{session_id}/answer"]["post"]["responses"])
    assert "404" in paths["/api/sessions/{session_id}"]["get"]["responses"]


def test_idle_sessions_expire_and_the_number_is_bounded():
    store = SessionStore(ttl_s=1.0, max_sessions=2)
    with live_server(store) as url, httpx.Client(base_url=url, timeout=60) as c:
        first = new_session(c, example="three_cups")["session_id"]
        new_session(c, example="three_cups")
        full = c.post("/api/sessions", json={"example": "three_cups"})
        assert full.status_code == 429 and "already holds 2 sessions" in full.json()["error"]
        time.sleep(1.2)
        assert c.get(f"/api/sessions/{first}").status_code == 404
        assert c.post("/api/sessions", json={"example": "three_cups"}).status_code == 201


def run_dialogue_over_http(url: str, scene_name: str, target: str) -> tuple[str, str]:
    scene = seeask.Scene.load(EXAMPLES / f"{scene_name}.json")
    user = TruthfulUser(scene, target)
    with httpx.Client(base_url=url, timeout=120) as c:
        sid = new_session(c, example=scene_name)["session_id"]
        step = c.post(f"/api/sessions/{sid}/instruct", json={"text": user.instruction()}).json()
        for _ in range(6):
            if step["finished"]:
                break
            action = seeask.Action(**step["action"])
            step = c.post(f"/api/sessions/{sid}/answer", json={"text": user.reply(action)}).json()
        return target, step["action"]["target"]


def test_twenty_concurrent_sessions_without_cross_talk(server):
    """A bounded load test on loopback: 20 sessions at once, each a whole dialogue with its own target."""
    jobs = []
    for name in ("three_cups", "mugs_and_bowls", "fruit_table", "kitchen_utensils"):
        scene = json.loads((EXAMPLES / f"{name}.json").read_text())
        jobs += [(name, obj["id"]) for obj in scene["objects"][:5]]
    jobs = jobs[:20]
    assert len(jobs) == 20
    with ThreadPoolExecutor(20) as pool:
        results = list(pool.map(lambda job: run_dialogue_over_http(server, *job), jobs, timeout=600))
    assert all(wanted == grasped for wanted, grasped in results), results


def test_openapi_with_schemathesis(server):
    import schemathesis
    from hypothesis import HealthCheck, given, settings

    schema = schemathesis.openapi.from_url(f"{server}/openapi.json")
    failures = []
    for operation in schema.get_all_operations():
        op = operation.ok()

        @settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
        @given(case=op.as_strategy())
        def check(case):
            response = case.call(timeout=60)
            if response.status_code >= 500 and response.status_code != 503:
                failures.append((case.operation.label, response.status_code, response.text[:200]))

        check()
    assert not failures, failures[:5]


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Debian chromium is not installed")
def test_a_table_chosen_while_the_first_still_loads_is_the_one_kept(server):
    """The page's first table is slow to come; the user picks another meanwhile (or uploads a photo).
    The late reply must not replace the table the user chose, nor greet twice."""
    from playwright.sync_api import sync_playwright

    held = []
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=shutil.which("chromium"), headless=True, args=["--no-sandbox"]
        )
        page = browser.new_page()
        page.route(
            "**/api/sessions",
            lambda route: held.append(route) if not held else route.continue_(),
        )
        page.goto(f"{server}/?scene=three_cups")
        page.wait_for_function("document.getElementById('scene-picker').options.length > 2")
        while not held:
            page.wait_for_timeout(50)
        page.select_option("#scene-picker", "mugs_and_bowls")
        page.click("#new-scene")
        page.wait_for_function("document.getElementById('status').textContent.includes('mugs_and_bowls')")
        held[0].continue_()  # the first table's reply arrives last
        page.wait_for_timeout(1500)
        status = page.text_content("#status")
        greetings = page.eval_on_selector_all("#log .robot", "els => els.length")
        browser.close()
    assert "mugs_and_bowls" in status and greetings == 1


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Debian chromium is not installed")
def test_the_page_in_headless_chromium(server, tmp_path):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=shutil.which("chromium"),
            headless=True,
            args=[
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--disable-component-update",
                "--no-first-run",
                "--disable-sync",
            ],
        )
        page = browser.new_page(viewport={"width": 1280, "height": 800})
        page.goto(f"{server}/?scene=three_cups")
        page.wait_for_selector(".bar")
        page.fill("#text", "give me the cup")
        page.click("#send")
        for _ in range(6):
            page.wait_for_function("document.querySelectorAll('#log .robot').length >= 2")
            if page.query_selector("#grasped"):
                break
            count = page.eval_on_selector_all("#log .robot", "els => els.length")
            page.fill("#text", "the blue one")
            page.click("#send")
            page.wait_for_function(f"document.querySelectorAll('#log .robot').length > {count}")
        grasped = page.wait_for_selector("#grasped")
        assert grasped.get_attribute("data-object") == "cup-blue"
        assert page.query_selector(".bar.grasped").get_attribute("data-object") == "cup-blue"
        messages = page.eval_on_selector_all("#log > div", "els => els.length")
        page.fill("#text", "   ")
        page.click("#send")  # an empty send does nothing
        page.wait_for_timeout(300)
        assert page.eval_on_selector_all("#log > div", "els => els.length") == messages
        page.fill("#text", "give me the cup left of the bowl")
        page.click("#send")  # a new instruction after the grasp starts a new dialogue on the same scene
        page.wait_for_function(f"document.querySelectorAll('#log > div').length >= {messages + 2}")
        assert page.query_selector("#log .err") is None
        if page.eval_on_selector_all("#grasped", "els => els.length"):  # grasped at once: the new target
            assert page.get_attribute("#grasped", "data-object") == "cup-red"
            assert page.query_selector(".bar.grasped").get_attribute("data-object") == "cup-red"
        else:  # a question: the old grasp is no longer marked
            assert page.query_selector(".bar.grasped") is None
        in_view = "(() => { const log = document.getElementById('log'); "
        in_view += "return log.scrollTop + log.clientHeight >= log.scrollHeight - 2; })()"
        assert page.evaluate(in_view)  # the newest message is scrolled into view
        shot = tmp_path / "demo.png"
        page.screenshot(path=str(shot))
        browser.close()
    assert shot.stat().st_size > 10_000
    Path("test-artifacts").mkdir(exist_ok=True)
    shutil.copy(shot, Path("test-artifacts") / "demo.png")


def test_the_page_draws_the_table_before_any_request(server):
    """Every API request hangs: the page still shows the scene (inlined), not a blank 'loading'."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=shutil.which("chromium"), headless=True, args=["--no-sandbox", "--disable-gpu"]
        )
        page = browser.new_page(viewport={"width": 1280, "height": 800})
        page.route("**/api/**", lambda route: None)  # never answered
        page.goto(f"{server}/?scene=three_cups", wait_until="domcontentloaded")
        assert page.text_content("#status") == "example three_cups (6 objects)"
        assert page.eval_on_selector_all(".bar", "els => els.length") == 6
        # the blue cup's box centre is painted blue on the canvas
        pixel = page.evaluate(
            "(() => { const c = document.getElementById('canvas').getContext('2d');"
            " return Array.from(c.getImageData(320, 370, 1, 1).data); })()"
        )
        browser.close()
    assert pixel[2] > 200 and pixel[0] < 60, pixel


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Debian chromium is not installed")
def test_the_page_draws_each_kind_of_object_as_it_looks(server):
    """Without a photo the page draws objects itself: a carrot tapers to a tip, a wine glass stands on a
    thin stem, an apple is round, a donut has a hole, a book fills its box; each in its own colour."""
    from playwright.sync_api import sync_playwright

    objects = [
        {"id": "carrot", "label": "carrot", "box": [40, 40, 240, 80], "color": "orange"},
        {"id": "glass", "label": "wine glass", "box": [300, 40, 380, 200], "color": "red"},
        {"id": "apple", "label": "apple", "box": [440, 40, 540, 140], "color": "green"},
        {"id": "donut", "label": "donut", "box": [40, 260, 160, 380], "color": "pink"},
        {"id": "book", "label": "book", "box": [240, 260, 360, 400], "color": "blue"},
        {"id": "coke", "label": "Coke can", "box": [440, 260, 500, 400], "color": "red"},
    ]
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=shutil.which("chromium"), headless=True, args=["--no-sandbox", "--disable-gpu"]
        )
        page = browser.new_page(viewport={"width": 1280, "height": 800})
        page.route("**/api/**", lambda route: None)  # only the page's own drawing
        page.goto(f"{server}/?scene=three_cups", wait_until="domcontentloaded")
        pixels = page.evaluate(
            """(objects) => {
                shown = newView({image: null, objects: objects, belief: {}}, "x"); draw();
                const c = document.getElementById('canvas').getContext('2d');
                const out = {};
                for (const o of objects) {
                    const [x0, y0, x1, y1] = o.box;
                    out[o.id] = Array.from(c.getImageData(x0, y0, x1 - x0, y1 - y0).data);
                }
                return out;
            }""",
            objects,
        )
        browser.close()
    css = {"orange": (255, 165, 0), "red": (255, 0, 0), "green": (0, 128, 0), "pink": (255, 192, 203)}
    css["blue"] = (0, 0, 255)
    for obj in objects:
        x0, y0, x1, y1 = obj["box"]
        rgba = np.array(pixels[obj["id"]], dtype=float).reshape(y1 - y0, x1 - x0, 4)[:, :, :3]
        own = np.linalg.norm(rgba - np.array(css[obj["color"]]), axis=2)
        table = np.linalg.norm(rgba - np.array((0xD8, 0xCB, 0xB3)), axis=2)  # the page's table colour
        painted = (own < 60) & (own < table)  # its own colour, not the table's
        obj["painted"] = painted
        assert painted.mean() > 0.15, obj["id"]
    carrot = objects[0]["painted"]
    assert carrot[:, 20].mean() > 0.7 and carrot[:, -15].mean() < 0.35  # thick top, thin tip
    glass = objects[1]["painted"]
    assert glass[30].mean() > 0.6 and glass[120].mean() < 0.25  # a wide bowl on a narrow stem
    apple = objects[2]["painted"]
    assert apple[50, 50] and not apple[4, 4] and not apple[-5, -5]  # round: its box's corners are table
    donut = objects[3]["painted"]
    assert not donut[60, 60] and donut[60, 10]  # a hole in the middle of a ring
    assert objects[4]["painted"].mean() > 0.8  # a book is a slab
    coke = objects[5]["painted"]  # a can by its head noun: straight sides, not a round fruit
    assert coke[70, 3] and coke[70, -4]
