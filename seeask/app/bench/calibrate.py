"""`seeask bench calibrate`: the observation models fitted to SeeAsk's logged calibration dialogues.

SeeAsk runs the calibration episodes with dialogue logs (``seeask.dialogue/1``, as ``seeask bench --log``
writes them); ``seeask.sim.bench.fit_observations`` fits the user's error rates from those logs and the
truth they carry, and the fit is written as data (``seeask/pomdp/data/observation_models.json``).
"""

from __future__ import annotations

from pathlib import Path

from rich.console import Console

from seeask.app.bench.dialogues import benchmark_specs, check_noise, estimate
from seeask.app.bench.provenance import command_line
from seeask.dialogue_log import DialogueRecord
from seeask.sim.bench.benchmark import run_benchmark
from seeask.sim.bench.fit_observations import check_calibration_seeds, fit
from seeask.sim.bench.methods import BY_NAME
from seeask.sim.bench.strict_json import write_json

METHOD = "SeeAsk"


def run_calibrate(
    seeds: list[int],
    episodes: int | None,
    protocol: str,
    noise: str,
    workers: int,
    out: Path,
    console: Console,
) -> dict:
    """Fit the observation models on SeeAsk's dialogues of ``seeds`` (calibration range only)."""
    seeds = check_calibration_seeds(seeds)
    specs = benchmark_specs(protocol, episodes, seeds, None, None)
    which = ", ".join(map(str, seeds))
    console.print(f"observation-model fit on seeds {which}: {estimate(len(specs), workers)}")
    results = run_benchmark(
        specs, [BY_NAME[METHOD]], check_noise(noise), workers=workers, console=console, label="fit", log=True
    )[METHOD]
    records = [DialogueRecord.model_validate_json(r.dialogue) for r in results if r.dialogue]
    report = {
        "command": command_line(),
        "protocol": protocol,
        "noise": noise,
        "seeds": seeds,
        "episodes": len(results),
        **fit(records),
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out, report)
    said = ", ".join(
        f"{name} {r['rate']:.3f} [{r['interval'][0]:.3f}, {r['interval'][1]:.3f}] (n {r['n']})"
        for name, r in ((n, report[n]) for n in ("user_error", "pointing"))
        if r["rate"] is not None
    )
    console.print(f"{said}; wrote {out}")
    return report
