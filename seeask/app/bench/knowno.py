"""`seeask bench knowno`: KnowNo's conformal threshold from the calibration range, kept as data."""

from __future__ import annotations

from pathlib import Path

from rich.console import Console

from seeask.app.bench.dialogues import benchmark_specs, check_noise, estimate
from seeask.app.bench.provenance import command_line
from seeask.sim.bench.benchmark import run_benchmark
from seeask.sim.bench.episode import EpisodeResult
from seeask.sim.bench.knowno import GROUNDING_METHOD, calibration
from seeask.sim.bench.methods import BY_NAME
from seeask.sim.bench.seed_ranges import CALIBRATION
from seeask.sim.bench.strict_json import write_json


def calibration_results(
    method: str,
    protocol: str,
    noise: str,
    workers: int,
    console: Console,
    what: str,
    episodes: int | None = None,
) -> list[EpisodeResult]:
    """One method on every episode of the calibration range (never the held-out), said as ``what``;
    ``episodes``: the first so many of each seed (None: the protocol's all)."""
    specs = benchmark_specs(protocol, episodes, list(CALIBRATION), None, None)
    which = f"seeds {CALIBRATION[0]}-{CALIBRATION[-1]}"
    console.print(f"{what} on the calibration range ({which}): {estimate(len(specs), workers)}")
    results = run_benchmark(
        specs, [BY_NAME[method]], check_noise(noise), workers=workers, console=console, label=what
    )
    return results[method]


def run_knowno(protocol: str, noise: str, workers: int, out: Path, console: Console) -> None:
    """KnowNo's threshold from every episode of the calibration range; written to ``out``."""
    results = calibration_results(GROUNDING_METHOD, protocol, noise, workers, console, "KnowNo calibration")
    report = {"command": command_line(), "protocol": protocol, "noise": noise}
    report.update(calibration(results))
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out, report)
    console.print(
        f"q̂ = {report['q_hat']:.4f}, threshold {report['threshold']:.4f}: the set holds the target in "
        f"{report['coverage_reached']:.1%} of {report['episodes']} calibration episodes; wrote {out}"
    )
