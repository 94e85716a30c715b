"""`seeask bench` and its subcommands: what each benchmark takes; ``seeask.app.bench`` runs them."""

from __future__ import annotations

import json
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer

from seeask.app.commands.bench_calibrate import bench_calibrate
from seeask.app.commands.bench_grasping import GRASP_COMMANDS
from seeask.app.commands.bench_options import Noise, Protocol, Workers
from seeask.app.commands.console import console, err_console
from seeask.errors import SeeAskError

bench_app = typer.Typer(
    no_args_is_help=True, help="Benchmarks; each prints a table and can write it to docs."
)
for _name, _command in GRASP_COMMANDS.items():
    bench_app.command(_name)(_command)
bench_app.command("calibrate")(bench_calibrate)


@bench_app.callback(invoke_without_command=True)
def bench(
    ctx: typer.Context,
    protocol: Annotated[
        str,
        typer.Option(help="Episode protocol: 'paper' (severe ambiguity, 50 worlds a seed) or 'easy'."),
    ] = "paper",
    episodes: Annotated[
        int | None, typer.Option(help="Episodes per seed (default: the protocol's 200).")
    ] = None,
    seeds: Annotated[
        int,
        typer.Option(help="Independent seeds (disjoint worlds): the first of --range, or from --seed on."),
    ] = 1,
    seed_range: Annotated[
        str,
        typer.Option(
            "--range",
            help="Seeds to run: 'held-out' (100-104, the reported worlds) or 'calibration' (0-4, tuned on).",
        ),
    ] = "held-out",
    kinds: Annotated[
        str | None, typer.Option(help="Comma-separated instruction kinds (default: self,relational).")
    ] = None,
    users: Annotated[
        str | None,
        typer.Option(
            help="Comma-separated user profiles (default: the 10 people-like ones); 'literal': old users."
        ),
    ] = None,
    noise: Noise = "paper",
    user_error: Annotated[
        float | None, typer.Option(help="Every user's rate of wrong answers (default: per profile).")
    ] = None,
    gesture_error: Annotated[
        float | None,
        typer.Option(
            help="Users' error reading a pointing gesture, degrees (0: exact; default: the published 3)."
        ),
    ] = None,
    methods: Annotated[str | None, typer.Option(help="Comma-separated method names (default: all).")] = None,
    workers: Workers = 2,
    seed: Annotated[
        int | None, typer.Option(help="First seed, instead of --range (the output says which range).")
    ] = None,
    out: Annotated[Path, typer.Option(help="Folder for CSV, JSON, Markdown and plots.")] = Path("bench-out"),
    log: Annotated[
        Path | None, typer.Option(help="Also write every dialogue here as JSONL (docs/sessions.md).")
    ] = None,
    execute: Annotated[
        bool, typer.Option("--execute", help="Also grasp each final choice with the simulated Panda.")
    ] = False,
    render: Annotated[
        bool,
        typer.Option("--render-docs", help="Then render docs/results.md and the README from templates."),
    ] = False,
) -> None:
    """Run every method on identical simulated episodes; print the table, write CSV, JSON and plots."""
    if ctx.invoked_subcommand is not None:
        return
    if episodes is not None and episodes < 1:
        raise SeeAskError("--episodes must be at least 1")
    from seeask.app.bench.dialogues import run_paper
    from seeask.sim.users.user_pointing import PUBLISHED_ERROR_DEG

    with _stopped_by_ctrl_c():
        run_paper(
            protocol,
            episodes,
            seeds,
            seed_range,
            noise,
            user_error,
            methods,
            workers,
            seed,
            out,
            console,
            kinds,
            users,
            log,
            execute,
            _gesture_errors(
                [PUBLISHED_ERROR_DEG if gesture_error is None else gesture_error], "--gesture-error"
            )[0],
        )
    if render:
        bench_render_docs()


