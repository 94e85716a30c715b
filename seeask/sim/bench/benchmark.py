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
from contextlib import contextmanager, nullcontext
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

from seeask.sim.bench.breakdown import breakdown
from seeask.sim.bench.calibration import grasp_calibration, plot_grasp_reliability
from seeask.sim.bench.comparisons import UNITS, best_baseline, compare
from seeask.sim.bench.episode import EpisodeResult, EpisodeSpec, run_episode
from seeask.sim.bench.knowno import KNOWNO, coverage
from seeask.sim.bench.methods import BY_NAME, METHODS, Method
from seeask.sim.bench.metrics import MethodSummary, cluster_bootstrap
from seeask.sim.bench.strict_json import strict, write_json
from seeask.sim.users.user_pointing import PUBLISHED_ERROR_DEG

AMBIGUITY_METHODS = ("ReCLIP", "SeeAsk")  # one-shot grounding, and SeeAsk's first belief


@contextmanager
def _pool_deaf_to_ctrl_c(workers: int):
    """A spawned pool whose workers ignore Ctrl-C from their first instruction: they inherit SIGINT
    ignored (Python then installs no KeyboardInterrupt handler), so a Ctrl-C while they still import
    spaCy and torch prints no traceback of theirs. A Ctrl-C meanwhile is held back, not lost: SIGINT is
    blocked while ignored (Linux keeps a blocked signal pending), and arrives once the handler is back;
    so the pool is made before any other thread (the progress bar's) could take the signal and drop
    it. Leaving the block terminates and joins them."""
    held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        pool = get_context("spawn").Pool(workers, initializer=_worker_init)
    finally:
        signal.signal(signal.SIGINT, previous)
        signal.pthread_sigmask(signal.SIG_SETMASK, held)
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
    run = partial(
        _run_spec,
        method_names=names,
        noise=noise,
        user_error=user_error,
        max_questions=max_questions,
        log=log,
        gesture_error=gesture_error,
    )
    # the pool first (see _pool_deaf_to_ctrl_c); leaving the block (finished, failed or interrupted)
    # terminates and joins the workers
    with (
        _pool_deaf_to_ctrl_c(workers) if workers > 1 else nullcontext() as pool,
        Progress(*columns, console=console, transient=False) as progress,
    ):
        task = progress.add_task(label, total=len(specs), rate="-")
        start = time.perf_counter()

        def done(rs: list[EpisodeResult]) -> None:
            for r in rs:
                results[r.method].append(r)
            progress.advance(task)
            finished = progress.tasks[task].completed
            progress.update(task, rate=f"{finished / (time.perf_counter() - start):.2f}")

        for rs in map(run, specs) if pool is None else pool.imap_unordered(run, specs):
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


def estimate_text(d: dict, fmt: str = "{:.2f}", scale: float = 1.0) -> str:
    """An interval of summary.json as '92.0 [88.5, 95.5]'; '-' when there was nothing to average."""
    if d["mean"] is None or np.isnan(d["mean"]):
        return "-"
    mean, low, high = (fmt.format(d[k] * scale) for k in ("mean", "low", "high"))
    return f"{mean} [{low}, {high}]"


def spread_text(d: dict, fmt: str = "{:.2f}", scale: float = 1.0) -> str:
    return f"{fmt.format(d['min'] * scale)} - {fmt.format(d['max'] * scale)}"


