"""The demo page as a person uses it: one session on screen at a time, the chat's help, and how it looks."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from browser import browser_page, needs_chromium
from hostile_images import png_bomb
from live_server import live_server

ROOT = Path(__file__).resolve().parent.parent
FRUITS = ROOT / "seeask" / "perception" / "data" / "photos" / "fruits.jpg"
SLOW = 180_000  # ms: the first instruction loads the language models on a busy machine
ROBOT_LINES = "document.querySelectorAll('#log .robot').length"
ERRORS = "document.querySelectorAll('#log .err').length"


@needs_chromium
def test_a_rejected_upload_leaves_the_session_on_screen_whole():
    """A simulated table chosen after the first table loaded; a text file and then a 54 MP PNG are
    refused. The table, its dialogue, the picker and the status stay, and the next instruction goes to
    that table's session, not to the one the page made first."""
    with live_server() as url, browser_page() as page:
        made = {}  # session id -> source, as the server created them for this page
        page.on(
            "response",
            lambda r: (
                made.update({r.json()["session_id"]: r.json()["source"]})
                if r.url.endswith("/api/sessions") and r.status == 201
                else None
            ),
        )
        sent = []
        page.on("request", lambda r: sent.append(r.url) if r.url.endswith(("/instruct", "/answer")) else None)
        page.goto(f"{url}/?seed=3")
        page.wait_for_function("document.getElementById('view').dataset.session !== ''", timeout=SLOW)
        page.select_option("#scene-picker", "simulated")
        page.wait_for_function(
            "document.getElementById('status').textContent.startsWith('generated world 3')", timeout=SLOW
        )
        status, log = page.text_content("#status"), page.inner_text("#log")
        on_screen = page.get_attribute("#view", "data-session")
        assert made[on_screen] == "generated world 3" and len(made) == 2  # three_cups first, then this
        world = page.eval_on_selector_all(".bar", "els => els.map(e => e.dataset.object)")
        for k, (name, data, kind) in enumerate(
            [
                ("notes.txt", b"not a picture at all", "text/plain"),
                ("huge.png", png_bomb(9000, 6000), "image/png"),
            ]
        ):
            page.set_input_files("#photo", files=[{"name": name, "mimeType": kind, "buffer": data}])
            page.wait_for_function(f"{ERRORS} > {k}", timeout=SLOW)
            error = page.eval_on_selector_all("#log .err", "els => els[els.length - 1].textContent")
            assert error.startswith(f"Could not use your photo {name}: ") and error.endswith(
                f"Still on {status}."
            )
            assert page.text_content("#status") == status
            assert page.eval_on_selector("#scene-picker", "s => s.value") == "simulated"
            assert page.get_attribute("#view", "data-session") == on_screen
            assert page.inner_text("#log").startswith(log)  # the dialogue so far is kept, the error added
        assert "9000 x 6000 = 54,000,000 pixels, over the cap" in error, error
        before = page.evaluate(ROBOT_LINES)
        page.fill("#text", "give me the donut")  # only world 3 has donuts
        page.click("#send")
        page.wait_for_function(f"{ROBOT_LINES} > {before}", timeout=SLOW)
        assert sent == [f"{url}/api/sessions/{on_screen}/instruct"]
        reply = page.eval_on_selector_all("#log .robot", "els => els[els.length - 1].textContent")
        assert reply.startswith("Robot: ") and "error" not in reply
        belief = page.eval_on_selector_all(".bar", "els => els.map(e => e.dataset.object)")
        assert sorted(belief) == sorted(world) and any(b.startswith("donut") for b in belief)


def _help_paragraphs(text: str) -> tuple[str, str]:
    """(how to talk, the commands) of a help text, with its line breaks and spacing undone."""
    flat = " ".join(text.split())
    match = re.search(r"(Tell the robot what you want.*?)\s*(Commands: .*?\.)(?= You| Goodbye|$)", flat)
    assert match, text
    return match.group(1), match.group(2)


