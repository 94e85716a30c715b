"""CLI glue for the simulated benchmarks: a protocol over several seeds, and sweeps of one user setting."""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from rich.console import Console
from rich.table import Table

from seeask.app.bench.provenance import command_line
from seeask.errors import SeeAskError
from seeask.sim.bench.benchmark import run_benchmark, summary_table, write_outputs
from seeask.sim.bench.episode import EpisodeSpec
from seeask.sim.bench.methods import BY_NAME, METHODS, Method
from seeask.sim.bench.metrics import summarise
from seeask.sim.bench.protocol import protocol_episodes
from seeask.sim.bench.seed_ranges import describe, range_of, seeds_of
from seeask.sim.bench.simulated_perception import NOISE_LEVELS
from seeask.sim.bench.strict_json import write_json
from seeask.sim.users.user_pointing import PUBLISHED_ERROR_DEG

# One episode of one method on one idle core, from docs/results/summary.json (1000 episodes x 10 methods in
# 316 s on 2 workers); starting the workers (torch, spaCy, MiniLM) adds about this much per pool
SECONDS_PER_EPISODE_RUN = 0.065
POOL_START_SECONDS = 20.0


def estimate(runs: int, workers: int, pools: int = 1) -> str:
    """A rough duration of ``runs`` episode runs, said before a long benchmark starts."""
    cores = max(1, min(workers, os.cpu_count() or 1))
    seconds = runs * SECONDS_PER_EPISODE_RUN / cores + pools * POOL_START_SECONDS
    rough = f"{seconds / 60:.0f} min" if seconds >= 90 else f"{seconds:.0f} s"
    busy = "longer on a busy machine; Ctrl-C stops it"
    return f"{runs} episode runs, roughly {rough} on {cores} idle cores ({busy})"


def parse_methods(text: str | None) -> list[Method]:
    if not text:
        return list(METHODS)
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in BY_NAME]
    if unknown:
        raise SeeAskError(f"unknown methods {unknown}; choose from {', '.join(BY_NAME)}")
    return [BY_NAME[n] for n in names]


def check_noise(noise: str) -> str:
    if noise not in NOISE_LEVELS:
        raise SeeAskError(f"--noise must be one of {', '.join(NOISE_LEVELS)}, got {noise!r}")
    return noise


def chosen_seeds(seeds: int, seed_range: str, seed: int | None) -> list[int]:
    """``seeds`` seeds: the first of the named range, or consecutive ones from ``seed`` on."""
    if seeds < 1:
        raise SeeAskError(f"--seeds must be at least 1, got {seeds}")
    if seed is not None:
        return list(range(seed, seed + seeds))
    return seeds_of(seed_range, seeds)


def benchmark_specs(
    protocol: str, episodes: int | None, seeds: list[int], kinds: str | None, users: str | None
) -> list[EpisodeSpec]:
    """Episodes of the given seeds (disjoint worlds), in seed order."""
    return [
        spec for s in seeds for spec in protocol_episodes(protocol, s, episodes, _names(kinds), _names(users))
    ]


def range_line(seeds: list[int]) -> str:
    """What the run reports on, said in its output and its summary: the held-out or calibration range."""
    name = range_of(seeds)
    which = f"seeds {seeds[0]}-{seeds[-1]}" if len(seeds) > 1 else f"seed {seeds[0]}"
    if name == "held-out":
        return f"held-out range ({which}; nothing was tuned on these worlds)"
    if name == "calibration":
        return f"calibration range ({which}; the worlds the benchmark was tuned on, not its report)"
    return f"{which}, {name} (calibration {describe('calibration')}, held-out {describe('held-out')})"


def _names(text: str | None) -> list[str] | None:
    return [n.strip() for n in text.split(",") if n.strip()] if text else None


