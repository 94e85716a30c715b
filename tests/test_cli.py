"""The command line as a user meets it: real processes for the dialogue, in-process runs for the rest."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time

import pytest
from tests_helpers import EXAMPLES

from seeask.app.cli import main

THREE_CUPS = str(next(p for p in EXAMPLES if p.stem == "three_cups"))


def run_main(monkeypatch, capsys, *args):
    monkeypatch.setattr(sys, "argv", ["seeask", *args])
    code = 0
    try:
        main()
    except SystemExit as exc:
        code = exc.code or 0
    out = capsys.readouterr()
    return code, out.out, out.err


def test_ground_json(monkeypatch, capsys):
    code, out, _ = run_main(monkeypatch, capsys, "ground", THREE_CUPS, "the cup left of the bowl", "--json")
    assert code == 0
    probs = json.loads(out)
    assert max(probs, key=probs.get) == "cup-red"
    assert abs(sum(probs.values()) - 1) < 1e-9


def test_ground_table(monkeypatch, capsys):
    code, out, _ = run_main(monkeypatch, capsys, "ground", THREE_CUPS, "the green cup")
    assert code == 0 and "cup-green" in out


def write(tmp_path, text):
    path = tmp_path / "scene.json"
    path.write_text(text)
    return str(path)


GOOD_OBJECT = {"id": "a", "label": "cup", "box": [1, 2, 30, 40]}


@pytest.mark.parametrize(
    ("content", "args", "message"),
    [
        ('{"objects": [', ["ground", None, "the cup"], "not valid JSON at line 1"),
        (
            json.dumps({"objects": [{"id": "a", "box": [1, 2, 3, 4]}]}),
            ["ground", None, "the cup"],
            "objects[0]: needs 'label' or 'labels'",
        ),
        (
            json.dumps({"objects": [{"id": "a", "label": "cup", "box": [30, 2, 10, 40]}]}),
            ["ground", None, "the cup"],
            "objects[0].box: x1 (10) must be greater than x0 (30)",
        ),
        (json.dumps({"objects": []}), ["chat", None], "objects: a scene needs at least one object"),
        (json.dumps({"objects": [GOOD_OBJECT]}), ["ground", None, ""], "the instruction is empty"),
        (
            json.dumps({"objects": [GOOD_OBJECT]}),
            ["ground", None, "zxqv blorp"],
            "nothing in the scene looks like",
        ),
        (json.dumps({"objects": [GOOD_OBJECT]}), ["ground", None, "hello"], "does not describe an object"),
        (
            json.dumps({"objects": [GOOD_OBJECT]}),
            ["ground", None, "the cup", "--viewpoint", "left"],
            "--viewpoint must be",
        ),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, monkeypatch, capsys, content, args, message):
    path = write(tmp_path, content)
    code, out, err = run_main(monkeypatch, capsys, *[path if a is None else a for a in args])
    assert code == 2
    assert err.startswith("error: ") and message in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err + out


def test_missing_scene_file(monkeypatch, capsys, tmp_path):
    code, _, err = run_main(monkeypatch, capsys, "ground", str(tmp_path / "nope.json"), "the cup")
    assert code == 2 and "no such scene file" in err


def chat_process(typed: str) -> subprocess.CompletedProcess:
    """`seeask chat` on the three-cups example as a real process reading ``typed`` from stdin."""
    return subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", "chat", THREE_CUPS],
        input=typed,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_chat_as_a_new_user_types_it():
    """A real process on the terminal's stdin: instruction, then free-form answers until the grasp."""
    typed = "give me the cup\n" + "the blue one in the middle\n" * 6
    proc = chat_process(typed)
    assert proc.returncode == 0, proc.stderr
    assert "Robot:" in proc.stdout and "grasped cup-blue" in proc.stdout
    assert "Traceback" not in proc.stderr


def test_chat_recovers_from_bad_lines_and_ends_politely_when_input_ends():
    typed = "\nhello\ngive me the cup\nasdf qwerty\n"
    proc = chat_process(typed)
    assert proc.returncode == 0
    assert "the instruction is empty" in proc.stderr and "does not describe an object" in proc.stderr
    assert "could not use 'asdf qwerty'" in proc.stderr
    assert proc.stdout.strip().endswith("Goodbye.")
    assert "Traceback" not in proc.stderr


def test_chat_commands_help_new_and_quit():
    typed = "help\ngive me the cup\nnew\ngive me the cup left of the bowl\nquit\n"
    proc = chat_process(typed)
    assert proc.returncode == 0, proc.stderr
    assert "Commands:" in proc.stdout
    _, second = proc.stdout.split("Starting over on the same scene.")
    assert "Robot:" in second and proc.stdout.strip().endswith("Goodbye.")