@bench_app.command("render-docs")
def bench_render_docs(
    docs: Annotated[Path, typer.Option(help="The docs folder (templates/ inside it).")] = Path("docs"),
    readme: Annotated[Path, typer.Option(help="The README whose marked regions are rendered.")] = Path(
        "README.md"
    ),
    check: Annotated[bool, typer.Option("--check", help="Only say which files would change.")] = False,
) -> None:
    """Render docs/results.md and the README's result paragraphs from templates and the runs' JSON."""
    from seeask.app.bench.docs_render import render_docs

    changed = render_docs(docs, readme, write=not check)
    for path in changed:
        console.print(f"{'differs' if check else 'rendered'}: {path}")
    if check and changed:
        raise SeeAskError(f"{len(changed)} file(s) disagree with their runs: seeask bench render-docs")
    if not changed:
        console.print("the docs already agree with the runs")


@bench_app.command("knowno")
def bench_knowno(
    out: Annotated[Path, typer.Option(help="Where to write the threshold (JSON).")] = Path(
        "bench-out/knowno.json"
    ),
    protocol: Protocol = "paper",
    noise: Noise = "paper",
    workers: Workers = 2,
) -> None:
    """Calibrate KnowNo's conformal threshold on the calibration range (seeds 0-4, never the held-out)."""
    from seeask.app.bench.knowno import run_knowno

    with _stopped_by_ctrl_c():
        run_knowno(protocol, noise, workers, out, console)


@bench_app.command("risk")
def bench_risk(
    out: Annotated[Path, typer.Option(help="Where to write the calibration dialogues (JSON).")] = Path(
        "bench-out/stop_risk.json"
    ),
    protocol: Protocol = "paper",
    noise: Noise = "paper",
    workers: Workers = 2,
    episodes: Annotated[
        int | None, typer.Option(min=1, help="The first so many episodes of each seed (default: all).")
    ] = None,
) -> None:
    """SeeAsk's dialogues on the calibration range, which `--risk` is calibrated on (never the held-out)."""
    from seeask.app.bench.risk import run_risk

    with _stopped_by_ctrl_c():
        run_risk(protocol, noise, workers, out, console, episodes)


@bench_app.command("robustness")
def bench_robustness(
    rates: Annotated[str, typer.Option(help="Comma-separated user error rates.")] = "0,0.05,0.1,0.2",
    protocol: Protocol = "paper",
    episodes: int = 200,
    seeds: Annotated[int, typer.Option(help="Independent seeds (disjoint worlds), from --seed on.")] = 1,
    noise: str = "paper",
    methods: Annotated[str | None, typer.Option(help="Comma-separated method names.")] = None,
    workers: int = 2,
    seed: int = 0,
    out: Path = Path("bench-out"),
) -> None:
    """Success and questions of the asking methods as users err more often."""
    from seeask.app.bench.dialogues import USER_ERROR, run_setting_sweep

    values = _floats(rates, "--rates")
    if any(not 0 <= r < 0.5 for r in values):
        raise SeeAskError("--rates must lie in [0, 0.5)")
    with _stopped_by_ctrl_c():
        run_setting_sweep(
            USER_ERROR, values, protocol, episodes, seeds, seed, noise, methods, workers, out, console
        )


@bench_app.command("gestures")
def bench_gestures(
    errors: Annotated[
        str, typer.Option(help="Comma-separated gesture reading errors, degrees.")
    ] = "0,2,4,6,8,10,15",
    protocol: Protocol = "paper",
    episodes: Annotated[
        int | None, typer.Option(help="Episodes per seed (default: the protocol's 200).")
    ] = None,
    seeds: Annotated[int, typer.Option(help="Independent seeds (disjoint worlds), from --seed on.")] = 1,
    noise: str = "paper",
    methods: Annotated[str | None, typer.Option(help="Comma-separated method names.")] = None,
    workers: int = 2,
    seed: int = 0,
    out: Path = Path("bench-out"),
) -> None:
    """Success and questions as users read the robot's pointing less exactly (gestures.md, .json, .png)."""
    from seeask.app.bench.dialogues import GESTURE_ERROR, run_setting_sweep

    with _stopped_by_ctrl_c():
        run_setting_sweep(
            GESTURE_ERROR,
            _gesture_errors(_floats(errors, "--errors"), "--errors"),
            protocol,
            episodes,
            seeds,
            seed,
            noise,
            methods,
            workers,
            out,
            console,
        )


