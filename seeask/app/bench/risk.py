"""`seeask bench risk`: the calibration grasps that ``AgentConfig.max_wrong_grasp`` is calibrated on.

SeeAsk (without the rule) runs every episode of the calibration range; the belief of each grasp and
whether it was right are kept as data (``seeask.pomdp.risk``), with the thresholds they give for a few
rates and the calibration of those beliefs (``seeask.sim.bench.calibration``).
"""

from __future__ import annotations

from pathlib import Path

from rich.console import Console

from seeask.app.bench.knowno import calibration_results
from seeask.app.bench.provenance import command_line
from seeask.pomdp.risk import DELTA, GRID, calibrated_threshold, smallest_certified_rate
from seeask.sim.bench.calibration import grasp_calibration
from seeask.sim.bench.strict_json import write_json

METHOD = "SeeAsk"
SHOWN_RATES = (0.01, 0.02, 0.05, 0.1, 0.2)


def run_risk(protocol: str, noise: str, workers: int, out: Path, console: Console) -> None:
    """SeeAsk's grasps on every episode of the calibration range, written to ``out``."""
    results = calibration_results(METHOD, protocol, noise, workers, console, "risk calibration")
    grasps = [r for r in results if r.grasp_belief is not None]
    beliefs, right = [r.grasp_belief for r in grasps], [r.success for r in grasps]
    thresholds = {f"{e:g}": calibrated_threshold(beliefs, right, e) for e in SHOWN_RATES}
    report = {
        "command": command_line(),
        "protocol": protocol,
        "noise": noise,
        "method": METHOD,
        "seeds": sorted({r.seed for r in results}),
        "episodes": len(results),
        "delta": DELTA,
        "grid": [float(GRID[0]), float(GRID[-1])],
        "thresholds": thresholds,
        "calibration": grasp_calibration({METHOD: results})["methods"][METHOD],
        "beliefs": [round(b, 6) for b in beliefs],
        "right": right,
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out, report)
    shown = ", ".join(f"ε {e}: {'-' if t is None else f'{t:.2f}'}" for e, t in thresholds.items())
    console.print(
        f"{len(grasps)} grasps, ECE {report['calibration']['ece']:.3f}; thresholds {shown}; the smallest "
        f"rate they certify: {smallest_certified_rate(beliefs, right)}; wrote {out}"
    )
