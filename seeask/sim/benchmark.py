"""`seeask bench --protocol paper`: every method on identical episodes, with tables, CSV, JSON and plots.

The paper's protocol is 10 scenes x 10 users x 2 instruction kinds = 200 episodes with at most 5
questions. Scenes are seeded simulated worlds, the users are the 10 profiles of ``seeask.sim.users``,
and every method meets the same world, the same perception (per vocabulary), the same target, the same
instruction and users seeded alike. Episodes run in worker processes (``--workers``, both cores by
default); each worker loads the language models once.
"""

from __future__ import annotations

import csv
import json
import os
import platform
from collections import defaultdict
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn
from rich.table import Table

from seeask.sim.episode import EpisodeResult, EpisodeSpec, run_episode
from seeask.sim.methods import BY_NAME, METHODS, Method
from seeask.sim.metrics import MethodSummary


def _worker_init() -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")  # two workers on two cores: no thread oversubscription
    os.environ.setdefault("TOKENIZERS_PARALLELISM", "false")
    import torch

    torch.set_num_threads(1)


def _run_spec(
    spec: EpisodeSpec, method_names: tuple[str, ...], noise: str, user_error: float | None, max_questions: int
) -> list[EpisodeResult]:
    return [run_episode(spec, BY_NAME[name], noise, user_error, max_questions) for name in method_names]


def run_benchmark(
    specs: Sequence[EpisodeSpec],
    methods: Sequence[Method] = METHODS,
    noise: str = "paper",
    user_error: float | None = None,
    max_questions: int = 5,
    workers: int = 2,
    console: Console | None = None,
    label: str = "episodes",
) -> dict[str, list[EpisodeResult]]:
    """Run every method on every episode; results per method, in episode order."""
    names = tuple(m.name for m in methods)
    results: dict[str, list[EpisodeResult]] = defaultdict(list)
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    with Progress(*columns, console=console, transient=False) as progress:
        task = progress.add_task(label, total=len(specs))
        if workers <= 1:
            for spec in specs:
                for r in _run_spec(spec, names, noise, user_error, max_questions):
                    results[r.method].append(r)
                progress.advance(task)
        else:
            with ProcessPoolExecutor(
                workers, mp_context=get_context("spawn"), initializer=_worker_init
            ) as pool:
                futures = [pool.submit(_run_spec, s, names, noise, user_error, max_questions) for s in specs]
                for future in as_completed(futures):
                    for r in future.result():
                        results[r.method].append(r)
                    progress.advance(task)
    for rs in results.values():
        rs.sort(key=lambda r: r.index)
    return dict(results)


def summary_table(summaries: Sequence[MethodSummary], title: str) -> Table:
    table = Table(title=title + " (95% bootstrap CIs)", title_justify="left")
    for col in ("method", "success %", "questions", "reward", "bits / question", "decision ms"):
        table.add_column(col, justify="left" if col == "method" else "right", no_wrap=True)
    for s in summaries:
        table.add_row(
            s.method,
            s.success.text("{:.1f}", 100),
            s.questions.text(),
            s.reward.text(),
            s.info_gain_bits.text(),
            f"{s.decision_ms:.0f}",
        )
    return table


def markdown_table(summaries: Sequence[MethodSummary]) -> str:
    lines = [
        "| method | success % [95% CI] | questions [95% CI] | reward [95% CI] | bits per question "
        "| median decision ms |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for s in summaries:
        lines.append(
            f"| {s.method} | {s.success.text('{:.1f}', 100)} | {s.questions.text()} | "
            f"{s.reward.text()} | {s.info_gain_bits.text()} | {s.decision_ms:.0f} |"
        )
    return "\n".join(lines)


def write_outputs(
    out: Path,
    results: dict[str, list[EpisodeResult]],
    summaries: Sequence[MethodSummary],
    command: str,
    meta: dict,
) -> list[Path]:
    """episodes.csv, summary.json, summary.md and the plots, into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    rows = [r.row() for rs in results.values() for r in rs]
    with (out / "episodes.csv").open("w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    meta = {**meta, "command": command, "machine": f"{platform.machine()} {platform.python_version()}"}
    (out / "summary.json").write_text(
        json.dumps({"meta": meta, "methods": [s.to_dict() for s in summaries]}, indent=2) + "\n",
        encoding="utf-8",
    )
    (out / "summary.md").write_text(
        f"<!-- generated by `{command}` -->\n{markdown_table(summaries)}\n", encoding="utf-8"
    )
    from seeask.sim.plots import plot_ablations, plot_success_vs_questions

    paths = [out / "episodes.csv", out / "summary.json", out / "summary.md"]
    paths.append(plot_success_vs_questions(summaries, out / "success_vs_questions.png", meta))
    ablation = plot_ablations(summaries, out / "ablations.png")
    if ablation is not None:
        paths.append(ablation)
    return paths