@bench_app.command("sessions")
def bench_sessions(
    dialogues: Annotated[int, typer.Option(help="Simulated dialogues per store.")] = 20,
    data_dir: Annotated[Path, typer.Option(help="Scratch folder for the SQLite store.")] = Path(
        "bench-out/sessions-store"
    ),
    out: Annotated[Path | None, typer.Option(help="Write the Markdown report here.")] = None,
) -> None:
    """What sessions as data cost: store I/O per turn (memory, SQLite) and a rebuild from the transcript."""
    import shutil

    from seeask.app.bench.sessions import run_sessions_benchmark

    if dialogues < 1:
        raise SeeAskError("--dialogues must be at least 1")
    shutil.rmtree(data_dir, ignore_errors=True)
    report = run_sessions_benchmark(dialogues, data_dir, console)
    console.print(report, markup=False, highlight=False)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(report + "\n", encoding="utf-8")
        console.print(f"wrote {out}")


@bench_app.command("perception")
def bench_perception(
    worlds: Annotated[int, typer.Option(min=1, help="Rendered worlds to score.")] = 20,
    style: Annotated[str, typer.Option(help="World style: easy or severe.")] = "easy",
    time_it: Annotated[bool, typer.Option("--time", help="Also time one 640x480 frame.")] = False,
    confusions: Annotated[
        Path | None,
        typer.Option(help="Instead, measure what the detector mistakes each category for; write JSON here."),
    ] = None,
    any_object: Annotated[
        Path | None,
        typer.Option(
            help="Instead, 'any object' recall of Perceiver.perceive with depth on catalogue and "
            "random_urdfs worlds; write JSON here (tables beside it, .md)."
        ),
    ] = None,
    depth: Annotated[
        str, typer.Option(help="With --any-object: the depth given, noisy, exact or none.")
    ] = "noisy",
    seed: int = 0,
) -> None:
    """The packaged detector and pixel colours on rendered worlds: recall, precision, colour top-1."""
    if any_object is not None:
        from seeask.app.bench.any_object import write_any_object

        write_any_object(range(seed, seed + worlds), depth, any_object, console)
        return
    if confusions is not None:
        from seeask.app.bench.perception import write_confusions

        write_confusions(range(seed, seed + worlds), style, confusions, console)
        return
    from seeask.sim.bench.perception_bench import (
        colour_markdown,
        evaluate,
        markdown,
        perception_seconds,
        photo_colours,
    )
    from seeask.sim.world.tabletop import WORLD_STYLES

    if style not in WORLD_STYLES:
        raise SeeAskError(f"--style must be one of {', '.join(WORLD_STYLES)}, got {style!r}")
    console.print(markdown(evaluate(range(seed, seed + worlds), style=style)), markup=False)
    photos, skipped = photo_colours()
    console.print("\nColour on real photos (hand-labelled objects):\n", markup=False)
    console.print(colour_markdown(photos), markup=False)
    if skipped:
        console.print(f"skipped (package not installed): {', '.join(skipped)}", markup=False)
    if time_it:
        t = perception_seconds()
        console.print(
            f"perception of a 640x480 frame, median of 5: {t['total']:.3f} s (detection "
            f"{t['detection']:.3f} s, colours of its {t['objects']} objects {t['colours']:.3f} s)"
        )


