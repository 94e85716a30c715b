"""A sweep's results as tidy tables (one row per cell, one row per episode) and plots against each axis.

The tables hold outcomes only; how long a cell took and where it ran stay in its cell file, so a resumed
sweep and an uninterrupted one give the same tables byte for byte.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from seeask.sim.bench.sweep import Axes

AXES = ("methods", "noise", "user_error", "gesture_error", "profiles", "seeds")
CELL_COLUMNS = ("method", "noise", "user_error", "gesture_error", "profiles", "seed")
SUMMARY_COLUMNS = ("episodes", "success", "questions", "reward", "unusable_answers", "failures")
PLOTTED = (
    "noise",
    "user_error",
    "gesture_error",
    "profiles",
)  # x axes; methods are the lines, seeds the error bars
TIMING_COLUMNS = ("decision_ms",)


def cell_rows(records: Sequence[dict]) -> list[dict]:
    """One row per cell: its axes and its outcome means."""
    return [
        {**{c: r["cell"][c] for c in CELL_COLUMNS}, **{c: r["summary"][c] for c in SUMMARY_COLUMNS}}
        for r in records
    ]


def episode_rows(records: Sequence[dict]) -> list[dict]:
    """One row per episode, under its cell's axes; timings left out (they differ run to run)."""
    rows = []
    for r in records:
        cell = {c: r["cell"][c] for c in CELL_COLUMNS}
        for episode in r["episodes"]:
            rest = {k: v for k, v in episode.items() if k not in cell and k not in TIMING_COLUMNS}
            rows.append({**cell, **rest})
    return rows


def write_csv(rows: Sequence[dict], path: Path) -> Path:
    with path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return path


def plot_axis(rows: Sequence[dict], axis: str, values: Sequence, methods: Sequence[str], path: Path) -> Path:
    """Success and questions against one axis, a line per method: the mean over the other axes, with
    bars from the lowest to the highest seed's mean."""
    column = CELL_COLUMNS[AXES.index(axis)]
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    x = np.arange(len(values))
    for method in methods:
        for ax, key, scale in ((left, "success", 100.0), (right, "questions", 1.0)):
            means, lows, highs = [], [], []
            for value in values:
                here = [r for r in rows if r["method"] == method and r[column] == value]
                per_seed = [
                    scale * np.mean([r[key] for r in here if r["seed"] == s])
                    for s in sorted({r["seed"] for r in here})
                ]
                mean = scale * np.mean([r[key] for r in here]) if here else np.nan
                means.append(mean)
                lows.append(mean - min(per_seed, default=np.nan))
                highs.append(max(per_seed, default=np.nan) - mean)
            ax.errorbar(x, means, yerr=[lows, highs], marker="o", capsize=3, label=method)
    for ax, label in ((left, "success rate (%)"), (right, "questions per episode")):
        ax.set_xticks(x, [str(v) for v in values])
        ax.set_xlabel(axis.replace("_", " "))
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    left.set_ylim(0, 105)
    right.set_ylim(bottom=0)
    left.legend(fontsize=8)
    fig.suptitle(f"against {axis.replace('_', ' ')} (mean over the other axes; bars: range across seeds)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_report(records: Sequence[dict], axes: Axes, out: Path) -> list[Path]:
    """sweep.csv (cells), episodes.csv, and one plot per swept axis that has more than one value."""
    out.mkdir(parents=True, exist_ok=True)
    rows = cell_rows(records)
    paths = [write_csv(rows, out / "sweep.csv"), write_csv(episode_rows(records), out / "episodes.csv")]
    present = {r["method"] for r in rows}
    methods = [m for m in axes.methods if m in present]
    for axis in PLOTTED:
        values = [v for v in getattr(axes, axis) if any(r[CELL_COLUMNS[AXES.index(axis)]] == v for r in rows)]
        if len(values) > 1:
            paths.append(plot_axis(rows, axis, values, methods, out / f"sweep_{axis}.png"))
    return paths
