"""Does the belief mean what it says? Reliability and expected calibration error of stated confidences.

Confidences are binned into BINS equal-width bins over [0, 1] (the last bin holds 1.0); a bin's accuracy
against its mean confidence is the reliability diagram, and the expected calibration error is the
share-weighted mean gap, ECE = sum over bins of n_b / n |accuracy_b - confidence_b|. ``grasp_calibration``
applies it to the benchmark's grasps: the confidence is the agent's belief in the object it grasped
(``EpisodeResult.grasp_belief``), and a grasp is right when that object is the target.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from seeask.sim.bench.episode import EpisodeResult

BINS = 10


def reliability(confidence: Sequence[float], right: Sequence[bool], bins: int = BINS) -> dict:
    """Per non-empty bin: its range, count, mean confidence and accuracy; and the ECE over all."""
    c, r = np.asarray(confidence, float), np.asarray(right, float)
    edges = np.linspace(0.0, 1.0, bins + 1)
    which = np.clip(np.digitize(c, edges[1:-1]), 0, bins - 1)
    rows, ece = [], 0.0
    for b in range(bins):
        inside = which == b
        if not inside.any():
            continue
        conf, acc = float(c[inside].mean()), float(r[inside].mean())
        ece += inside.mean() * abs(acc - conf)
        rows.append(
            {
                "low": edges[b],
                "high": edges[b + 1],
                "n": int(inside.sum()),
                "confidence": conf,
                "accuracy": acc,
            }
        )
    return {"bins": rows, "ece": float(ece), "top1": float(r.mean()) if len(r) else None, "n": len(r)}


def grasp_calibration(results: Mapping[str, Sequence[EpisodeResult]], bins: int = BINS) -> dict:
    """Per method: the reliability of the belief at grasp time over its grasps (episodes that ended in
    no grasp have no belief to judge and are left out), with the number of bins said."""
    out = {}
    for method, rs in results.items():
        grasps = [r for r in rs if r.grasp_belief is not None]
        out[method] = reliability([r.grasp_belief for r in grasps], [r.success for r in grasps], bins)
    return {"bins": bins, "methods": out}


def plot_grasp_reliability(calibration: dict, path: Path) -> Path:
    """The reliability diagram of every method's grasps: accuracy against mean belief per bin."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot([0, 1], [0, 1], color="gray", lw=1, ls="--", label="perfectly calibrated")
    for method, rep in calibration["methods"].items():
        if not rep["bins"]:
            continue
        ax.plot(
            [b["confidence"] for b in rep["bins"]],
            [b["accuracy"] for b in rep["bins"]],
            "o-",
            lw=2.5 if method == "SeeAsk" else 1.0,
            label=f"{method} (ECE {rep['ece']:.3f}, {rep['n']} grasps)",
        )
    ax.set_xlabel("belief in the grasped object (bin mean)")
    ax.set_ylabel("share of those grasps that were right")
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(0.0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=7)
    ax.set_title(f"belief at grasp time, {calibration['bins']} equal-width bins", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