@bench_app.command("noise")
def bench_noise(
    worlds: Annotated[int, typer.Option(min=1, help="Seeded worlds, from 0 on (three draws each).")] = 150,
    style: Annotated[str, typer.Option(help="World style: easy or severe.")] = "severe",
    noise: Annotated[str, typer.Option(help="Perception noise: low, paper or high.")] = "paper",
    out: Annotated[Path, typer.Option(help="Folder for noise.json, noise.md, reliability.png.")] = Path(
        "bench-out/noise"
    ),
) -> None:
    """Simulated perception: top-1, the reliability diagram and ECE of its confidences, kept truths."""
    from seeask.app.bench.dialogues import check_noise
    from seeask.app.bench.perception import write_noise_report
    from seeask.sim.world.tabletop import WORLD_STYLES

    if style not in WORLD_STYLES:
        raise SeeAskError(f"--style must be one of {', '.join(WORLD_STYLES)}, got {style!r}")
    if check_noise(noise) == "none":
        raise SeeAskError("--noise none has no errors to calibrate against; choose low, paper or high")
    write_noise_report(worlds, style, noise, out, console)


@bench_app.command("photos")
def bench_photos(
    split: Annotated[str, typer.Option(help="Part of the labelled photos: report, tune or all.")] = "report",
    results: Annotated[
        Path | None, typer.Option(help="Score this results file (scripts/tabletop_results.py) instead.")
    ] = None,
    depth: Annotated[bool, typer.Option(help="Give perception each photo's depth, where it has one.")] = True,
    save: Annotated[Path | None, typer.Option(help="Write this checkout's results here.")] = None,
    against: Annotated[
        Path | None, typer.Option(help="Compare with these results (before a change), paired by photo.")
    ] = None,
    views: Annotated[
        bool, typer.Option(help="Also close-ups and panoramas made from the tuning photos.")
    ] = False,
    out: Annotated[Path | None, typer.Option(help="Write the scores here as JSON.")] = None,
) -> None:
    """Perception on the hand-labelled tabletop photos: class-agnostic recall and precision at IoU 0.5,
    COCO-style AP, colour top-1; photos with depth and RGB-only photos apart."""
    from seeask.perception.tabletop import tabletop
    from seeask.sim.bench.photo_bench import (
        compare,
        comparison_markdown,
        derived_views,
        load_results,
        markdown,
        perceive_photos,
        save_results,
        score,
    )

    if split not in ("report", "tune", "all"):
        raise SeeAskError(f"--split must be report, tune or all, got {split!r}")
    photos = list(tabletop(None if split == "all" else split))
    if results is not None:
        found = load_results(results)
    else:
        found = perceive_photos(photos, use_depth=depth)
        if save is not None:
            save_results(found, save, f"seeask bench photos --split {split}{'' if depth else ' --no-depth'}")
    scores = score(photos, found)
    console.print(markdown(scores), markup=False)
    if against is not None:
        comparison = compare(photos, load_results(against), found)
        scores["compared_with"] = {"results": str(against), **comparison}
        console.print("\n" + comparison_markdown(comparison), markup=False)
    if views:
        scores["tuning_views"] = derived_views(list(tabletop("tune")))
        console.print(
            "\nViews made from the tuning photos: " + json.dumps(scores["tuning_views"]), markup=False
        )
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(scores, indent=1) + "\n", encoding="utf-8")
        console.print(f"wrote {out}")


@bench_app.command("colour-words")
def bench_colour_words(
    out: Annotated[Path, typer.Option(help="Markdown report (a JSON of every reading beside it).")] = Path(
        "bench-out/colour-words.md"
    ),
) -> None:
    """Whether the agent reads the users' colour words (XKCD survey names) as the colour they name."""
    from seeask.app.bench.provenance import command_line
    from seeask.sim.bench.colour_words import markdown, read_words, to_json
    from seeask.sim.bench.strict_json import write_json

    readings = read_words()
    report = markdown(readings, command_line())
    console.print(report, markup=False, highlight=False)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(report, encoding="utf-8")
    write_json(out.with_suffix(".json"), to_json(readings, command_line()))
    console.print(f"wrote {out} and {out.with_suffix('.json')}")


