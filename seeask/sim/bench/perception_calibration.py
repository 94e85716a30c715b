"""How well simulated perception's confidences say when it is right: reliability and calibration error.

``seeask bench noise`` draws the perception of many worlds and, for every detection of a real object,
pairs the top label's probability with whether the top label is the truth (category and colour apart).
Their reliability diagram and expected calibration error are ``seeask.sim.bench.calibration``'s. It
also counts top-1 and how often the truth keeps some probability when the top label is wrong.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

from seeask.sim.bench.calibration import reliability
from seeask.sim.bench.simulated_perception import perceive
from seeask.sim.world.tabletop import generate_world


def draws(seeds: Iterable[int], style: str, noise: str, per_world: int = 3) -> dict[str, dict[str, list]]:
    """Per attribute ("category", "colour"): top confidences, whether the top was right, and for the
    wrong ones whether the truth kept some probability."""
    out = {a: {"confidence": [], "right": [], "truth_kept": []} for a in ("category", "colour")}
    for seed in seeds:
        world = generate_world(seed, style=style)
        truth = {o.id: o for o in world.objects}
        for draw in range(per_world):
            seen = perceive(world, noise, seed=draw)
            for obj in seen.scene.objects:
                real = seen.truth[obj.id]
                if real is None:
                    continue
                for attribute, dist, true in (
                    ("category", obj.label_distribution, truth[real].category.name),
                    ("colour", obj.attributes["color"], truth[real].color),
                ):
                    top = max(dist, key=dist.get)
                    out[attribute]["confidence"].append(dist[top])
                    out[attribute]["right"].append(top == true)
                    if top != true:
                        out[attribute]["truth_kept"].append(dist.get(true, 0.0) > 0)
    return out


def report(seeds: Iterable[int], style: str, noise: str, per_world: int = 3) -> dict:
    seeds = list(seeds)
    drawn = draws(seeds, style, noise, per_world)
    out = {
        "worlds": {"style": style, "seeds": [seeds[0], seeds[-1]], "draws_per_world": per_world},
        "noise": noise,
    }
    for attribute, d in drawn.items():
        out[attribute] = {
            **reliability(d["confidence"], d["right"]),
            "errors": len(d["truth_kept"]),
            "truth_kept_in_errors": float(np.mean(d["truth_kept"])) if d["truth_kept"] else None,
        }
    return out


def markdown(rep: dict) -> str:
    lines = [
        "| attribute | detections | top-1 | ECE | errors where the truth keeps probability |",
        "|---|---:|---:|---:|---:|",
    ]
    for attribute in ("category", "colour"):
        a = rep[attribute]
        lines.append(
            f"| {attribute} | {a['n']} | {a['top1']:.3f} | {a['ece']:.3f} | {a['truth_kept_in_errors']:.2f} |"
        )
    lines += [
        "",
        "| attribute | confidence bin | detections | mean confidence | accuracy |",
        "|---|---|---:|---:|---:|",
    ]
    for attribute in ("category", "colour"):
        for b in rep[attribute]["bins"]:
            lines.append(
                f"| {attribute} | {b['low']:.1f}-{b['high']:.1f} | {b['n']} | {b['confidence']:.3f} | "
                f"{b['accuracy']:.3f} |"
            )
    return "\n".join(lines)


def plot(rep: dict, path: Path) -> Path:
    """The reliability diagram: accuracy against mean confidence per bin, with the diagonal."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot([0, 1], [0, 1], color="gray", lw=1, ls="--", label="perfectly calibrated")
    for attribute, color in (("category", "tab:blue"), ("colour", "tab:orange")):
        bins = rep[attribute]["bins"]
        ax.plot(
            [b["confidence"] for b in bins],
            [b["accuracy"] for b in bins],
            "o-",
            color=color,
            label=f"{attribute} (ECE {rep[attribute]['ece']:.3f})",
        )
    ax.set_xlabel("top label's probability (bin mean)")
    ax.set_ylabel("share of top labels that are right")
    ax.set_xlim(0.35, 1.0)
    ax.set_ylim(0.0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=9)
    w = rep["worlds"]
    ax.set_title(
        f"simulated perception '{rep['noise']}', {w['style']} worlds {w['seeds'][0]}-{w['seeds'][1]}",
        fontsize=10,
    )
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
