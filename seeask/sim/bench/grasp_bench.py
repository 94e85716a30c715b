"""How often the simulated Panda lifts the right object, per category, with the failures classified.

The dialogue is taken as having chosen right: each trial grasps a true target (every object whose
category repeats in its world, the objects a dialogue is about) from the Scene simulated perception
reports, so the grasp is planned from a jittered box and position as on a robot. ``seeask bench
grasping`` writes the table to docs/grasping.md; ``seeask bench grasp-time`` times single grasps.
"""

from __future__ import annotations

import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from seeask.robot.executor import REASONS
from seeask.sim.arm.grasp import PandaExecutor
from seeask.sim.bench.simulated_perception import perceive
from seeask.sim.world.tabletop import generate_world


def world_trials(world_seed: int, style: str = "easy", noise: str = "paper") -> list[dict]:
    """One grasp of every look-alike target of one world (frames off)."""
    world = generate_world(world_seed, style=style)
    seen = perceive(world, noise, seed=world_seed)
    scene = seen.in_world_ids()  # the arm acts on the world: detections by the objects they are
    rows = []
    with PandaExecutor(world) as executor:
        for target in world.ambiguous_ids:
            if seen.detection_of(target):  # a target perception missed is one no dialogue can choose
                rows.append(_trial(executor, world, scene, target))
    return rows


def _trial(executor: PandaExecutor, world, scene, target: str) -> dict:
    start = time.perf_counter()
    result = executor.execute(scene, target)
    return {
        "world": world.seed,
        "target": target,
        "category": world.objects[world.index(target)].category.name,
        "success": result.success,
        "reason": result.reason,
        "picked_id": result.picked_id,
        "disturbed": len(result.disturbed_ids),
        "lifted_m": round(result.lifted_m, 4),
        "wall_s": round(time.perf_counter() - start, 2),
        "detail": result.detail,
    }


def run_trials(seeds: list[int], style: str, noise: str, workers: int) -> list[dict]:
    if workers <= 1:
        return [row for s in seeds for row in world_trials(s, style, noise)]
    with ProcessPoolExecutor(workers) as pool:
        chunks = pool.map(world_trials, seeds, [style] * len(seeds), [noise] * len(seeds))
        return [row for chunk in chunks for row in chunk]


def markdown_table(rows: list[dict]) -> str:
    """Per category: attempts, lifted, and each failure reason's count; a total row last."""
    failures = [r for r in REASONS if r != "lifted"]
    head = (
        "| category | attempts | lifted | lifted % | "
        + " | ".join(f.replace("_", " ") for f in failures)
        + " |"
    )
    lines = [head, "|" + "---|" * (4 + len(failures))]
    groups = sorted({r["category"] for r in rows})
    for name in [*groups, "all"]:
        chosen = [r for r in rows if name == "all" or r["category"] == name]
        counts = Counter(r["reason"] for r in chosen)
        label = "**all**" if name == "all" else name
        lines.append(
            f"| {label} | {len(chosen)} | {counts['lifted']} | {100 * counts['lifted'] / len(chosen):.0f} | "
            + " | ".join(str(counts[f]) if counts[f] else "" for f in failures)
            + " |"
        )
    return "\n".join(lines)


def summary(rows: list[dict]) -> dict:
    wall = [r["wall_s"] for r in rows if r["reason"] not in ("too_wide",)]
    return {
        "attempts": len(rows),
        "worlds": len({r["world"] for r in rows}),
        "lifted_rate": float(np.mean([r["success"] for r in rows])) if rows else float("nan"),
        "median_wall_s": float(np.median(wall)) if wall else float("nan"),
    }


def time_grasps(seed: int, repeats: int) -> list[tuple[str, str, float, float]]:
    """Wall and CPU time of single grasps, one process, no frames: (target, reason, wall seconds, CPU
    seconds) for the first ``repeats`` look-alike targets, each on a fresh executor, so every time
    includes building and settling the physics table and looking at it, then planning, approach, lift
    and hold. The CPU time is what the grasp costs when the machine is shared; the wall time, what it
    took."""
    world = generate_world(seed)
    seen = perceive(world, "paper", seed=seed)
    scene = seen.in_world_ids()
    out = []
    for target in [t for t in world.ambiguous_ids if seen.detection_of(t)][:repeats]:
        start, cpu = time.perf_counter(), time.process_time()
        with PandaExecutor(world) as executor:
            result = executor.execute(scene, target)
        out.append((target, result.reason, time.perf_counter() - start, time.process_time() - cpu))
    return out


def _execute_episode(job) -> tuple[bool, str]:
    """(lifted, reason) of one episode's final grasp, on the scene the episode perceived."""
    from seeask.sim.bench.episode import perception_of, world_of

    spec, noise, closed, grasped = job  # grasped: the detection chosen
    seen = perception_of(spec, noise, closed)
    if grasped is None or grasped not in seen.truth:
        return False, "nothing grasped"
    with PandaExecutor(world_of(spec)) as executor:
        result = executor.execute(seen.in_world_ids(), seen.truth[grasped] or grasped)
    return result.success, result.reason


def execute_benchmark(specs, results: dict, methods, noise: str, workers: int) -> dict[str, dict]:
    """Execution beside choice success, per method: an episode succeeds in execution when the chosen
    object is the target and the arm lifts it; a neighbour lifted instead is a failure, as on a robot.
    Methods that saw the same perception and chose the same object share one simulated grasp."""
    by_key = {(s.seed, s.index): s for s in specs}
    jobs: dict[tuple, tuple] = {}
    for m in methods:
        for r in results[m.name]:
            spec = by_key[(r.seed, r.index)]
            jobs.setdefault(
                (r.seed, r.index, m.closed_vocabulary, r.grasped_detection),
                (spec, noise, m.closed_vocabulary, r.grasped_detection),
            )
    keys = list(jobs)
    if workers <= 1:
        outcomes = dict(zip(keys, map(_execute_episode, jobs.values()), strict=True))
    else:
        with ProcessPoolExecutor(workers) as pool:
            outcomes = dict(zip(keys, pool.map(_execute_episode, jobs.values(), chunksize=4), strict=True))
    report = {}
    for m in methods:
        rows = results[m.name]
        executed = [outcomes[(r.seed, r.index, m.closed_vocabulary, r.grasped_detection)] for r in rows]
        reasons = Counter(
            reason if r.success else "wrong object chosen"
            for (lifted, reason), r in zip(executed, rows, strict=True)
            if not (lifted and r.success)
        )
        report[m.name] = {
            "episodes": len(rows),
            "choice_success": float(np.mean([r.success for r in rows])),
            "execution_success": float(
                np.mean([lifted and r.success for (lifted, _), r in zip(executed, rows, strict=True)])
            ),
            "lifted_when_right": float(
                np.mean([lifted for (lifted, _), r in zip(executed, rows, strict=True) if r.success])
            )
            if any(r.success for r in rows)
            else float("nan"),
            "failures": dict(reasons),
        }
    return report


def execution_markdown(report: dict[str, dict]) -> str:
    lines = [
        "| method | choice success % | execution success % | lifted when right % | execution failures |",
        "|---|---:|---:|---:|---|",
    ]
    for name, row in report.items():
        failures = ", ".join(
            f"{k.replace('_', ' ')} {v}" for k, v in sorted(row["failures"].items(), key=lambda kv: -kv[1])
        )
        lines.append(
            f"| {name} | {100 * row['choice_success']:.1f} | {100 * row['execution_success']:.1f} | "
            f"{100 * row['lifted_when_right']:.1f} | {failures} |"
        )
    return "\n".join(lines)