def run_paper(
    protocol: str,
    episodes: int | None,
    seeds: int,
    seed_range: str,
    noise: str,
    user_error: float | None,
    methods: str | None,
    workers: int,
    seed: int | None,
    out: Path,
    console: Console,
    kinds: str | None = None,
    users: str | None = None,
    log: Path | None = None,
    execute: bool = False,
    gesture_error: float = PUBLISHED_ERROR_DEG,
) -> None:
    chosen = parse_methods(methods)
    seed_list = chosen_seeds(seeds, seed_range, seed)
    specs = benchmark_specs(protocol, episodes, seed_list, kinds, users)
    runs = len(specs) * len(chosen)
    console.print(f"reporting the {range_line(seed_list)}")
    console.print(f"{len(specs)} episodes x {len(chosen)} methods: {estimate(runs, workers)}")
    start = time.perf_counter()
    results = run_benchmark(
        specs,
        chosen,
        check_noise(noise),
        user_error,
        workers=workers,
        console=console,
        label=protocol,
        log=log is not None,
        gesture_error=gesture_error,
    )
    elapsed = time.perf_counter() - start
    summaries = [summarise(m.name, results[m.name]) for m in chosen]
    meta = {
        "protocol": protocol,
        "episodes": len(specs),
        "episodes_per_seed": len(specs) // len(seed_list),
        "seeds": seed_list,
        "seed_range": range_of(seed_list),
        "reports": range_line(seed_list),
        "worlds": len({s.world_seed for s in specs}),
        "instruction_kinds": sorted({s.kind for s in specs}),
        "user_profiles": sorted({s.profile for s in specs}),
        "noise": noise,
        "user_error": user_error,
        "user_error_label": "per profile" if user_error is None else f"{user_error:.0%}",
        "gesture_error_deg": gesture_error,
        "max_questions": 5,
        "workers": workers,
        "wall_seconds": round(elapsed, 1),
        "episodes_per_second": round(len(specs) / elapsed, 2),
    }
    console.print(
        summary_table(
            summaries,
            f"protocol '{protocol}', {len(seed_list)} seeds ({range_of(seed_list)}), {len(specs)} episodes, "
            f"noise '{noise}'",
        )
    )
    rate = len(specs) / elapsed
    console.print(f"{len(specs)} episodes x {len(chosen)} methods in {elapsed:.0f} s ({rate:.2f} episodes/s)")
    for path in write_outputs(out, results, summaries, command_line(), meta):
        console.print(f"wrote {path}")
    if log is not None:
        lines = [r.dialogue for rs in results.values() for r in rs if r.dialogue is not None]
        log.parent.mkdir(parents=True, exist_ok=True)
        log.write_text("".join(line + "\n" for line in lines), encoding="utf-8")
        console.print(f"wrote {len(lines)} dialogues to {log}")
    if execute:
        from seeask.app.bench.grasping import report_execution

        report_execution(specs, results, chosen, noise, workers, out, console)


@dataclass(frozen=True)
class SweptSetting:
    """A setting of the simulated users swept one value at a time, everything else as in ``seeask bench``."""

    keyword: str  # how run_benchmark takes it
    values_name: str  # "error rates"
    axis_label: str
    stem: str  # the output files' name
    methods: str  # the methods run by default
    label: Callable[[float], str]


USER_ERROR = SweptSetting(
    "user_error",
    "error rates",
    "users' rate of wrong answers",
    "robustness",
    "Greedy Asking,Open Attr-POMDP,SeeAsk",
    lambda v: f"error {v:.0%}",
)
GESTURE_ERROR = SweptSetting(
    "gesture_error",
    "gesture errors",
    "gesture reading error (degrees, SD per axis)",
    "gestures",
    "SeeAsk,SeeAsk w/o pointing,Open Attr-POMDP",
    lambda v: f"gesture {v:g} deg",
)


def run_setting_sweep(
    setting: SweptSetting,
    values: list[float],
    protocol: str,
    episodes: int | None,
    seeds: int,
    seed: int,
    noise: str,
    methods: str | None,
    workers: int,
    out: Path,
    console: Console,
) -> None:
    """Every value of ``setting`` on the same episodes: a table, JSON and a plot of success and questions."""
    chosen = parse_methods(methods or setting.methods)
    specs = benchmark_specs(protocol, episodes, chosen_seeds(seeds, "calibration", seed), None, None)
    runs = len(values) * len(specs) * len(chosen)
    console.print(
        f"{len(values)} {setting.values_name} x {len(specs)} episodes x {len(chosen)} methods: "
        f"{estimate(runs, workers, pools=len(values))}"
    )
    rows: dict[str, dict[float, dict]] = {m.name: {} for m in chosen}
    for value in values:
        results = run_benchmark(
            specs,
            chosen,
            check_noise(noise),
            workers=workers,
            console=console,
            label=setting.label(value),
            **{setting.keyword: value},
        )
        for m in chosen:
            s = summarise(m.name, results[m.name])
            rows[m.name][value] = {"success": s.success.to_dict(), "questions": s.questions.to_dict()}
    title = f"success % / questions ({seeds} seeds from {seed}, {len(specs)} episodes, noise '{noise}')"
    table = Table(title=title, title_justify="left")
    table.add_column("method")
    for value in values:
        table.add_column(setting.label(value), justify="right")
    lines = [
        "| method | " + " | ".join(f"{setting.label(v)}: success % / questions" for v in values) + " |",
        "|---|" + "---:|" * len(values),
    ]
    for name, by_value in rows.items():
        cells = [
            f"{100 * by_value[v]['success']['mean']:.1f} / {by_value[v]['questions']['mean']:.2f}"
            for v in values
        ]
        table.add_row(name, *cells)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    console.print(table)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{setting.stem}.md", out / f"{setting.stem}.json"]
    paths[0].write_text(
        f"<!-- generated by `{command_line()}` -->\n" + "\n".join(lines) + "\n", encoding="utf-8"
    )
    write_json(
        paths[1],
        {
            "command": command_line(),
            "setting": setting.keyword,
            "noise": noise,
            "seeds": list(range(seed, seed + seeds)),
            "episodes": len(specs),
            "rows": {n: {str(v): r for v, r in by_value.items()} for n, by_value in rows.items()},
        },
    )
    from seeask.sim.bench.plots import plot_against

    paths.append(plot_against(rows, setting.axis_label, out / f"{setting.stem}.png", title))
    console.print("wrote " + ", ".join(str(p) for p in paths))