@bench_app.command("planner")
def bench_planner(
    sizes: Annotated[str, typer.Option(help="Comma-separated object counts.")] = "5,10,20,30,50",
    decisions: Annotated[int, typer.Option(help="Timed decisions per size (median reported).")] = 20,
    exact_sizes: Annotated[
        str, typer.Option(help="Sizes at which beam search is compared to exact.")
    ] = "4,6,8,10",
    seed: int = 0,
    out: Annotated[Path, typer.Option(help="Write the Markdown report here.")] = Path("bench-out/planner.md"),
) -> None:
    """Median decision time of the depth-3 planner, and beam search against exact search (the defaults
    are the sizes of docs/planner-table.md)."""
    from seeask.app.bench.planner import run_planner_benchmark

    with _stopped_by_ctrl_c():
        report = run_planner_benchmark(_int_list(sizes), decisions, _int_list(exact_sizes), seed, console)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(report, encoding="utf-8")
    console.print(f"wrote {out}")


@contextmanager
def _stopped_by_ctrl_c():
    """Ctrl-C ends a benchmark with one line and exit status 130 (the shell's code for SIGINT), not
    click's "Aborted!"; the worker pool has been shut down by then (seeask.sim.bench.benchmark)."""
    try:
        yield
    except KeyboardInterrupt:
        err_console.print("interrupted: no results written", highlight=False, markup=False)
        raise typer.Exit(130) from None


@bench_app.command("sweep")
def bench_sweep(
    grid: Annotated[Path, typer.Option(help="Sweep TOML: settings and a [grid] of axes (docs/sweeps.md).")],
    out: Annotated[Path, typer.Option(help="Folder for cells/, sweep.csv, episodes.csv, plots.")] = Path(
        "sweep-out"
    ),
    backend: Annotated[str, typer.Option(help="'ray' (one task per cell) or 'processes'.")] = "ray",
    address: Annotated[
        str | None, typer.Option(help="Join the Ray cluster at this address (default: start a local Ray).")
    ] = None,
    workers: Annotated[
        int | None, typer.Option(help="CPUs of the local Ray, or processes (default: the cores).")
    ] = None,
    max_cells: Annotated[
        int | None, typer.Option(help="Stop after this many new cells (a rerun resumes).")
    ] = None,
    compare_backends: Annotated[
        bool, typer.Option(help="Time the grid afresh on local Ray and on processes; write backends.md.")
    ] = False,
) -> None:
    """A grid of methods x noise x user error x profiles x seeds, one Ray task per cell; resumable."""
    from seeask.app.bench.sweep import compare_backends as compare
    from seeask.app.bench.sweep import run_sweep_command

    if workers is not None and workers < 1:
        raise SeeAskError(f"--workers must be at least 1, got {workers}")
    if compare_backends:
        if address is not None or max_cells is not None:
            raise SeeAskError(
                "--compare-backends runs the whole grid locally: drop --address and --max-cells"
            )
        compare(grid, out, workers, console)
    else:
        run_sweep_command(grid, out, backend, address, workers, max_cells, console)


def _floats(text: str, option: str) -> list[float]:
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise SeeAskError(f"{option} must be comma-separated numbers, got {text!r}") from None
    if not values:
        raise SeeAskError(f"{option} needs at least one number")
    return values


def _gesture_errors(values: list[float], option: str) -> list[float]:
    if any(not 0 <= v <= 90 for v in values):
        raise SeeAskError(f"{option} must lie in [0, 90] degrees, got {', '.join(f'{v:g}' for v in values)}")
    return values


def _int_list(text: str) -> list[int]:
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise SeeAskError(f"expected comma-separated integers, got {text!r}") from None
    if not values or min(values) < 1:
        raise SeeAskError(f"expected positive integers, got {text!r}")
    return values
