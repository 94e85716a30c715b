"""`seeask bench --protocol paper --seeds 5`: every method on identical episodes; tables, CSV, JSON, plots.

A protocol (``seeask.sim.bench.protocol``) gives 200 episodes from 50 worlds per seed; several seeds give
disjoint worlds. Every method meets the same world, the same perception draw, the same target, the same
instruction and users seeded alike, so per-episode differences between methods are paired. Episodes of
all seeds run in one pool of worker processes (``--workers``, both cores by default; each worker loads
the language models once) under one progress bar.
"""

from __future__ import annotations

import csv
import os
import platform
import signal
import time
from collections import Counter, defaultdict
from collections.abc import Sequence
from contextlib import contextmanager
from functools import partial
from multiprocessing import get_context
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskProgressColumn,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.table import Table

from seeask.sim.bench.episode import EpisodeResult, EpisodeSpec, run_episode
from seeask.sim.bench.methods import BY_NAME, METHODS, Method
from seeask.sim.bench.metrics import (
    Comparison,
    MethodSummary,
    claim,
    cluster_bootstrap,
    compare,
    difference_text,
)
from seeask.sim.bench.strict_json import write_json
from seeask.sim.users.user_pointing import PUBLISHED_ERROR_DEG

AMBIGUITY_METHODS = ("ReCLIP", "SeeAsk")  # one-shot grounding, and SeeAsk's first belief


@contextmanager
def _pool_deaf_to_ctrl_c(workers: int):
    """A spawned pool whose workers ignore Ctrl-C from their first instruction: they inherit SIGINT
    ignored (Python then installs no KeyboardInterrupt handler), so a Ctrl-C while they still import
    spaCy and torch prints no traceback of theirs. Leaving the block terminates and joins them."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        pool = get_context("spawn").Pool(workers, initializer=_worker_init)
    finally:
        signal.signal(signal.SIGINT, previous)
    with pool:
        yield pool


def _worker_init() -> None:
    # Ctrl-C reaches the whole process group; the parent alone handles it and stops the workers, so no
    # worker prints a traceback or dies holding the pool's locks ("leaked semaphore" at exit)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ.setdefault("OMP_NUM_THREADS", "1")  # two workers on two cores: no thread oversubscription
    os.environ.setdefault("TOKENIZERS_PARALLELISM", "false")
    import torch

    torch.set_num_threads(1)


def _run_spec(
    spec: EpisodeSpec,
    method_names: tuple[str, ...],
    noise: str,
    user_error: float | None,
    max_questions: int,
    log: bool = False,
    gesture_error: float = PUBLISHED_ERROR_DEG,
) -> list[EpisodeResult]:
    return [
        run_episode(spec, BY_NAME[name], noise, user_error, max_questions, log, gesture_error)
        for name in method_names
    ]


def run_benchmark(
    specs: Sequence[EpisodeSpec],
    methods: Sequence[Method] = METHODS,
    noise: str = "paper",
    user_error: float | None = None,
    max_questions: int = 5,
    workers: int = 2,
    console: Console | None = None,
    label: str = "episodes",
    log: bool = False,
    gesture_error: float = PUBLISHED_ERROR_DEG,
) -> dict[str, list[EpisodeResult]]:
    """Run every method on every episode; results per method, in episode order (with ``log``, each
    carries its dialogue as a JSONL line; ``gesture_error``: the users' error reading a gesture, degrees)."""
    names = tuple(m.name for m in methods)
    results: dict[str, list[EpisodeResult]] = defaultdict(list)
    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TaskProgressColumn(),
        TextColumn("{task.fields[rate]} episodes/s"),
        TimeElapsedColumn(),
        TextColumn("eta"),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=console, transient=False) as progress:
        task = progress.add_task(label, total=len(specs), rate="-")
        start = time.perf_counter()

        def done(rs: list[EpisodeResult]) -> None:
            for r in rs:
                results[r.method].append(r)
            progress.advance(task)
            finished = progress.tasks[task].completed
            progress.update(task, rate=f"{finished / (time.perf_counter() - start):.2f}")

        if workers <= 1:
            for spec in specs:
                done(_run_spec(spec, names, noise, user_error, max_questions, log, gesture_error))
        else:
            run = partial(
                _run_spec,
                method_names=names,
                noise=noise,
                user_error=user_error,
                max_questions=max_questions,
                log=log,
                gesture_error=gesture_error,
            )
            # leaving the block (finished, failed or interrupted) terminates and joins the workers
            with _pool_deaf_to_ctrl_c(workers) as pool:
                for rs in pool.imap_unordered(run, specs):
                    done(rs)
    for rs in results.values():
        rs.sort(key=lambda r: (r.seed, r.index))
    return dict(results)


def summary_table(summaries: Sequence[MethodSummary], title: str) -> Table:
    table = Table(title=title + " (world-clustered 95% CIs; range across seeds)", title_justify="left")
    for col in ("method", "success %", "seeds", "questions", "seeds", "reward", "truth bits / answer"):
        table.add_column(col, justify="left" if col == "method" else "right", no_wrap=True)
    for s in summaries:
        table.add_row(
            s.method,
            s.success.text("{:.1f}", 100),
            s.spread["success"].text("{:.1f}", 100),
            s.questions.text(),
            s.spread["questions"].text(),
            s.reward.text(),
            s.truth_gain_bits.text(),
        )
    return table


