"""Plots of a benchmark run: success against questions per method, and the ablation bars."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from seeask.sim.metrics import MethodSummary

ABLATIONS = ("SeeAsk", "SeeAsk w/o interaction", "SeeAsk w/o pointing", "SeeAsk w/o relations")


def plot_success_vs_questions(summaries: Sequence[MethodSummary], path: Path, meta: dict) -> Path:
    fig, ax = plt.subplots(figsize=(7.5, 5))
    shown = [s for s in summaries if s.method not in ABLATIONS[1:]]
    for i, s in enumerate(sorted(shown, key=lambda s: s.questions.mean)):
        x, y = s.questions.mean, 100 * s.success.mean
        ax.errorbar(
            x,
            y,
            xerr=[[x - s.questions.low], [s.questions.high - x]],
            yerr=[[y - 100 * s.success.low], [100 * s.success.high - y]],
            fmt="o",
            capsize=3,
            color="tab:red" if s.method == "SeeAsk" else "tab:blue",
        )
        ax.annotate(s.method, (x, y), textcoords="offset points", xytext=(6, 5 if i % 2 else -13), fontsize=9)
    ax.set_xlabel("mean number of questions per episode")
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 105)
    ax.set_xlim(left=-0.2)
    ax.grid(alpha=0.3)
    ax.set_title(
        f"{meta.get('episodes', '?')} episodes, noise '{meta.get('noise')}', "
        f"user error {meta.get('user_error_label', 'per profile')} (95% bootstrap CIs)",
        fontsize=10,
    )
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
    fig.suptitle("SeeAsk ablations (95% bootstrap CIs)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
