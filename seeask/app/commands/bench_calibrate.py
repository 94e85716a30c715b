"""`seeask bench calibrate`: fit the planner's user model to logged calibration dialogues (registered on the
bench group by ``seeask.app.commands.bench``)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from seeask.app.commands.bench_options import Noise, Protocol, Workers
from seeask.app.commands.console import console
from seeask.errors import SeeAskError


def parse_seeds(text: str) -> list[int]:
    """'0-4' or '0,2,3' as a list of seeds."""
    try:
        if "-" in text.strip("-"):
            first, last = (int(v) for v in text.split("-", 1))
            return list(range(first, last + 1))
        return [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise SeeAskError(f"--seeds must be a range like 0-4 or a list like 0,2,3, got {text!r}") from None


def bench_calibrate(
    seeds: Annotated[str, typer.Option(help="Calibration seeds: a range like 0-4, or 0,2.")] = "0-4",
    episodes: Annotated[
        int | None, typer.Option(min=1, help="Episodes per seed (default: the protocol's 200).")
    ] = None,
    out: Annotated[Path, typer.Option(help="Where to write the fitted models (JSON).")] = Path(
        "bench-out/observation_models.json"
    ),
    protocol: Protocol = "paper",
    noise: Noise = "paper",
    workers: Workers = 2,
) -> None:
    """Fit user_error and the pointing model to SeeAsk's logged dialogues on calibration seeds (0-4 only)."""
    from seeask.app.bench.calibrate import run_calibrate

    run_calibrate(parse_seeds(seeds), episodes, protocol, noise, workers, out, console)
