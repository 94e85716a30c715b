"""`seeask sim render` and `seeask sim run`: a simulated table rendered, and See, Ask, Grasp on it."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from seeask.app.commands.bench_options import Noise
from seeask.app.commands.chat import EndChat, Restart, read_line
from seeask.app.commands.console import console, err_console
from seeask.errors import SeeAskError

sim_app = typer.Typer(no_args_is_help=True, help="The simulated tabletop world.")

SeedOpt = Annotated[int, typer.Option(min=0, max=2**32 - 1, help="World seed.")]


def check_out_folder(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise SeeAskError(f"--out {out}: is a file, not a folder to write into")


@sim_app.command("render")
def sim_render(
    seed: SeedOpt = 0,
    out: Annotated[Path, typer.Option(help="Folder for the image, the masks and the scene JSON.")] = Path(
        "renders"
    ),
) -> None:
    """Render a seeded world headless on the CPU: RGB, instance masks, and the scene JSON beside them."""
    import time

    from seeask.sim.world.render import write_rendering
    from seeask.sim.world.tabletop import generate_world

    check_out_folder(out)
    start = time.perf_counter()
    paths = write_rendering(generate_world(seed), out)
    for path in paths:
        console.print(f"wrote {path}")
    console.print(f"rendered in {time.perf_counter() - start:.2f} s")


@sim_app.command("run")
def sim_run(
    seed: SeedOpt = 0,
    user: Annotated[
        str, typer.Option(help="'terminal' (you answer) or 'scripted' (a simulated user).")
    ] = "terminal",
    instruction: Annotated[
        str | None,
        typer.Option(
            help="The first words (default: the user's). A scripted user keeps its own target and answers "
            "for it, so words about another object end in a wrong choice."
        ),
    ] = None,
    noise: Noise = "paper",
    frames: Annotated[
        int,
        typer.Option(min=1, help="At most this many animation frames of the arm (10 a simulated second)."),
    ] = 60,
    out: Annotated[
        Path, typer.Option(help="Folder for the camera image, frames, GIF and result.json.")
    ] = Path("sim-run"),
) -> None:
    """See, Ask, Grasp on a simulated table: render, perceive, talk, execute the grasp with a Panda."""
    from seeask.app.bench.dialogues import check_noise
    from seeask.sim.see_ask_grasp import run

    def say(who: str, text: str) -> None:  # as `seeask chat` shows its turns; a scripted person is "User"
        speaker = "[bold cyan]Robot:[/]" if who == "robot" else "[bold]User:[/]"
        console.print(f"{speaker} {escape(text)}", highlight=False)

    check_out_folder(out)
    try:
        result = run(seed, out, user, instruction, check_noise(noise), frames, say, read_line)
    except (EndChat, Restart):
        err_console.print("the dialogue ended before a grasp: nothing was executed", highlight=False)
        raise typer.Exit(1) from None
    grasp = result["grasp"]
    verdict = "held" if grasp["success"] else f"failed ({grasp['reason']})"
    console.print(
        f"grasp {verdict}: lifted {grasp['lifted_m'] * 100:.1f} cm; {grasp['detail']}", highlight=False
    )
    if result["target"] is not None:
        chosen = "the object it chose" if result["choice_success"] else f"not {result['grasped']}"
        console.print(
            f"the scripted user meant {escape(result['target'])}: {escape(chosen)}", highlight=False
        )
    console.print(f"wrote {out / 'result.json'}, {len(result['frames'])} frames, {result['animation']}")