def markdown_table(methods: Sequence[dict]) -> str:
    """The methods table of summary.md and docs/results.md, from summary.json's ``methods``."""
    lines = [
        "| method | success % [95% CI] | success % across seeds | questions [95% CI] "
        "| questions across seeds | reward [95% CI] | reward across seeds | truth bits per answer "
        "| belief-entropy drop per answer "
        "| median decision ms |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for s in methods:
        spread = s["seed_spread"]
        ms = s["median_decision_ms"]
        lines.append(
            f"| {s['method']} | {estimate_text(s['success'], '{:.1f}', 100)} | "
            f"{spread_text(spread['success'], '{:.1f}', 100)} | {estimate_text(s['questions'])} | "
            f"{spread_text(spread['questions'])} | {estimate_text(s['reward'])} | "
            f"{spread_text(spread['reward'])} | {estimate_text(s['truth_gain_bits'])} | "
            f"{estimate_text(s['entropy_drop_bits'])} | {'-' if ms is None else f'{ms:.0f}'} |"
        )
    return "\n".join(lines)


def comparison_table(comparisons: Sequence[dict]) -> str:
    """Paired differences, their p-values and the claim each allows, from summary.json's ``paired``."""
    lines = [
        "| baseline | metric | difference [95% CI] | p | Holm-adjusted p | claim |",
        "|---|---|---:|---:|---:|---|",
    ]
    for c in comparisons:
        fmt, scale = UNITS[c["metric"]]
        difference = estimate_text(c["difference"], fmt, scale)
        adjusted = "primary" if c["primary"] else _p_cell(c["holm_adjusted_p"])
        lines.append(
            f"| {c['baseline']} | {c['metric']} | {difference} | {_p_cell(c['p_value'])} | {adjusted} | "
            f"{c['claim']} |"
        )
    return "\n".join(lines)


def _p_cell(p: float | None) -> str:
    return "-" if p is None else ("< 0.001" if p < 0.001 else f"{p:.3f}")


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


def calibration_markdown(calibration: dict) -> str:
    """Each method's grasps, their accuracy and the ECE of the belief they were made at."""
    lines = ["| method | grasps | right % | ECE |", "|---|---:|---:|---:|"]
    for method, rep in calibration["methods"].items():
        right = "-" if rep["top1"] is None else f"{100 * rep['top1']:.1f}"
        lines.append(f"| {method} | {rep['n']} | {right} | {rep['ece']:.3f} |")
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
    ablations = [m.name for m in METHODS if m.ablation]
    primary = best_baseline({s.method: s.success.mean for s in summaries}, ablations, reference)
    comparisons = compare(results, reference, baselines, primary) if reference in results else []
    ambiguity = ambiguity_report(results)
    calibration = grasp_calibration(results)
    meta = {**meta, "command": command, "machine": f"{platform.machine()} {platform.python_version()}"}
    summary = strict(
        {
            "meta": meta,
            "methods": [s.to_dict() for s in summaries],
            "primary_comparison": {
                "method": reference,
                "baseline": primary,
                "metric": "success",
                "baseline_success": next((s.success.mean for s in summaries if s.method == primary), None),
            },
            "paired": [c.to_dict() for c in comparisons],
            "ambiguity": ambiguity,
            "question_types": question_mix(results),
            "breakdown": breakdown(results, reference, meta.get("max_questions", 5)),
            "grasp_calibration": calibration,
            **({"knowno": coverage(results[KNOWNO])} if KNOWNO in results else {}),
        }
    )
    write_json(out / "summary.json", summary)
    sections = [
        f"<!-- generated by `{command}` -->",
        *([f"Reported on the {meta['reports']}.", ""] if "reports" in meta else []),
        markdown_table(summary["methods"]),
        "",
        f"Paired, per episode ({reference} minus each method on the same episodes; success in percentage "
        "points), world-clustered 95% CIs and bootstrap p-values. The primary comparison is "
        f"{reference} against the best baseline, {primary}, on success; every other comparison is "
        "Holm-corrected as one family, and claims 'beats' only where its adjusted p is under 0.05:",
        "",
        comparison_table(summary["paired"]),
        "",
        "Ambiguity of the episodes:",
        "",
        ambiguity_markdown(ambiguity),
        "",
        f"Calibration of the belief at grasp time ({calibration['bins']} equal-width bins; reliability.png):",
        "",
        calibration_markdown(calibration),
    ]
    (out / "summary.md").write_text("\n".join(sections) + "\n", encoding="utf-8")
    from seeask.sim.bench.plots import plot_ablations, plot_paired_differences, plot_success_vs_questions

    paths = [out / "episodes.csv", out / "summary.json", out / "summary.md"]
    paths.append(plot_success_vs_questions(summaries, out / "success_vs_questions.png", meta))
    if comparisons:
        paths.append(plot_paired_differences(comparisons, out / "paired_differences.png"))
    paths.append(plot_grasp_reliability(calibration, out / "reliability.png"))
    ablation = plot_ablations(summaries, out / "ablations.png")
    if ablation is not None:
        paths.append(ablation)
    return paths
