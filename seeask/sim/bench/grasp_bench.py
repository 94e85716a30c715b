"""How often the simulated Panda lifts the right object cleanly, per category, with the failures classified.

The dialogue is taken as having chosen right: each trial grasps a true target (every object whose
category repeats in its world, the objects a dialogue is about) from the Scene simulated perception
reports, so the grasp is planned from a jittered box on the camera's noisy depth, as on a robot.
"Lifted" counts the target held up whatever else moved; "clean" (a success) also leaves every other
object within 2 cm and 20 degrees of where it stood. ``seeask bench grasping`` writes the table to
docs/grasping.md; ``seeask bench grasp-time`` times single grasps.
"""

from __future__ import annotations

import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from seeask.robot.executor import REASONS
from seeask.sim.arm.grasp import PandaExecutor
from seeask.sim.bench.simulated_perception import perceive
from seeask.sim.world.depth_noise import CONSUMER_DEPTH
from seeask.sim.world.tabletop import generate_world


def world_trials(
    world_seed: int, style: str = "easy", noise: str = "paper", depth_noise: bool = True
) -> list[dict]:
    """One grasp of every look-alike target of one world (frames off), on the camera's noisy depth
    unless ``depth_noise`` is off."""
    world = generate_world(world_seed, style=style)
    seen = perceive(world, noise, seed=world_seed)
    scene = seen.in_world_ids()  # the arm acts on the world: detections by the objects they are
    rows = []
    with PandaExecutor(world, depth_noise=CONSUMER_DEPTH if depth_noise else None) as executor:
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
        "lifted": result.lifted,
        "reason": result.reason,
        "picked_id": result.picked_id,
        "disturbed": len(result.disturbed_ids),
        "disturbed_ids": list(result.disturbed_ids),
        "grasp": result.plan.best.kind if result.plan is not None and result.plan.graspable else None,
        "lifted_m": round(result.lifted_m, 4),
        "wall_s": round(time.perf_counter() - start, 2),
        "detail": result.detail,
    }


def run_trials(
    seeds: list[int], style: str, noise: str, workers: int, depth_noise: bool = True
) -> list[dict]:
    n = len(seeds)
    if workers <= 1:
        return [row for s in seeds for row in world_trials(s, style, noise, depth_noise)]
    with ProcessPoolExecutor(workers) as pool:
        chunks = pool.map(world_trials, seeds, [style] * n, [noise] * n, [depth_noise] * n)
        return [row for chunk in chunks for row in chunk]


def markdown_table(rows: list[dict], group: str = "category", order: tuple[str, ...] | None = None) -> str:
    """Per ``group`` (a row's key: its category, or its kind of shape in ``order``): attempts, lifted,
    clean, the other objects the grasps disturbed, and each failure reason's count; a total row last."""
    failures = [r for r in REASONS if r != "lifted"]
    heading = "shape" if group == "kind" else group
    head = (
        f"| {heading} | attempts | lifted | clean | clean % | objects disturbed | "
        + " | ".join(f.replace("_", " ") for f in failures)
        + " |"
    )
    lines = [head, "|" + "---|" * (6 + len(failures))]
    present = {r[group] for r in rows}
    groups = [k for k in order if k in present] if order is not None else sorted(present)
    for name in [*groups, "all"]:
        chosen = [r for r in rows if name == "all" or r[group] == name]
        counts = Counter(r["reason"] for r in chosen)
        lifted = sum(r["lifted"] for r in chosen)
        moved = sum(r["disturbed"] for r in chosen)
        label = "**all**" if name == "all" else name
        lines.append(
            f"| {label} | {len(chosen)} | {lifted} | {counts['lifted']} | "
            f"{100 * counts['lifted'] / len(chosen):.0f} | {moved or ''} | "
            + " | ".join(str(counts[f]) if counts[f] else "" for f in failures)
            + " |"
        )
    return "\n".join(lines)


def summary(rows: list[dict]) -> dict:
    wall = [r["wall_s"] for r in rows if r["reason"] not in ("too_wide",)]
    return {
        "attempts": len(rows),
        "worlds": len({r["world"] for r in rows}),
        "lifted_rate": float(np.mean([r["lifted"] for r in rows])) if rows else float("nan"),
        "clean_rate": float(np.mean([r["success"] for r in rows])) if rows else float("nan"),
        "objects_disturbed": int(sum(r["disturbed"] for r in rows)),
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


def _execute_episode(job) -> tuple[bool, bool, str]:
    """(lifted, clean, reason) of one episode's final grasp, on the scene the episode perceived."""
    from seeask.sim.bench.episode import perception_of, world_of

    spec, noise, closed, grasped = job  # grasped: the detection chosen
    seen = perception_of(spec, noise, closed)
    if grasped is None or grasped not in seen.truth:
        return False, False, "nothing grasped"
    with PandaExecutor(world_of(spec)) as executor:
        result = executor.execute(seen.in_world_ids(), seen.truth[grasped] or grasped)
    return result.lifted, result.success, result.reason


def execute_benchmark(specs, results: dict, methods, noise: str, workers: int) -> dict[str, dict]:
    """Execution beside choice success, per method: an episode succeeds in execution when the chosen
    object is the target and the arm lifts it cleanly (nothing else moved); "lifted" counts the lift
    whatever moved. A neighbour lifted instead is a failure, as on a robot. Methods that saw the same
    perception and chose the same object share one simulated grasp."""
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
        right = [(lifted, clean) for (lifted, clean, _), r in zip(executed, rows, strict=True) if r.success]
        reasons = Counter(
            reason if r.success else "wrong object chosen"
            for (_, clean, reason), r in zip(executed, rows, strict=True)
            if not (clean and r.success)
        )
        report[m.name] = {
            "episodes": len(rows),
            "choice_success": float(np.mean([r.success for r in rows])),
            "execution_success": float(
                np.mean([clean and r.success for (_, clean, _), r in zip(executed, rows, strict=True)])
            ),
            "lifted_when_right": float(np.mean([lifted for lifted, _ in right])) if right else float("nan"),
            "clean_when_right": float(np.mean([clean for _, clean in right])) if right else float("nan"),
            "failures": dict(reasons),
        }
    return report


def execution_markdown(report: dict[str, dict]) -> str:
    lines = [
        "| method | choice success % | execution success (clean) % | lifted when right % | "
        "clean when right % | execution failures |",
        "|---|---:|---:|---:|---:|---|",
    ]
    for name, row in report.items():
        failures = ", ".join(
            f"{k.replace('_', ' ')} {v}" for k, v in sorted(row["failures"].items(), key=lambda kv: -kv[1])
        )
        lines.append(
            f"| {name} | {100 * row['choice_success']:.1f} | {100 * row['execution_success']:.1f} | "
            f"{100 * row['lifted_when_right']:.1f} | {100 * row['clean_when_right']:.1f} | {failures} |"
        )
    return "\n".join(lines)