def markdown_table(summaries: Sequence[MethodSummary]) -> str:
    lines = [
        "| method | success % [95% CI] | success % across seeds | questions [95% CI] "
        "| questions across seeds | reward [95% CI] | reward across seeds | truth bits per answer "
        "| belief-entropy drop per answer "
        "| median decision ms |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for s in summaries:
        lines.append(
            f"| {s.method} | {s.success.text('{:.1f}', 100)} | {s.spread['success'].text('{:.1f}', 100)} | "
            f"{s.questions.text()} | {s.spread['questions'].text()} | {s.reward.text()} | "
            f"{s.spread['reward'].text()} | {s.truth_gain_bits.text()} | {s.entropy_drop_bits.text()} | "
            f"{s.decision_ms:.0f} |"
        )
    return "\n".join(lines)


def comparison_table(comparisons: Sequence[Comparison]) -> str:
    """Paired differences and the claim each interval allows (``metrics.claim``)."""
    lines = ["| baseline | metric | difference [95% CI] | claim |", "|---|---|---:|---|"]
    for c in comparisons:
        lines.append(f"| {c.baseline} | {c.metric} | {difference_text(c)} | {claim(c)} |")
    return "\n".join(lines)


def ambiguity_report(results: dict[str, list[EpisodeResult]]) -> dict:
    """How ambiguous the episodes were: objects the bare category fits, and one-shot grounding entropy."""
    episodes = next(iter(results.values()))
    fitting = np.array([r.fitting_objects for r in episodes])
    report: dict = {
        "fitting_objects": {
            "mean": float(fitting.mean()),
            "histogram": {int(k): int((fitting == k).sum()) for k in np.unique(fitting)},
        },
        "first_entropy_bits": {},
    }
    for name in AMBIGUITY_METHODS:
        if name in results:
            rs = results[name]
            est = cluster_bootstrap([r.first_entropy_bits for r in rs], [r.world_seed for r in rs])
            report["first_entropy_bits"][name] = est.to_dict()
            by_kind = {}
            for kind in sorted({r.kind for r in rs}):
                by_kind[kind] = float(np.nanmean([r.first_entropy_bits for r in rs if r.kind == kind]))
            report["first_entropy_bits"][name]["by_kind"] = by_kind
    return report


def ambiguity_markdown(report: dict) -> str:
    hist = ", ".join(f"{k}: {v}" for k, v in report["fitting_objects"]["histogram"].items())
    lines = [
        f"- Objects of the target's category in the world (what a bare category name fits): mean "
        f"{report['fitting_objects']['mean']:.2f}; episodes per count: {hist}.",
    ]
    for name, est in report["first_entropy_bits"].items():
        kinds = ", ".join(f"{k} {v:.2f}" for k, v in est["by_kind"].items())
        lines.append(
            f"- Entropy of {name}'s belief after the instruction alone: {est['mean']:.2f} bits "
            f"[{est['low']:.2f}, {est['high']:.2f}] (by instruction kind: {kinds})."
        )
    return "\n".join(lines)


def question_mix(results: dict[str, list[EpisodeResult]]) -> dict[str, dict[str, int]]:
    """How often each method asked each question type (and pointed)."""
    return {
        name: dict(Counter(q for r in rs for q in r.question_types).most_common())
        for name, rs in results.items()
    }


def write_outputs(
    out: Path,
    results: dict[str, list[EpisodeResult]],
    summaries: Sequence[MethodSummary],
    command: str,
    meta: dict,
    reference: str = "SeeAsk",
) -> list[Path]:
    """episodes.csv, summary.json, summary.md and the plots, into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    rows = [r.row() for rs in results.values() for r in rs]
    with (out / "episodes.csv").open("w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    baselines = [s.method for s in summaries if s.method != reference]
    comparisons = compare(results, reference, baselines) if reference in results else []
    ambiguity = ambiguity_report(results)
    meta = {**meta, "command": command, "machine": f"{platform.machine()} {platform.python_version()}"}
    write_json(
        out / "summary.json",
        {
            "meta": meta,
            "methods": [s.to_dict() for s in summaries],
            "paired": [c.to_dict() for c in comparisons],
            "ambiguity": ambiguity,
            "question_types": question_mix(results),
        },
    )
    sections = [
        f"<!-- generated by `{command}` -->",
        markdown_table(summaries),
        "",
        f"Paired, per episode ({reference} minus each method on the same episodes; success in percentage "
        "points), world-clustered 95% CIs:",
        "",
        comparison_table(comparisons),
        "",
        "Ambiguity of the episodes:",
        "",
        ambiguity_markdown(ambiguity),
    ]
    (out / "summary.md").write_text("\n".join(sections) + "\n", encoding="utf-8")
    from seeask.sim.bench.plots import plot_ablations, plot_paired_differences, plot_success_vs_questions

    paths = [out / "episodes.csv", out / "summary.json", out / "summary.md"]
    paths.append(plot_success_vs_questions(summaries, out / "success_vs_questions.png", meta))
    if comparisons:
        paths.append(plot_paired_differences(comparisons, out / "paired_differences.png"))
    ablation = plot_ablations(summaries, out / "ablations.png")
    if ablation is not None:
        paths.append(ablation)
    return paths
