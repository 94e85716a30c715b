"""`seeask bench risk`: the calibration dialogues that ``AgentConfig.max_wrong_grasp`` is calibrated on.

SeeAsk under the strictest stop rule (``STOP_CALIBRATION``) runs the episodes of the calibration range;
each episode's trajectory (per step its top belief, whether that object is the target, the questions so
far) is kept as data, with what its replay gives per threshold of the grid: the wrong grasps, the grasps
and the mean questions (the trade-off), and the thresholds certified for a few rates
(``seeask.pomdp.risk``).
"""

from __future__ import annotations

from pathlib import Path

from rich.console import Console

from seeask.app.bench.knowno import calibration_results
from seeask.app.bench.provenance import command_line
from seeask.pomdp.risk import DELTA, GRID, calibrated_threshold, replay, smallest_certified_rate
from seeask.sim.bench.methods import STOP_CALIBRATION
from seeask.sim.bench.strict_json import write_json

SHOWN_RATES = (0.01, 0.02, 0.05, 0.1, 0.2)


def run_risk(
    protocol: str, noise: str, workers: int, out: Path, console: Console, episodes: int | None = None
) -> None:
    """The calibration dialogues on the calibration range (``episodes`` of each seed), written to ``out``."""
    method = STOP_CALIBRATION
    what = "risk calibration"
    results = calibration_results(method.name, protocol, noise, workers, console, what, episodes)
    trajectories = [[[round(b, 6), right, q] for b, right, q in r.trajectory] for r in results]
    replayed = replay(trajectories)
    thresholds = {f"{e:g}": calibrated_threshold(trajectories, e) for e in SHOWN_RATES}
    least = smallest_certified_rate(trajectories)
    report = {
        "command": command_line(),
        "protocol": protocol,
        "noise": noise,
        "method": method.name,
        "stop_belief": method.config.stop_belief,
        "seeds": sorted({r.seed for r in results}),
        "episodes": len(results),
        "delta": DELTA,
        "grid": [float(GRID[0]), float(GRID[-1])],
        "thresholds": thresholds,
        "smallest_certified_rate": least,
        "replay": [
            {
                "t": float(t),
                "wrong": int(wrong.sum()),
                "grasped": int(grasped.sum()),
                "mean_questions": round(float(asked.mean()), 4) if len(results) else None,
            }
            for t, wrong, grasped, asked in zip(
                replayed.ts, replayed.wrong, replayed.grasped, replayed.questions, strict=True
            )
        ],
        "trajectories": trajectories,
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out, report)
    shown = ", ".join(f"ε {e}: {'-' if t is None else f'{t:.2f}'}" for e, t in thresholds.items())
    strictest = report["replay"][0]
    console.print(
        f"{len(results)} dialogues; at t = {GRID[0]:g} {strictest['wrong']} wrong grasps, "
        f"{len(results) - strictest['grasped']} without a grasp the rule allows; thresholds {shown}; "
        f"the smallest rate they certify: {least}; wrote {out}"
    )
