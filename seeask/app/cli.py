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

# Plain click help (no Rich panels): Rich's help shows a <bool> type beside every flag and eats [brackets].
app = typer.Typer(
    add_completion=False,
    rich_markup_mode=None,
    no_args_is_help=True,
    help="SeeAsk: ground an ambiguous instruction, ask what is worth asking, grasp.",
)
bench_app = typer.Typer(
    no_args_is_help=True, help="Benchmarks; each prints a table and can write it to docs."
)
app.add_typer(bench_app, name="bench")
sim_app = typer.Typer(no_args_is_help=True, help="The simulated tabletop world.")
app.add_typer(sim_app, name="sim")

console = Console(width=max(Console().width, 130))  # benchmark tables stay readable in logs and CI
err_console = Console(stderr=True)

ViewpointOpt = Annotated[str, typer.Option(help="Whose left and right: 'robot' (camera) or 'user'.")]


def _load_scene(path: Path):
    from seeask.scene import Scene

    return Scene.load(path)


DetectorOpt = Annotated[
    str | None, typer.Option(help="Detector id or folder (default $SEEASK_DETECTOR or OWLv2).")
]
ClipOpt = Annotated[str | None, typer.Option(help="CLIP id or folder (default $SEEASK_CLIP or ViT-B/32).")]
DeviceOpt = Annotated[str, typer.Option(help="cpu, cuda or auto.")]
ThresholdOpt = Annotated[
    float | None, typer.Option(help="Detection score threshold (default 0.1 for OWLv2, 0.08 packaged).")
]


def _perceive(
    image: Path, instruction: str | None, detector, clip, device, threshold, depth=None, intrinsics=None
):
    from seeask.perception.pipeline import Perceiver

    perceiver = Perceiver(detector, clip, device=device, threshold=threshold)
    err_console.print(perceiver.tier.summary, style="dim", soft_wrap=True, markup=False)
    return perceiver.perceive(image, instruction, depth=depth, intrinsics=intrinsics)