@needs_chromium
def test_help_on_the_page_is_the_terminal_chats_help_and_the_question_stays_pending():
    terminal = subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", "chat", str(ROOT / "examples" / "three_cups.json")],
        input="help\nquit\n",
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert terminal.returncode == 0, terminal.stderr
    talking, terminal_commands = _help_paragraphs(terminal.stdout)
    with live_server() as url, browser_page() as page:
        page.goto(f"{url}/?scene=three_cups")
        page.wait_for_function("document.getElementById('view').dataset.session !== ''", timeout=SLOW)
        page.fill("#text", "give me the cup")
        page.click("#send")
        page.wait_for_function(f"{ROBOT_LINES} >= 2", timeout=SLOW)
        question = page.eval_on_selector_all("#log .robot", "els => els[els.length - 1].textContent")
        assert "?" in question
        page.fill("#text", "help")
        page.click("#send")
        page.wait_for_selector("#log .help")
        shown = page.inner_text("#log .help")
        assert page.evaluate(ERRORS) == 0  # not read as an answer
        page_talking, page_commands = _help_paragraphs(shown)
        assert page_talking == talking
        assert page_commands.startswith("Commands: help (this text), new or restart")
        assert "Ctrl-D" in terminal_commands and "Ctrl-D" not in page_commands  # each face its own keys
        count = page.evaluate(ROBOT_LINES)
        page.fill("#text", "the blue one")  # the question asked before the help is still the one answered
        page.click("#send")
        page.wait_for_function(f"{ROBOT_LINES} > {count}", timeout=SLOW)
        while not page.query_selector("#grasped"):
            count = page.evaluate(ROBOT_LINES)
            page.fill("#text", "the blue one")
            page.click("#send")
            page.wait_for_function(f"{ROBOT_LINES} > {count}", timeout=SLOW)
        assert page.get_attribute("#grasped", "data-object") == "cup-blue"
        assert page.evaluate(ERRORS) == 0
        page.fill("#text", "new")
        page.click("#send")
        assert page.query_selector(".bar.grasped") is None
        assert "Starting over" in page.inner_text("#log")


@needs_chromium
def test_a_box_at_the_top_edge_keeps_its_label_in_the_picture():
    """A whole-image box (a photo filled by one object) has its id inside its top, not above the canvas."""
    with live_server() as url, browser_page() as page:
        page.route("**/api/**", lambda route: None)  # only the page's own drawing
        page.goto(f"{url}/?scene=three_cups", wait_until="domcontentloaded")
        pixels = page.evaluate(
            """() => {
                shown = newView({image: null, objects: [{id: "table-1", label: "table", box: [0, 0, 640, 480],
                                 color: "white"}], belief: {}}, "x"); draw();
                const c = document.getElementById('canvas').getContext('2d');
                const at = (x, y) => Array.from(c.getImageData(x, y, 1, 1).data);
                return [at(2, 3), at(2, 40)];
            }"""
        )
    label, below = pixels
    assert max(label[:3]) < 90, label  # the label's dark backing, inside the picture
    assert min(below[:3]) > 150, below  # and under it the white table, not a label


@needs_chromium
def test_the_header_stays_one_row_with_a_photo_named_on_the_status_line(tmp_path):
    photo = tmp_path / "a-photo-of-the-fruit-bowl-on-our-kitchen-table-taken-this-morning.jpg"
    photo.write_bytes(FRUITS.read_bytes())
    rows = "Array.from(document.querySelector('header').children).map(e => e.offsetTop)"
    with live_server() as url, browser_page() as page:
        page.goto(f"{url}/?scene=three_cups")
        page.wait_for_function("document.getElementById('view').dataset.session !== ''", timeout=SLOW)
        height = page.eval_on_selector("header", "h => h.offsetHeight")
        page.set_input_files("#photo", str(photo))
        page.wait_for_function(
            "document.getElementById('status').textContent.startsWith('photo, ')", timeout=SLOW
        )
        assert page.eval_on_selector("#scene-picker", "s => s.selectedOptions[0].textContent") == (
            f"your photo: {photo.name}"
        )
        tops = page.evaluate(rows)
        assert max(tops) - min(tops) < 12, tops  # every control and the status on one row
        assert page.eval_on_selector("header", "h => h.offsetHeight") == height
        page.screenshot(path=str(tmp_path / "photo.png"))
