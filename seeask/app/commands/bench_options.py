"""The options several commands share, declared once so that their help reads the same everywhere."""

from __future__ import annotations

from typing import Annotated

import typer

Protocol = Annotated[str, typer.Option(help="Episode protocol: 'paper' or 'easy'.")]
Noise = Annotated[str, typer.Option(help="Perception noise: none, low, paper or high.")]
Workers = Annotated[int, typer.Option(help="Worker processes.")]
