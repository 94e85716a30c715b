"""Plots of a benchmark run: success against questions per method, paired differences, ablation bars."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from seeask.sim.bench.metrics import Comparison, MethodSummary

ABLATIONS = ("SeeAsk", "SeeAsk w/o interaction", "SeeAsk w/o pointing", "SeeAsk w/o relations")


def plot_success_vs_questions(summaries: Sequence[MethodSummary], path: Path, meta: dict) -> Path:
    """Each method's mean; thick bars: range across seeds; thin bars: world-clustered 95% CI."""
    fig, ax = plt.subplots(figsize=(7.5, 5))
    shown = [s for s in summaries if s.method not in ABLATIONS[1:]]
    for i, s in enumerate(sorted(shown, key=lambda s: s.questions.mean)):
        x, y = s.questions.mean, 100 * s.success.mean
        color = "tab:red" if s.method == "SeeAsk" else "tab:blue"
        ax.errorbar(
            x,
            y,
            xerr=[[x - s.questions.low], [s.questions.high - x]],
            yerr=[[y - 100 * s.success.low], [100 * s.success.high - y]],
            fmt="none",
            capsize=2,
            elinewidth=0.8,
            alpha=0.5,
            color=color,
        )
        q, r = s.spread["questions"], s.spread["success"]
        ax.errorbar(
            x,
            y,
            xerr=[[x - q.low], [q.high - x]],
            yerr=[[y - 100 * r.low], [100 * r.high - y]],
            fmt="o",
            capsize=0,
            elinewidth=3,
            color=color,
        )
        ax.annotate(s.method, (x, y), textcoords="offset points", xytext=(6, 5 if i % 2 else -13), fontsize=9)
    ax.set_xlabel("mean number of questions per episode")
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 105)
    ax.set_xlim(left=-0.2)
    ax.grid(alpha=0.3)
    seeds = max((s.seeds for s in summaries), default=1)
    ax.set_title(
        f"protocol '{meta.get('protocol')}', {seeds} seeds x {meta.get('episodes_per_seed', '?')} episodes, "
        f"noise '{meta.get('noise')}'\nthick: range across seeds; thin: world-clustered 95% CI",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_paired_differences(comparisons: Sequence[Comparison], path: Path) -> Path:
    """SeeAsk minus each method, per episode, on success and questions: where the bar misses zero."""
    metrics = ("success", "questions")
    fig, axes = plt.subplots(
        1, len(metrics), figsize=(10, 0.5 + 0.45 * len(comparisons) / 3 + 2), sharey=True
    )
    for ax, metric in zip(axes, metrics, strict=True):
        rows = [c for c in comparisons if c.metric == metric]
        scale = 100.0 if metric == "success" else 1.0
        for k, c in enumerate(rows):
            d = c.difference
            sure = d.low > 0 or d.high < 0
            ax.errorbar(
                scale * d.mean,
                k,
                xerr=[[scale * (d.mean - d.low)], [scale * (d.high - d.mean)]],
                fmt="o",
                capsize=3,
                color="tab:red" if sure else "tab:gray",
            )
        ax.axvline(0, color="black", linewidth=0.8)
        ax.set_yticks(range(len(rows)), [c.baseline for c in rows])
        ax.set_xlabel(f"{rows[0].method} minus method: " + ("success (points)" if scale > 1 else metric))
        ax.grid(axis="x", alpha=0.3)
    axes[0].invert_yaxis()
    fig.suptitle("Paired differences, world-clustered 95% CIs (red: interval excludes zero)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_ablations(summaries: Sequence[MethodSummary], path: Path) -> Path | None:
    by_name = {s.method: s for s in summaries}
    present = [name for name in ABLATIONS if name in by_name]
    if len(present) < 2:
        return None
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 4))
    labels = [name.replace("SeeAsk ", "").replace("SeeAsk", "full SeeAsk") for name in present]
    for ax, key, scale, ylabel in (
        (left, "success", 100, "success rate (%)"),
        (right, "questions", 1, "questions"),
    ):
        est = [getattr(by_name[n], key) for n in present]
        means = [scale * e.mean for e in est]
        errs = [[scale * (e.mean - e.low) for e in est], [scale * (e.high - e.mean) for e in est]]
        ax.bar(labels, means, yerr=errs, capsize=4, color=["tab:red"] + ["tab:gray"] * (len(present) - 1))
        ax.set_ylabel(ylabel)
        ax.tick_params(axis="x", labelrotation=20)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle("SeeAsk ablations (world-clustered 95% CIs)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_against(rows: dict[str, dict[float, dict]], axis_label: str, path: Path, title: str) -> Path:
    """Success and questions of each method against one swept setting (``rows[method][value]`` holds the
    summary's "success" and "questions" estimates), with world-clustered 95% CIs as bands."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for method, by_value in rows.items():
        values = sorted(by_value)
        color = "tab:red" if method == "SeeAsk" else None
        for ax, key, scale in ((left, "success", 100.0), (right, "questions", 1.0)):
            est = [by_value[v][key] for v in values]
            mean = [scale * e["mean"] for e in est]
            (line,) = ax.plot(values, mean, "o-", label=method, color=color)
            ax.fill_between(
                values,
                [scale * e["low"] for e in est],
                [scale * e["high"] for e in est],
                alpha=0.15,
                color=line.get_color(),
            )
    left.set_ylabel("success rate (%)")
    right.set_ylabel("questions per episode")
    for ax in (left, right):
        ax.set_xlabel(axis_label)
        ax.grid(alpha=0.3)
    left.set_ylim(0, 100)
    right.set_ylim(bottom=0)
    left.legend(fontsize=8)
    fig.suptitle(title + " (bands: world-clustered 95% CIs)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