def test_chat_on_a_pseudo_terminal_as_a_person_types_it():
    pexpect = pytest.importorskip("pexpect")
    child = pexpect.spawn(
        sys.executable,
        ["-m", "seeask.app.cli", "chat", THREE_CUPS, "--max-questions", "0"],
        encoding="utf-8",
        timeout=120,
    )
    child.expect_exact("You (instruction): ")
    child.sendline("help")
    child.expect_exact("Commands:")
    child.expect_exact("You (instruction): ")
    child.sendline("give me the green cup")
    child.expect_exact("grasped cup-green")
    child.expect_exact("You (instruction): ")
    child.sendeof()  # Ctrl-D
    child.expect_exact("Goodbye.")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0
    assert "Traceback" not in child.before


def run_process(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", *args],
        capture_output=True,
        text=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )


@pytest.mark.parametrize(
    ("args", "names"),
    [
        ((), "Usage:"),
        (("ground",), "give a scene file and the instruction"),
        (("ground", THREE_CUPS), "give a scene file and the instruction"),
        (("chat", THREE_CUPS, "--show-beliefs"), "No such option: --show-beliefs"),
        (("demo", "--port", "abc"), "Invalid value for '--port'"),
        (("demo", "--port", "99999"), "Invalid value for '--port'"),
        (("chat", THREE_CUPS, "--max-questions", "-1"), "Invalid value for '--max-questions'"),
        (("bench", "nonsense"), "No such command 'nonsense'"),
        (("sim", "run", "--seed", "-1"), "Invalid value for '--seed'"),
        (("sim", "render", "--seed", "-1"), "Invalid value for '--seed'"),
        (("sim", "run", "--frames", "-5"), "Invalid value for '--frames'"),
        (("bench", "grasp-time", "--repeats", "0"), "Invalid value for '--repeats'"),
    ],
)
def test_usage_mistakes_get_a_usage_line_not_a_traceback(args, names):
    done = run_process(*args)
    output = done.stdout + done.stderr
    assert done.returncode == 2, output
    assert "Traceback" not in output, output
    assert names in output, output
    assert "Usage:" in output, output


@pytest.mark.parametrize("command", ["run", "render"])
def test_a_sim_out_that_is_a_file_is_one_error_line(tmp_path, command):
    taken = tmp_path / "result"
    taken.write_text("keep me")
    done = run_process("sim", command, "--out", str(taken))  # refused before any world is built
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "is a file, not a folder" in done.stderr and taken.read_text() == "keep me"


def test_a_demo_on_a_port_in_use_is_one_error_line():
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        done = run_process("demo", "--port", str(taken.getsockname()[1]))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines() == [done.stderr.strip()]
    assert done.stderr.startswith("error: cannot listen on 127.0.0.1:")


def test_an_unquoted_instruction_is_joined(monkeypatch, capsys):
    code, out, _ = run_main(
        monkeypatch, capsys, "ground", THREE_CUPS, "the", "cup", "left", "of", "the", "bowl"
    )
    assert code == 0
    rows = [line for line in out.splitlines() if "│" in line]
    assert rows[0].split()[0] == "cup-red"  # the most likely object heads the table


def test_help_shows_no_type_placeholders_for_flags():
    done = run_process("chat", "--help")
    assert done.returncode == 0
    assert "<bool>" not in done.stdout and "--show-belief" in done.stdout


def test_error_messages_keep_their_brackets(tmp_path):
    bad = {"objects": [{"id": "a", "label": "cup", "box": [1, 2, 3]}]}
    done = run_process("ground", write(tmp_path, json.dumps(bad)), "the cup")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "[x0, y0, x1, y1]" in done.stderr, done.stderr


