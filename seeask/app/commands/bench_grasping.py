"""`seeask bench grasping`, `unseen-grasping` and `grasp-time`: the simulated Panda's grasps, apart from the
dialogue benchmarks (registered on the bench group by ``seeask.app.commands.bench``)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from seeask.app.commands.console import console
from seeask.errors import SeeAskError


def bench_grasping(
    worlds: Annotated[int, typer.Option(help="Seeded worlds per style, from --seed on.")] = 20,
    styles: Annotated[str, typer.Option(help="Comma-separated world styles.")] = "easy,severe",
    noise: Annotated[str, typer.Option(help="Perception noise the grasp is planned from.")] = "paper",
    workers: int = 2,
    seed: int = 0,
    out: Annotated[Path, typer.Option(help="Markdown report (a JSON of every trial beside it).")] = Path(
        "bench-out/grasping.md"
    ),
    depth_noise: Annotated[
        bool, typer.Option(help="Plan on a consumer RGB-D camera's noisy depth (--no-depth-noise: exact).")
    ] = True,
) -> None:
    """How often the simulated Panda lifts the right object cleanly, per category, failures classified."""
    from seeask.app.bench.dialogues import check_noise
    from seeask.app.bench.grasping import grasping_report
    from seeask.sim.world.tabletop import WORLD_STYLES

    chosen = [s.strip() for s in styles.split(",") if s.strip()]
    if not chosen or any(s not in WORLD_STYLES for s in chosen) or worlds < 1:
        raise SeeAskError(f"--styles must name {' or '.join(WORLD_STYLES)} and --worlds be at least 1")
    grasping_report(worlds, seed, chosen, check_noise(noise), workers, out, console, depth_noise)


def bench_unseen_grasping(
    worlds: Annotated[int, typer.Option(min=1, help="Seeded random-URDF worlds, from --seed on.")] = 15,
    objects: Annotated[int, typer.Option(min=1, max=20, help="Objects per world.")] = 8,
    workers: int = 2,
    seed: int = 0,
    out: Annotated[Path, typer.Option(help="Markdown report (a JSON of every trial beside it).")] = Path(
        "bench-out/grasping-unseen.md"
    ),
) -> None:
    """The grasp planner on pybullet's random URDFs (shapes it was never tuned on), per kind of shape."""
    from seeask.app.bench.grasping import unseen_grasping_report

    unseen_grasping_report(worlds, seed, objects, workers, out, console)


def bench_grasp_time(
    seed: Annotated[int, typer.Option(help="World seed.")] = 5,
    repeats: Annotated[int, typer.Option(min=1, help="Grasps to time (the world's look-alike targets).")] = 5,
) -> None:
    """Wall time of single simulated grasps: build and settle, look, plan, approach, lift, hold."""
    from seeask.app.bench.grasping import grasp_timing

    grasp_timing(seed, repeats, console)


GRASP_COMMANDS = {
    "grasping": bench_grasping,
    "unseen-grasping": bench_unseen_grasping,
    "grasp-time": bench_grasp_time,
}
