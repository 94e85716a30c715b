"""The `seeask` command line: ground, chat, bench.

Every SeeAsk error (a bad scene, an instruction naming nothing, a missing model) is printed as one line
starting with "error:" on stderr with exit status 2; no traceback.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from seeask.errors import SeeAskError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="SeeAsk: ground an ambiguous instruction, ask what is worth asking, grasp.",
)
bench_app = typer.Typer(
    no_args_is_help=True, help="Benchmarks; each prints a table and can write it to docs."
)
app.add_typer(bench_app, name="bench")

console = Console()
err_console = Console(stderr=True)

ViewpointOpt = Annotated[str, typer.Option(help="Whose left and right: 'robot' (camera) or 'user'.")]


def _load_scene(path: Path):
    from seeask.scene import Scene

    return Scene.load(path)


@app.command()
def ground(
    scene: Annotated[Path, typer.Argument(help="Scene JSON file.")],
    text: Annotated[str, typer.Argument(help="The instruction, e.g. 'the cup left of the bowl'.")],
    as_json: Annotated[bool, typer.Option("--json", help="Print {object_id: probability} as JSON.")] = False,
    viewpoint: ViewpointOpt = "robot",
) -> None:
    """Print P(object | instruction) for every object of SCENE."""
    from seeask.grounding import ground as ground_text

    loaded = _load_scene(scene)
    probs = ground_text(loaded, text, viewpoint=_viewpoint(viewpoint))
    if as_json:
        print(json.dumps(probs, indent=2))
        return
    from seeask.app.show import belief_table

    console.print(belief_table(loaded, probs, title=f"P(object | {text!r})"))


@app.command()
def chat(
    scene: Annotated[Path, typer.Argument(help="Scene JSON file.")],
    viewpoint: ViewpointOpt = "robot",
    max_questions: Annotated[int, typer.Option(help="Most questions before grasping.")] = 5,
    pointing: Annotated[bool, typer.Option(help="Allow pointing at an object.")] = True,
    show_belief: Annotated[bool, typer.Option(help="Print the belief after every turn.")] = False,
) -> None:
    """A dialogue on the terminal: type the instruction, then answer the robot until it grasps."""
    from seeask.agent import Agent
    from seeask.app.show import belief_table, scene_summary
    from seeask.config import AgentConfig

    loaded = _load_scene(scene)
    config = AgentConfig(viewpoint=_viewpoint(viewpoint), max_questions=max_questions, pointing=pointing)
    agent = Agent(loaded, config)
    console.print(scene_summary(loaded))
    action = None
    while action is None:
        text = _read("You (instruction): ")
        try:
            action = agent.instruct(text)
        except SeeAskError as exc:
            err_console.print(f"[yellow]{exc}[/]")
    while True:
        if show_belief:
            console.print(belief_table(loaded, agent.belief))
        if action.kind == "grasp":
            console.print(f"[bold green]Robot:[/] {action.text}  [dim](grasped {action.target})[/]")
            return
        pointed = f"  [dim](pointing at {action.target})[/]" if action.kind == "point" else ""
        console.print(f"[bold cyan]Robot:[/] {action.text}{pointed}")
        while True:
            reply = _read("You: ")
            try:
                action = agent.answer(reply)
                break
            except SeeAskError as exc:
                err_console.print(f"[yellow]{exc}[/]")


def _read(prompt: str) -> str:
    try:
        return input(prompt)
    except EOFError:
        raise SeeAskError("input ended before the robot grasped anything") from None


def _viewpoint(value: str) -> str:
    if value not in ("robot", "user"):
        raise SeeAskError(f"--viewpoint must be 'robot' or 'user', got {value!r}")
    return value


@bench_app.command("planner")
def bench_planner(
    sizes: Annotated[str, typer.Option(help="Comma-separated object counts.")] = "5,10,20,30,50",
    decisions: Annotated[int, typer.Option(help="Timed decisions per size (median reported).")] = 20,
    exact_sizes: Annotated[
        str, typer.Option(help="Sizes at which beam search is compared to exact.")
    ] = "4,5,6",
    seed: int = 0,
    out: Annotated[Path | None, typer.Option(help="Write the Markdown report here.")] = None,
) -> None:
    """Median decision time of the depth-3 planner, and beam search against exact search."""
    from seeask.app.bench_planner import run_planner_benchmark

    report = run_planner_benchmark(_int_list(sizes), decisions, _int_list(exact_sizes), seed, console)
    if out is not None:
        out.write_text(report, encoding="utf-8")
        console.print(f"wrote {out}")


def _int_list(text: str) -> list[int]:
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise SeeAskError(f"expected comma-separated integers, got {text!r}") from None
    if not values or min(values) < 1:
        raise SeeAskError(f"expected positive integers, got {text!r}")
    return values


def main() -> None:
    """Entry point: run the app, turning SeeAsk errors into one line and exit status 2."""
    os.environ.setdefault("TOKENIZERS_PARALLELISM", "false")
    try:
        app(standalone_mode=False)
    except SeeAskError as exc:
        err_console.print(f"error: {exc}", highlight=False, soft_wrap=True)
        sys.exit(2)
    except (typer.Abort, KeyboardInterrupt):
        err_console.print("error: interrupted")
        sys.exit(130)
    except Exception as exc:  # click usage errors arrive here in non-standalone mode
        import click

        if isinstance(exc, click.ClickException):
            exc.show()
            sys.exit(exc.exit_code)
        raise


if __name__ == "__main__":
    main()