def test_ctrl_c_in_a_benchmark_is_one_line_and_exit_130(tmp_path):
    """Ctrl-C typed on a terminal while the worker pool runs: one line, status 130, no worker tracebacks
    and no "leaked semaphore" warnings from a pool that was not shut down."""
    pexpect = pytest.importorskip("pexpect")
    child = pexpect.spawn(
        sys.executable,
        [
            "-m",
            "seeask.app.cli",
            "bench",
            "--range",
            "calibration",
            "--episodes",
            "200",
            "--methods",
            "SeeAsk",
            "--out",
            str(tmp_path),
        ],
        encoding="utf-8",
        codec_errors="replace",
        timeout=240,
        dimensions=(40, 200),
        # as typed on a terminal: a runner started in the background of a script (`.ci/run &`) hands its
        # children SIGINT ignored, and a Python started so never raises KeyboardInterrupt
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    child.expect_exact("episode runs, roughly")  # the estimate comes before the long run
    child.expect_exact("episodes/s")  # the progress bar: the pool is starting
    time.sleep(3)
    child.sendintr()
    child.expect(pexpect.EOF)
    child.close()
    output = child.before
    assert child.exitstatus == 130, output[-2000:]
    assert "interrupted" in output
    assert "leaked" not in output and "Traceback" not in output and "Aborted" not in output
    assert not (tmp_path / "summary.json").exists()


def test_bench_robustness_says_how_long_before_it_starts(monkeypatch, capsys, tmp_path):
    import seeask.app.bench.dialogues as bench_sim

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(bench_sim, "run_benchmark", interrupted)
    args = ("bench", "robustness", "--episodes", "4", "--rates", "0,0.1,0.2", "--out", str(tmp_path))
    code, out, err = run_main(monkeypatch, capsys, *args)
    assert "3 error rates x 4 episodes x 3 methods: 36 episode runs, roughly" in out
    assert code == 130 and err.strip() == "interrupted: no results written"
    assert not (tmp_path / "robustness.md").exists()


def test_bench_planner_defaults_are_the_docs_table(monkeypatch, capsys, tmp_path):
    import re
    from pathlib import Path

    import seeask.app.bench.planner as bench_planner

    header = (Path(__file__).parent.parent / "docs" / "planner-table.md").read_text().splitlines()[0]
    documented = re.search(r"--sizes (\S+) --decisions (\d+) --exact-sizes (\S+)", header).groups()
    seen = {}

    def fake(sizes, decisions, exact_sizes, seed, console):
        seen.update(sizes=sizes, decisions=decisions, exact_sizes=exact_sizes)
        return "report\n"

    monkeypatch.setattr(bench_planner, "run_planner_benchmark", fake)
    monkeypatch.chdir(tmp_path)
    code, _, _ = run_main(monkeypatch, capsys, "bench", "planner")
    assert code == 0
    assert ",".join(map(str, seen["sizes"])) == documented[0] and str(seen["decisions"]) == documented[1]
    assert ",".join(map(str, seen["exact_sizes"])) == documented[2]
    assert (tmp_path / "bench-out" / "planner.md").read_text() == "report\n"  # not over a tracked doc


def test_show_belief_is_a_compact_bar_chart_of_the_likeliest():
    typed = "give me the cup\nthe blue one\nquit\n"
    proc = subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", "chat", THREE_CUPS, "--show-belief"],
        input=typed,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    lines = [line.split(": ", 1)[-1] for line in proc.stdout.splitlines()]  # without the input prompts
    charts = [line for line in lines if "█" in line or "░" in line]
    first, after = charts[:3], charts[3:]
    assert sorted(line.split()[0] for line in first) == ["cup-blue", "cup-green", "cup-red"]
    assert all(line.rstrip().endswith("33%") for line in first)  # three cups, a third each
    assert after[0].split()[0] == "cup-blue" and after[0].rstrip().endswith("%")
    assert int(after[0].rstrip()[-3:-1]) > 80  # "the blue one" moved the belief onto the blue cup
    assert "3 more" in proc.stdout and "{" not in proc.stdout  # a summary line, never a dict


def test_the_chart_of_a_big_scene_stays_a_few_lines():
    from rich.console import Console

    from seeask.app.show import CHART_TOP, belief_chart
    from seeask.sim.world.random_scenes import random_scene

    scene = random_scene(30, 1)
    probs = dict.fromkeys(scene.ids, 0.5 / 29)
    probs[scene.ids[7]] = 0.5
    console = Console(width=100, record=True)
    console.print(belief_chart(scene, probs))
    lines = console.export_text().strip().splitlines()
    assert len(lines) == CHART_TOP + 1
    assert lines[0].split()[0] == scene.ids[7] and lines[0].endswith("50%")
    assert lines[-1].split()[:2] == ["25", "more"]


ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")


def robot_says(child) -> str:
    """The robot's next line on the terminal, without Rich's colour codes."""
    child.expect(r"Robot:(?:\x1b\[[0-9;]*m)* (.+?)\r\n")
    return ANSI.sub("", child.match.group(1)).strip()


def test_chat_on_a_pty_repeats_on_which_one_and_admits_a_forced_guess():
    """As a person types it: "which one?" gets the question again (the belief stays at a third per cup,
    nothing else is pointed at); with the one question spent on an unhelpful answer, the grasp says it
    is a guess, with its odds, never "Grasping ..."."""
    pexpect = pytest.importorskip("pexpect")
    child = pexpect.spawn(
        sys.executable,
        ["-m", "seeask.app.cli", "chat", THREE_CUPS, "--max-questions", "1", "--show-belief"],
        encoding="utf-8",
        timeout=180,
        dimensions=(40, 160),
    )
    child.expect_exact("You (instruction): ")
    child.sendline("give me the cup")
    question = robot_says(child)
    child.expect_exact("You: ")
    child.sendline("which one?")
    again = robot_says(child)
    chart = child.before
    child.expect_exact("You: ")
    child.sendline("I have no idea")
    grasp = robot_says(child)
    child.expect_exact("You (instruction): ")
    child.sendline("quit")
    child.expect_exact("Goodbye.")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0
    assert question.endswith("?") and again.endswith("?") and "pointing" not in question + again
    assert question.split(":")[0].rstrip("?") in again  # the same question, said more explicitly
    assert chart.count("33%") == 3  # "which one?" moved nothing
    assert "I've used up my questions and I'm not sure; I'll try the" in grasp and "(33%)" in grasp
    assert "Grasping" not in grasp and "Traceback" not in child.before


def test_an_unknown_scene_key_is_one_warning_line(tmp_path):
    obj = {"id": "a", "label": "cup", "box": [1, 2, 30, 40], "colr": "red"}
    done = run_process("ground", write(tmp_path, json.dumps({"objects": [obj]})), "the cup", "--json")
    assert done.returncode == 0 and json.loads(done.stdout) == {"a": 1.0}
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith("warning: ") and "objects[0].colr (did you mean 'color'?)" in lines[0]


def test_python_dash_m_seeask_and_version():
    done = subprocess.run(
        [sys.executable, "-m", "seeask", "--version"], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0 and done.stdout.startswith("seeask "), done.stderr
    assert done.stdout.split()[1][0].isdigit()


def test_ids_and_words_with_brackets_are_printed_as_typed(tmp_path):
    """Rich reads [red] as markup; an object called cup[red] must still be shown as cup[red]."""
    scene = {
        "objects": [
            {"id": "cup[red]", "label": "cup", "color": "red", "box": [10, 10, 50, 50]},
            {"id": "cup[bold]", "label": "cup", "color": "blue", "box": [100, 10, 150, 50]},
        ]
    }
    path = write(tmp_path, json.dumps(scene))
    done = run_process("ground", path, "the [bold] cup")
    assert done.returncode == 0, done.stderr
    assert "cup[red]" in done.stdout and "cup[bold]" in done.stdout and "'the [bold] cup'" in done.stdout
    chat = subprocess.run(
        [sys.executable, "-m", "seeask.app.cli", "chat", path],
        input="the cup\nthe red one\n",
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert "(grasped cup[red])" in chat.stdout, chat.stdout


def test_bench_gestures_plots_success_and_questions_against_the_gesture_error(monkeypatch, capsys, tmp_path):
    args = ("bench", "gestures", "--episodes", "2", "--errors", "0,15", "--methods", "SeeAsk")
    code, out, err = run_main(monkeypatch, capsys, *args, "--workers", "1", "--out", str(tmp_path))
    assert code == 0, err
    assert "2 gesture errors x 2 episodes x 1 methods" in out
    report = json.loads((tmp_path / "gestures.json").read_text())
    assert report["setting"] == "gesture_error" and set(report["rows"]["SeeAsk"]) == {"0.0", "15.0"}
    assert (tmp_path / "gestures.png").stat().st_size > 10_000
    assert "gesture 15 deg: success % / questions" in (tmp_path / "gestures.md").read_text()


@pytest.mark.parametrize(
    "args",
    [
        ("bench", "--gesture-error", "-2"),
        ("bench", "gestures", "--errors", "0,95"),
        ("bench", "gestures", "--errors", "a"),
    ],
)
def test_a_bad_gesture_error_is_one_error_line(monkeypatch, capsys, tmp_path, args):
    code, _, err = run_main(monkeypatch, capsys, *args, "--out", str(tmp_path))
    assert code == 2 and err.startswith("error: ") and len(err.strip().splitlines()) == 1, err
    assert "--gesture-error" in err or "--errors" in err
    assert not any(tmp_path.iterdir())


def test_chat_refuses_a_wrong_grasp_rate_that_is_not_a_share(monkeypatch, capsys):
    code, _, err = run_main(monkeypatch, capsys, "chat", THREE_CUPS, "--risk", "1.5")
    assert code == 2 and "error: --risk must lie between 0 and 1 (a share of dialogues), got 1.5" in err
    code, _, err = run_main(monkeypatch, capsys, "chat", THREE_CUPS, "--risk", "0.001")
    refused = "error: a wrong-grasp rate of 0.001 (max_wrong_grasp, --risk) is stricter than the"
    assert code == 2 and refused in err and "calibration dialogues" in err
