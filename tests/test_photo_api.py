"""The photo endpoint and the command line take hostile images as a person or an attacker sends them.

Real perception code on the tiny models: bombs, truncated and CMYK JPEGs, 16-bit PNGs and sideways phone
photos at the API and on the CLI; a hypothesis fuzz of the multipart endpoint that never sees a 500; and
the worker pools: a full perception queue answers 503 with Retry-After, and a photo stuck in perception
does not hold up another session's dialogue.
"""

from __future__ import annotations

import io
import threading
from concurrent.futures import ThreadPoolExecutor

import httpx
import numpy as np
import pytest
from hostile_images import (
    HEIGHT,
    WIDTH,
    cmyk_jpeg,
    encoded,
    exif_rotated,
    grey16_png,
    png_bomb,
    table_picture,
    truncated_jpeg,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from live_server import live_server
from PIL import Image
from test_cli import run_main

import seeask
from seeask.app.server import create_app
from seeask.app.work_pool import WorkPool
from seeask.perception.pipeline import Perceiver
from seeask.perception.tiny import build_tiny_models


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    return build_tiny_models(tmp_path_factory.mktemp("models"))


@pytest.fixture(scope="module")
def perceiver(tiny):
    detector, clip = tiny
    return Perceiver(detector=str(detector), clip=str(clip), device="cpu", threshold=0.0)


@pytest.fixture(scope="module")
def server(perceiver):
    app = create_app()
    app.state.perceiver = perceiver
    with live_server(app=app) as url:
        yield url


@pytest.fixture()
def client(server):
    with httpx.Client(base_url=server, timeout=120) as c:
        yield c


def post_photo(client, data: bytes, filename: str = "photo.jpg", content_type: str = "image/jpeg"):
    return client.post("/api/sessions/photo", files={"image": (filename, data, content_type)})


def served_picture(client, session) -> np.ndarray:
    response = client.get(session["image"]["url"])
    assert response.status_code == 200
    return np.asarray(Image.open(io.BytesIO(response.content)).convert("RGB")).astype(int)


def test_a_decompression_bomb_is_a_413_not_a_500(client):
    for bomb in (png_bomb(), png_bomb(8000, 8000)):
        response = post_photo(client, bomb, "bomb.png", "image/png")
        assert response.status_code == 413, response.text
        assert "over the cap of 40,000,000" in response.json()["error"]


def test_a_truncated_jpeg_is_a_400(client):
    response = post_photo(client, truncated_jpeg())
    assert response.status_code == 400
    assert response.json()["error"].startswith("not a readable image (truncated or corrupt JPEG data")


def test_a_gif_is_a_415_naming_what_is_accepted(client):
    gif = encoded(Image.fromarray(table_picture()), "GIF")
    response = post_photo(client, gif, "table.gif", "image/gif")
    assert response.status_code == 415
    assert response.json()["error"] == "GIF images are not accepted; send JPEG, PNG or WebP"


def test_a_photo_perceived_smaller_says_so_and_in_which_frame(client):
    wide = Image.fromarray(table_picture()).resize((3200, 480))
    session = post_photo(client, encoded(wide, "PNG"), "wide.png", "image/png").json()
    assert (session["image"]["width"], session["image"]["height"]) == (1280, 192)
    assert any("3200x480" in w and "1280x192" in w for w in session["warnings"]), session["warnings"]
    small = post_photo(client, encoded(Image.fromarray(table_picture()), "PNG"), "small.png", "image/png")
    assert small.json()["warnings"] == []


@pytest.mark.parametrize("make", [cmyk_jpeg, grey16_png], ids=["cmyk-jpeg", "16-bit-png"])
def test_cmyk_and_16_bit_photos_are_perceived(client, make):
    response = post_photo(client, make())
    assert response.status_code == 201, response.text
    session = response.json()
    assert session["image"]["width"] == WIDTH and session["image"]["height"] == HEIGHT
    assert len(session["objects"]) >= 1
    picture = served_picture(client, session)
    if make is cmyk_jpeg:  # the colours survived: red block red, blue block blue
        assert picture[50, 40].argmax() == 0 and picture[85, 125].argmax() == 2
    else:  # the ramp is scaled, not clipped to white
        assert picture[0, 0, 0] < 10 and abs(picture[0, WIDTH // 2, 0] - 128) <= 2
    # the tiny models' labels and colours are random: ask by place, which comes from the boxes alone
    left = {"text": "the thing on the left"}
    step = client.post(f"/api/sessions/{session['session_id']}/instruct", json=left)
    assert step.status_code == 200, step.text


def test_a_clip_photo_session_keeps_its_clip_scorer_in_every_worker(perceiver):
    """Two servers over one session store: the one that perceived the photo talks through CLIP, and so
    does the other, which never saw the photo and rebuilds the agent from the stored transcript and
    image; both answer alike."""
    from fastapi.testclient import TestClient

    from seeask.app.sessions import MemoryBackend, SessionStore
    from seeask.perception.clip_scorer import ClipScorer

    backend = MemoryBackend()
    apps = [create_app(SessionStore(backend)) for _ in range(2)]
    for app in apps:
        app.state.perceiver = perceiver
    here, there = (TestClient(app) for app in apps)
    photo = encoded(Image.fromarray(table_picture()), "PNG")
    created = [here.post("/api/sessions/photo", files={"image": ("t.png", photo, "image/png")}) for _ in "ab"]
    ids = [response.json()["session_id"] for response in created]
    said = {"text": "the thing on the left"}
    steps = [
        c.post(f"/api/sessions/{sid}/instruct", json=said) for c, sid in zip((here, there), ids, strict=True)
    ]
    assert [step.status_code for step in steps] == [200, 200], steps[1].text
    assert steps[0].json()["action"] == steps[1].json()["action"]
    for app, sid in zip(apps, ids, strict=True):
        assert isinstance(app.state.store.get(sid).agent.grounder.scorer, ClipScorer)
    assert apps[1].state.store.replays >= 1 and apps[0].state.store.replays == 0


def test_a_sideways_phone_photo_is_perceived_upright(client):
    upright = post_photo(client, encoded(Image.fromarray(table_picture()), "PNG"), "up.png", "image/png")
    sideways = post_photo(client, exif_rotated("PNG"), "side.png", "image/png")
    assert upright.status_code == sideways.status_code == 201, sideways.text
    up, side = upright.json(), sideways.json()
    assert (side["image"]["width"], side["image"]["height"]) == (WIDTH, HEIGHT)
    # the same detections in the same frame: boxes, hence the grid and left/right, are the upright ones
    assert [o["box"] for o in side["objects"]] == [o["box"] for o in up["objects"]]
    phone = post_photo(client, exif_rotated("JPEG"))
    assert phone.status_code == 201, phone.text
    picture = served_picture(client, phone.json())
    assert picture.shape == (HEIGHT, WIDTH, 3)
    assert picture[50, 40].argmax() == 0 and picture[85, 125].argmax() == 2  # red left, blue right
    for obj in phone.json()["objects"]:
        x0, y0, x1, y1 = obj["box"]
        assert 0 <= x0 < x1 <= WIDTH and 0 <= y0 < y1 <= HEIGHT


def test_the_cli_gives_one_line_errors_and_upright_scenes(tiny, tmp_path, monkeypatch, capsys):
    detector, clip = tiny
    monkeypatch.setenv("SEEASK_DETECTOR", str(detector))
    monkeypatch.setenv("SEEASK_CLIP", str(clip))
    files = {
        "bomb.png": png_bomb(),
        "cut.jpg": truncated_jpeg(),
        "cmyk.jpg": cmyk_jpeg(),
        "grey16.png": grey16_png(),
        "phone.jpg": exif_rotated("JPEG"),
    }
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    expected_errors = {
        "bomb.png": "pixels, over the cap of 40,000,000",
        "cut.jpg": "cannot read image (truncated or corrupt JPEG data",
    }
    for name, message in expected_errors.items():
        for command in (["perceive", str(tmp_path / name)], ["chat", "--image", str(tmp_path / name)]):
            monkeypatch.setattr("builtins.input", lambda prompt="": "give me the block")
            code, _, stderr = run_main(monkeypatch, capsys, *command, "--threshold", "0")
            assert code == 2, (command, stderr)
            lines = stderr.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith(f"error: {tmp_path / name}: ")
            assert message in lines[0]
    for name in ("cmyk.jpg", "grey16.png", "phone.jpg"):
        out = tmp_path / f"{name}.json"
        code, _, stderr = run_main(
            monkeypatch, capsys, "perceive", str(tmp_path / name), "-o", str(out), "--threshold", "0"
        )
        assert code == 0, stderr
        scene = seeask.Scene.load(out)
        assert (scene.image.width, scene.image.height) == (WIDTH, HEIGHT)  # the phone photo too: upright
        for x0, y0, x1, y1 in (o.box for o in scene.objects):
            assert 0 <= x0 < x1 <= WIDTH and 0 <= y0 < y1 <= HEIGHT


# -- fuzz: whatever arrives as multipart, the answer is never a 500 ---------------------------------------

MODES = {
    "JPEG": ["RGB", "L", "CMYK"],
    "PNG": ["RGB", "L", "P", "RGBA", "LA", "1", "I;16"],
    "WEBP": ["RGB", "RGBA"],
}


@st.composite
def hostile_photo(draw) -> bytes:
    """A real image in an allowed format, with metadata chosen to confuse: orientation, ICC, EXIF, text."""
    fmt = draw(st.sampled_from(sorted(MODES)))
    size = (draw(st.integers(1, 200)), draw(st.integers(1, 200)))
    image = Image.fromarray(table_picture()).resize(size).convert(draw(st.sampled_from(MODES[fmt])))
    params: dict = {}
    exif = Image.Exif()
    exif[0x0112] = draw(st.integers(0, 65535))  # orientation, valid (1-8) or not
    if draw(st.booleans()):
        params["exif"] = exif.tobytes()
    elif draw(st.booleans()):
        params["exif"] = b"Exif\x00\x00" + draw(st.binary(max_size=200))
    if draw(st.booleans()):
        params["icc_profile"] = draw(st.binary(min_size=1, max_size=600))
    if fmt == "PNG" and draw(st.booleans()):
        from PIL.PngImagePlugin import PngInfo

        info = PngInfo()
        info.add_text(draw(st.text("abcXYZ", min_size=1, max_size=8)), draw(st.text(max_size=300)))
        params["pnginfo"] = info
    return encoded(image, fmt, **params)


_content_types = st.one_of(
    st.sampled_from(["image/jpeg", "image/png", "application/octet-stream", "text/plain", "", "image/gif"]),
    st.text(max_size=40),
)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    data=st.one_of(st.binary(max_size=4096), hostile_photo()),
    filename=st.text(max_size=60),
    content_type=_content_types,
    field=st.sampled_from(["image", "image", "photo", ""]),
)
def test_the_multipart_photo_endpoint_never_answers_500(server, data, filename, content_type, field):
    headers = {"x-forwarded-for": "127.0.0.1"}
    with httpx.Client(base_url=server, timeout=120) as c:
        try:
            files = {field: (filename, data, content_type or None)}
            response = c.post("/api/sessions/photo", files=files, headers=headers)
        except (UnicodeEncodeError, ValueError):  # httpx cannot even form this request: nothing was sent
            return
    assert response.status_code < 500 or response.status_code == 503, response.text
    assert response.status_code in (201, 400, 413, 415, 422), response.text
    if response.status_code != 201:
        message = response.json().get("error")
        assert message and "Traceback" not in message, response.text


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    content_type=st.one_of(
        st.just("multipart/form-data"),
        st.builds(lambda b: f"multipart/form-data; boundary={b}", st.text("abc-_0123456789", max_size=70)),
        st.text(max_size=60),
    ),
    body=st.binary(max_size=2048),
)
def test_raw_bodies_and_headers_never_make_a_500(server, content_type, body):
    with httpx.Client(base_url=server, timeout=60) as c:
        try:
            response = c.post("/api/sessions/photo", content=body, headers={"content-type": content_type})
        except (UnicodeEncodeError, ValueError, httpx.LocalProtocolError):
            return
    assert response.status_code in (400, 413, 415, 422), response.text


# -- the worker pools ----------------------------------------------------------------------------------


class HeldPerceiver:
    """The tiny perceiver behind a gate: each photo waits until the test opens it (a 'slow photo')."""

    def __init__(self, perceiver: Perceiver):
        self.perceiver, self.started, self.gate = perceiver, threading.Event(), threading.Event()
        self.tier = perceiver.tier  # the session's source names it

    def perceive(self, image):
        self.started.set()
        assert self.gate.wait(60), "the test never released the photo"
        return self.perceiver.perceive(image)


def test_a_stuck_photo_neither_stalls_dialogues_nor_queues_without_bound(perceiver):
    app = create_app(pools=(WorkPool("perception", 1, 0), WorkPool("dialogue", 2, 8)))
    held = app.state.perceiver = HeldPerceiver(perceiver)
    photo = encoded(Image.fromarray(table_picture()), "PNG")
    with (
        live_server(app=app) as url,
        httpx.Client(base_url=url, timeout=120) as c,
        ThreadPoolExecutor(1) as bg,
    ):
        slow = bg.submit(post_photo, c, photo, "slow.png", "image/png")
        assert held.started.wait(60)
        refused = post_photo(c, photo, "second.png", "image/png")  # the one worker is busy, no queue
        assert refused.status_code == 503 and int(refused.headers["retry-after"]) >= 1
        assert "the server is busy" in refused.json()["error"]
        # meanwhile another session's whole dialogue runs to the grasp
        session = c.post("/api/sessions", json={"example": "three_cups"}).json()
        step = c.post(f"/api/sessions/{session['session_id']}/instruct", json={"text": "the blue cup"}).json()
        for _ in range(6):
            if step["finished"]:
                break
            step = c.post(f"/api/sessions/{session['session_id']}/answer", json={"text": "yes"}).json()
        assert step["action"]["kind"] == "grasp"
        assert not slow.done()  # all of that happened while the photo was still in perception
        held.gate.set()
        assert slow.result(timeout=120).status_code == 201