@app.command()
def ground(
    words: Annotated[
        list[str] | None,
        typer.Argument(
            metavar="SCENE TEXT",
            show_default=False,
            help="The scene JSON file, then the instruction (quotes optional); only the text with --image.",
        ),
    ] = None,
    image: Annotated[
        Path | None, typer.Option(help="Perceive this photo instead of reading a scene.")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print {object_id: probability} as JSON.")] = False,
    viewpoint: ViewpointOpt = "robot",
    detector: DetectorOpt = None,
    clip: ClipOpt = None,
    device: DeviceOpt = "auto",
    threshold: ThresholdOpt = None,
) -> None:
    """Print P(object | instruction): `ground SCENE "text"` or `ground --image photo.jpg "text"`."""
    from seeask.grounding import ground as ground_text

    if image is not None:
        text = " ".join(words or [])
        perception = _perceive(image, text, detector, clip, device, threshold)
        loaded, scorer = perception.scene, perception.scorer
    else:
        if words is None or len(words) < 2:
            raise typer.BadParameter(
                "give a scene file and the instruction, e.g. seeask ground scene.json 'the red cup'",
                param_hint="'SCENE TEXT'",
            )
        text = " ".join(words[1:])
        loaded, scorer = _load_scene(Path(words[0])), None
    probs = ground_text(loaded, text, scorer=scorer, viewpoint=_viewpoint(viewpoint))
    if as_json:
        print(json.dumps(probs, indent=2))
        return
    from seeask.app.show import belief_table

    console.print(belief_table(loaded, probs, title=f"P(object | {text!r})"))


@app.command()
def perceive(
    image: Annotated[Path, typer.Argument(help="The photo.")],
    output: Annotated[Path | None, typer.Option("-o", "--output", help="Write the scene JSON here.")] = None,
    instruction: Annotated[
        str | None, typer.Option(help="Add this instruction's nouns to the queries.")
    ] = None,
    depth: Annotated[
        Path | None, typer.Option(help="Depth image (metres or millimetres) for 3D positions.")
    ] = None,
    intrinsics: Annotated[str | None, typer.Option(help="fx,fy,cx,cy of the depth camera.")] = None,
    detector: DetectorOpt = None,
    clip: ClipOpt = None,
    device: DeviceOpt = "auto",
    threshold: ThresholdOpt = None,
) -> None:
    """Detect the objects of a photo (OWLv2 + CLIP, else the packaged detector) and save the scene."""
    k = None
    if intrinsics is not None:
        try:
            k = [float(v) for v in intrinsics.split(",")]
        except ValueError:
            raise SeeAskError(f"--intrinsics must be fx,fy,cx,cy, got {intrinsics!r}") from None
    perception = _perceive(image, instruction, detector, clip, device, threshold, depth, k)
    from seeask.app.show import scene_summary

    console.print(scene_summary(perception.scene))
    if output is not None:
        perception.scene.save(output)
        console.print(f"wrote {output}")
    else:
        print(json.dumps(perception.scene.to_dict(), indent=2))


@app.command()
def chat(
    scene: Annotated[Path | None, typer.Argument(help="Scene JSON file (or use --image).")] = None,
    image: Annotated[
        Path | None, typer.Option(help="Perceive this photo instead of reading a scene.")
    ] = None,
    viewpoint: ViewpointOpt = "robot",
    max_questions: Annotated[int, typer.Option(min=0, help="Most questions before grasping.")] = 5,
    pointing: Annotated[bool, typer.Option(help="Allow pointing at an object.")] = True,
    show_belief: Annotated[bool, typer.Option(help="Print the belief after every turn.")] = False,
    detector: DetectorOpt = None,
    clip: ClipOpt = None,
    device: DeviceOpt = "auto",
    threshold: ThresholdOpt = None,
) -> None:
    """A dialogue on the terminal: type the instruction, then answer the robot until it grasps."""
    from seeask.config import AgentConfig

    if (scene is None) == (image is None):
        raise SeeAskError("give a scene file or --image photo.jpg (one of them)")
    config = AgentConfig(viewpoint=_viewpoint(viewpoint), max_questions=max_questions, pointing=pointing)
    session = _ChatSession(config, show_belief, image, (detector, clip, device, threshold))
    if scene is not None:
        session.start(_load_scene(scene))
    console.print("[dim]Type help for what you can say; quit or Ctrl-D to leave.[/]")
    try:
        while True:
            try:
                session.dialogue()
            except _Restart:
                console.print("[dim]Starting over on the same scene.[/]")
    except _EndChat:
        console.print("Goodbye.")


CHAT_HELP = """\
Tell the robot what you want, as you would a person: "give me the cup", "the red mug on the left".
Then answer its questions in your own words: "yes", "no, the blue one", "the one behind the bowl",
"I'm not sure". "what?" makes it repeat the question.
Commands: help (this text), new or restart (a new instruction on the same scene), quit or exit (leave;
Ctrl-D and Ctrl-C too)."""


class _EndChat(Exception):
    """The user left (quit, exit, Ctrl-D, Ctrl-C)."""


class _Restart(Exception):
    """The user asked for a new instruction on the same scene."""


class _ChatSession:
    """One terminal conversation: instructions and answers until the user leaves; the scene stays."""

    def __init__(self, config, show_belief: bool, image: Path | None, perception_options: tuple):
        self.config = config
        self.show_belief = show_belief
        self.image = image
        self.perception_options = perception_options
        self.scene = self.agent = None

    def start(self, scene, scorer=None) -> None:
        from seeask.agent import Agent
        from seeask.app.show import scene_summary

        self.scene = scene
        self.agent = Agent(scene, self.config, scorer=scorer)
        console.print(scene_summary(scene))

    def dialogue(self) -> None:
        """One instruction, the questions and answers, and the grasp."""
        from seeask.app.show import belief_table

        action = None
        while action is None:
            text = _read("You (instruction): ")
            try:
                if self.agent is None:  # perceive with the instruction's nouns among the queries
                    perception = _perceive(self.image, text, *self.perception_options)
                    self.start(perception.scene, perception.scorer)
                with console.status("Thinking (the first time loads the language models)..."):
                    action = self.agent.instruct(text)
            except SeeAskError as exc:
                if self.agent is None:
                    raise
                err_console.print(str(exc), style="yellow", soft_wrap=True, markup=False)
        while True:
            if self.show_belief:
                console.print(belief_table(self.scene, self.agent.belief))
            if action.kind == "grasp":
                console.print(f"[bold green]Robot:[/] {action.text}  [dim](grasped {action.target})[/]")
                console.print("[dim]Say another instruction, or quit.[/]")
                return
            pointed = f"  [dim](pointing at {action.target})[/]" if action.kind == "point" else ""
            console.print(f"[bold cyan]Robot:[/] {action.text}{pointed}")
            while True:
                reply = _read("You: ")
                try:
                    with console.status("Thinking..."):
                        action = self.agent.answer(reply)
                    break
                except SeeAskError as exc:
                    err_console.print(str(exc), style="yellow", soft_wrap=True, markup=False)


@app.command()
def demo(
    host: Annotated[str, typer.Option(help="Address to listen on (loopback by default).")] = "127.0.0.1",
    port: Annotated[int, typer.Option(help="Port.")] = 8000,
) -> None:
    """Start the web demo and the HTTP API on http://127.0.0.1:8000 (Ctrl-C stops it)."""
    import uvicorn

    from seeask.app.server import create_app

    console.print(f"SeeAsk demo on http://{host}:{port}/  (API: http://{host}:{port}/openapi.json)")
    uvicorn.run(create_app(), host=host, port=port, log_level="warning")


@sim_app.command("render")
def sim_render(
    seed: Annotated[int, typer.Option(help="World seed.")] = 0,
    out: Annotated[Path, typer.Option(help="Folder for the image, the masks and the scene JSON.")] = Path(
        "renders"
    ),
) -> None:
    """Render a seeded world headless on the CPU: RGB, instance masks, and the scene JSON beside them."""
    import time

    from seeask.sim.render import write_rendering
    from seeask.sim.world import generate_world

    start = time.perf_counter()
    paths = write_rendering(generate_world(seed), out)
    for path in paths:
        console.print(f"wrote {path}")
    console.print(f"rendered in {time.perf_counter() - start:.2f} s")


def _read(prompt: str) -> str:
    """A line the user typed; the chat's own commands (help, new, quit) are handled here."""
    while True:
        try:
            text = input(prompt)
        except (EOFError, KeyboardInterrupt):
            console.print()
            raise _EndChat from None
        command = text.strip().lower().rstrip(".!")
        if command in ("quit", "exit", "bye", "goodbye"):
            raise _EndChat
        if command in ("new", "restart"):
            raise _Restart
        if command not in ("help", "?"):
            return text
        console.print(CHAT_HELP, markup=False, highlight=False)


def _viewpoint(value: str) -> str:
    if value not in ("robot", "user"):
        raise SeeAskError(f"--viewpoint must be 'robot' or 'user', got {value!r}")
    return value


@bench_app.callback(invoke_without_command=True)
def bench(
    ctx: typer.Context,
    protocol: Annotated[
        str,
        typer.Option(help="Episode protocol: 'paper' (severe ambiguity, 50 worlds a seed) or 'easy'."),
    ] = "paper",
    episodes: Annotated[
        int | None, typer.Option(help="Episodes per seed (default: the protocol's 200).")
    ] = None,
    seeds: Annotated[int, typer.Option(help="Independent seeds (disjoint worlds), from --seed on.")] = 1,
    kinds: Annotated[
        str | None, typer.Option(help="Comma-separated instruction kinds (default: self,relational).")
    ] = None,
    users: Annotated[
        str | None,
        typer.Option(
            help="Comma-separated user profiles (default: the 10 people-like ones); 'literal': old users."
        ),
    ] = None,
    noise: Annotated[str, typer.Option(help="Perception noise: none, low, paper or high.")] = "paper",
    user_error: Annotated[
        float | None, typer.Option(help="Every user's rate of wrong answers (default: per profile).")
    ] = None,
    methods: Annotated[str | None, typer.Option(help="Comma-separated method names (default: all).")] = None,
    workers: Annotated[int, typer.Option(help="Worker processes.")] = 2,
    seed: int = 0,
    out: Annotated[Path, typer.Option(help="Folder for CSV, JSON, Markdown and plots.")] = Path("bench-out"),
) -> None:
    """Run every method on identical simulated episodes; print the table, write CSV, JSON and plots."""
    if ctx.invoked_subcommand is not None:
        return
    if episodes is not None and episodes < 1:
        raise SeeAskError("--episodes must be at least 1")
    from seeask.app.bench_sim import run_paper

    run_paper(
        protocol, episodes, seeds, noise, user_error, methods, workers, seed, out, console, kinds, users
    )


@bench_app.command("robustness")
def bench_robustness(
    rates: Annotated[str, typer.Option(help="Comma-separated user error rates.")] = "0,0.05,0.1,0.2",
    protocol: Annotated[str, typer.Option(help="Episode protocol: 'paper' or 'easy'.")] = "paper",
    episodes: int = 200,
    noise: str = "paper",
    methods: Annotated[str | None, typer.Option(help="Comma-separated method names.")] = None,
    workers: int = 2,
    seed: int = 0,
    out: Path = Path("bench-out"),
) -> None:
    """Success and questions of the asking methods as users err more often."""
    from seeask.app.bench_sim import run_robustness

    try:
        values = [float(r) for r in rates.split(",") if r.strip()]
    except ValueError:
        raise SeeAskError(f"--rates must be comma-separated numbers, got {rates!r}") from None
    if not values or any(not 0 <= r < 0.5 for r in values):
        raise SeeAskError("--rates must lie in [0, 0.5)")
    run_robustness(protocol, values, episodes, noise, methods, workers, seed, out, console)


@bench_app.command("perception")
def bench_perception(
    worlds: Annotated[int, typer.Option(min=1, help="Rendered worlds to score.")] = 20,
    style: Annotated[str, typer.Option(help="World style: easy or severe.")] = "easy",
    time_it: Annotated[bool, typer.Option("--time", help="Also time one 640x480 frame.")] = False,
    seed: int = 0,
) -> None:
    """The packaged detector and pixel colours on rendered worlds: recall, precision, colour top-1."""
    from seeask.perception.evaluate import evaluate, markdown, perception_seconds
    from seeask.sim.world import WORLD_STYLES

    if style not in WORLD_STYLES:
        raise SeeAskError(f"--style must be one of {', '.join(WORLD_STYLES)}, got {style!r}")
    console.print(markdown(evaluate(range(seed, seed + worlds), style=style)), markup=False)
    if time_it:
        console.print(f"perception (detection + colours), 640x480: {perception_seconds():.3f} s a frame")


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
        out.parent.mkdir(parents=True, exist_ok=True)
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
    """Entry point: click's own usage errors (a usage line, one error line, exit 2); SeeAsk errors as one
    ``error:`` line with exit status 2; never a traceback for a mistake a user can make."""
    os.environ.setdefault("TOKENIZERS_PARALLELISM", "false")
    try:
        app()
    except SeeAskError as exc:
        err_console.print(f"error: {exc}", highlight=False, soft_wrap=True, markup=False)
        sys.exit(2)


if __name__ == "__main__":
    main()
