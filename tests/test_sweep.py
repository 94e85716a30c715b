"""Sweeps: a grid run as one Ray task per cell, stored cell by cell, resumed after a stop."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from test_cli import run_main

from seeask.errors import SeeAskError
from seeask.sim.bench import sweep
from seeask.sim.bench.sweep import grid_from_dict, load_grid, run_sweep, start_ray
from seeask.sim.bench.sweep_report import cell_rows, episode_rows, write_report

# the must-show grid: 2 methods x 3 noise levels x 3 user-error rates x 2 seeds, one episode a cell
MUST_SHOW = {
    "protocol": "paper",
    "episodes": 1,
    "grid": {
        "methods": ["SeeAsk", "Greedy Asking"],
        "noise": ["low", "paper", "high"],
        "user_error": [0.0, 0.1, 0.3],
        "seeds": [0, 1],
    },
}


@pytest.fixture(scope="module")
def local_ray():
    """One local Ray for the module, started as the command starts it (its workers stay warm)."""
    pytest.importorskip("ray", reason="Ray is the optional 'cluster' extra; pip install -e '.[cluster]'")
    import ray

    assert start_ray(num_cpus=2)
    yield ray
    ray.shutdown()


def test_stopped_sweep_resumes_without_recomputing_and_matches_an_uninterrupted_run(local_ray, tmp_path):
    grid = grid_from_dict(MUST_SHOW)
    cells = grid.cells()
    assert len(cells) == 36

    whole = run_sweep(grid, tmp_path / "whole", "ray")
    assert len(whole.computed) == 36 and not whole.failed

    stopped = run_sweep(grid, tmp_path / "resumed", "ray", max_cells=13)
    assert len(stopped.computed) == 13 and len(stopped.remaining) == 23
    folder = tmp_path / "resumed" / "cells"
    first = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in folder.glob("*.json")}
    assert len(first) == 13
    # a process killed while writing leaves only its temporary file, which a rerun ignores
    next_cell = sweep.CellStore(tmp_path / "resumed", grid.settings).path(stopped.remaining[0])
    (folder / f".{next_cell.name}.999.tmp").write_text('{"cell": {"meth', encoding="utf-8")

    resumed = run_sweep(grid, tmp_path / "resumed", "ray")
    assert set(resumed.skipped) == set(stopped.computed)
    assert set(resumed.computed) == set(stopped.remaining) and not resumed.failed
    for name, (mtime, content) in first.items():  # the finished cells were not recomputed
        path = folder / name
        assert (path.stat().st_mtime_ns, path.read_bytes()) == (mtime, content)
    assert len(list(folder.glob("*.json"))) == 36

    write_report(whole.records, grid.grid, tmp_path / "whole")
    write_report(resumed.records, grid.grid, tmp_path / "resumed")
    for table in ("sweep.csv", "episodes.csv"):
        assert (tmp_path / "resumed" / table).read_text() == (tmp_path / "whole" / table).read_text()
    rows = (tmp_path / "whole" / "sweep.csv").read_text().splitlines()
    assert len(rows) == 37
    for axis in ("noise", "user_error"):
        assert (tmp_path / "whole" / f"sweep_{axis}.png").stat().st_size > 10_000


def test_ray_and_processes_give_the_same_cells(local_ray, tmp_path):
    grid = grid_from_dict({**MUST_SHOW, "grid": {**MUST_SHOW["grid"], "noise": ["paper"], "seeds": [3]}})
    on_ray = run_sweep(grid, tmp_path / "ray", "ray")
    inline = run_sweep(grid, tmp_path / "inline", "processes", workers=1)
    assert len(on_ray.records) == 6
    assert cell_rows(on_ray.records) == cell_rows(inline.records)
    # a Ray worker runs torch on one thread, this process on several: the information measures may differ
    # in their last bits (summation order), everything a person sees is identical
    for ray_row, inline_row in zip(episode_rows(on_ray.records), episode_rows(inline.records), strict=True):
        floats = [k for k, v in ray_row.items() if isinstance(v, float)]
        assert {k: v for k, v in ray_row.items() if k not in floats} == {
            k: v for k, v in inline_row.items() if k not in floats
        }
        assert [ray_row[k] for k in floats] == pytest.approx([inline_row[k] for k in floats], rel=1e-6)


def test_command_runs_on_ray_stops_at_a_cell_limit_and_resumes(local_ray, tmp_path, monkeypatch, capsys):
    path = tmp_path / "grid.toml"
    path.write_text(
        'episodes = 1\n[grid]\nmethods = ["SeeAsk"]\nnoise = ["none", "high"]\nuser_error = [0.0]\n',
        encoding="utf-8",
    )
    out = tmp_path / "out"
    code, stdout, err = run_main(
        monkeypatch, capsys, "bench", "sweep", "--grid", str(path), "--out", str(out), "--max-cells", "1"
    )
    assert code == 0, err
    assert "1 cells computed" in stdout and "1 left for a rerun" in stdout
    code, stdout, err = run_main(
        monkeypatch, capsys, "bench", "sweep", "--grid", str(path), "--out", str(out)
    )
    assert code == 0, err
    assert "1 cells computed" in stdout and "1 already in" in stdout
    lines = (out / "sweep.csv").read_text().splitlines()
    assert [line.split(",")[1] for line in lines[1:]] == ["none", "high"]
    assert (out / "sweep_noise.png").exists()


def test_cells_of_one_point_share_episodes_and_a_profile_pool_is_one_profile(tmp_path):
    grid = grid_from_dict(
        {"episodes": 2, "grid": {"methods": ["ReCLIP", "SeeAsk"], "profiles": ["terse"], "seeds": [4]}}
    )
    run = run_sweep(grid, tmp_path, "processes", workers=1)
    reclip, seeask = (r["episodes"] for r in run.records)
    same = ("world_seed", "target", "instruction", "profile")
    assert [tuple(e[k] for k in same) for e in reclip] == [tuple(e[k] for k in same) for e in seeask]
    assert {e["profile"] for e in reclip} == {"terse"}
    assert all(e["questions"] == 0 for e in reclip)  # ReCLIP never asks; SeeAsk's own config ran
    assert any(e["questions"] > 0 for e in seeask)


def test_the_gesture_error_is_an_axis_whose_cells_differ_only_in_how_users_read_pointing(tmp_path):
    grid = grid_from_dict(
        {"episodes": 3, "grid": {"methods": ["SeeAsk"], "gesture_error": [0, 15], "seeds": [8]}}
    )
    run = run_sweep(grid, tmp_path, "processes", workers=1)
    exact, loose = (r["episodes"] for r in run.records)
    assert [r["cell"]["gesture_error"] for r in run.records] == [0.0, 15.0]
    same = ("world_seed", "target", "instruction")
    assert [tuple(e[k] for k in same) for e in exact] == [tuple(e[k] for k in same) for e in loose]
    rows = cell_rows(run.records)
    assert [r["gesture_error"] for r in rows] == [0.0, 15.0]
    paths = write_report(run.records, grid.grid, tmp_path)
    assert tmp_path / "sweep_gesture_error.png" in paths


def test_a_failing_cell_is_reported_not_stored_and_retried(tmp_path, monkeypatch):
    grid = grid_from_dict({"episodes": 1, "grid": {"methods": ["ReCLIP", "SeeAsk"], "seeds": [5]}})
    real = sweep.run_episode

    def broken_for_seeask(spec, method, *args, **kwargs):
        if method.name == "SeeAsk":
            raise RuntimeError("the worker ran out of memory")
        return real(spec, method, *args, **kwargs)

    monkeypatch.setattr(sweep, "run_episode", broken_for_seeask)
    run = run_sweep(grid, tmp_path, "processes", workers=1)
    assert [c.method for c in run.computed] == ["ReCLIP"]
    assert [(c.method, why) for c, why in run.failed] == [
        ("SeeAsk", "RuntimeError: the worker ran out of memory")
    ]
    assert len(list((tmp_path / "cells").glob("*.json"))) == 1
    monkeypatch.setattr(sweep, "run_episode", real)
    again = run_sweep(grid, tmp_path, "processes", workers=1)
    assert [c.method for c in again.computed] == ["SeeAsk"] and [c.method for c in again.skipped] == [
        "ReCLIP"
    ]


def test_a_rerun_with_other_settings_is_refused(tmp_path):
    grid = grid_from_dict({"episodes": 1, "grid": {"methods": ["ReCLIP"], "seeds": [6]}})
    run_sweep(grid, tmp_path, "processes", workers=1)
    other = grid_from_dict({"episodes": 2, "grid": {"methods": ["ReCLIP"], "seeds": [6]}})
    with pytest.raises(SeeAskError, match=r"other settings \(episodes"):
        run_sweep(other, tmp_path, "processes", workers=1)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('[grid]\nmethods = ["SeeAsk", "Telepathy"]\n', r"grid\.methods: unknown \['Telepathy'\]"),
        ('[grid]\nmethods = ["SeeAsk"]\nnoise = ["loud"]\n', r"grid\.noise: unknown \['loud'\]"),
        (
            '[grid]\nmethods = ["SeeAsk"]\nuser_error = [0.7]\n',
            r"grid\.user_error: rates must lie in \[0, 0\.5\)",
        ),
        ('[grid]\nmethods = ["SeeAsk", "SeeAsk"]\n', r"grid\.methods: lists a value twice"),
        ('[grid]\nmethods = ["SeeAsk"]\ngesture_error = [-3]\n', r"grid\.gesture_error"),
        ("[grid]\nmethods = []\n", r"grid\.methods"),
        ('[grid]\nmethods = ["SeeAsk"]\nprofiles = ["grumpy"]\n', r"grid\.profiles: unknown \['grumpy'\]"),
        ('[grid]\nmethods = ["SeeAsk"]\nseeds = [-1]\n', r"grid\.seeds"),
        ('[grid]\nmethods = ["SeeAsk"]\ncolour = ["red"]\n', r"grid\.colour is not a setting of a sweep"),
        (
            'episodes = 0\n[grid]\nmethods = ["SeeAsk"]\n',
            r"episodes: Input should be greater than or equal to 1",
        ),
        ('protocol = "hard"\n[grid]\nmethods = ["SeeAsk"]\n', r"protocol: must be one of paper, easy"),
        ('kinds = ["poetic"]\n[grid]\nmethods = ["SeeAsk"]\n', r"kinds: instruction kind 'poetic'"),
        ("episodes = 3\n", r"grid is required"),
        ('[grid\nmethods = ["SeeAsk"]\n', r"is not valid TOML"),
    ],
)
def test_bad_grid_files_are_one_line_errors_naming_the_field(tmp_path, monkeypatch, capsys, text, message):
    path = tmp_path / "sweep.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SeeAskError, match=message):
        load_grid(path)
    code, _, err = run_main(
        monkeypatch, capsys, "bench", "sweep", "--grid", str(path), "--out", str(tmp_path)
    )
    assert code == 2 and err.startswith("error: ") and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "cells").exists()


def test_a_missing_grid_file_is_named(tmp_path, monkeypatch, capsys):
    code, _, err = run_main(monkeypatch, capsys, "bench", "sweep", "--grid", str(tmp_path / "none.toml"))
    assert code == 2 and "none.toml does not exist" in err


def test_a_cell_file_from_elsewhere_is_refused_by_name(tmp_path):
    grid = grid_from_dict({"episodes": 1, "grid": {"methods": ["ReCLIP"], "seeds": [7]}})
    cell = grid.cells()[0]
    path = sweep.CellStore(tmp_path, grid.settings).path(cell)
    path.parent.mkdir(parents=True)
    path.write_text(
        json.dumps({"format": sweep.CELL_FORMAT, "cell": {"method": "SeeAsk"}, "settings": {}}),
        encoding="utf-8",
    )
    with pytest.raises(SeeAskError, match="holds another cell"):
        run_sweep(grid, tmp_path, "processes", workers=1)
    path.write_text("not json", encoding="utf-8")
    with pytest.raises(SeeAskError, match="is not a sweep cell"):
        run_sweep(grid, tmp_path, "processes", workers=1)
    old = {"format": 1, "cell": {**cell.key}, "settings": grid.settings.model_dump(mode="json")}
    path.write_text(json.dumps(old), encoding="utf-8")  # a cell of before the gesture error was an axis
    with pytest.raises(SeeAskError, match="in cell format 1, not 2"):
        run_sweep(grid, tmp_path, "processes", workers=1)


def test_the_example_grid_is_the_documented_36_cells():
    grid = load_grid(Path(__file__).resolve().parent.parent / "examples" / "sweep.toml")
    cells = grid.cells()
    assert len(cells) == 36 and len(set(c.file_name for c in cells)) == 36
    assert {c.method for c in cells} == {"SeeAsk", "Greedy Asking"} and grid.episodes == 10


def test_without_ray_the_command_says_which_extra_to_install(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)  # what `import ray` meets where the extra is absent
    grid = tmp_path / "grid.toml"
    grid.write_text('[grid]\nmethods = ["ReCLIP"]\n', encoding="utf-8")
    code, _, err = run_main(
        monkeypatch, capsys, "bench", "sweep", "--grid", str(grid), "--out", str(tmp_path)
    )
    assert code == 2 and "pip install -e '.[cluster]'" in err and "--backend processes" in err
    assert not (tmp_path / "cells").exists()


def test_compare_backends_refuses_options_it_would_ignore(tmp_path, monkeypatch, capsys):
    grid = tmp_path / "grid.toml"
    grid.write_text('[grid]\nmethods = ["ReCLIP"]\n', encoding="utf-8")
    args = ("bench", "sweep", "--grid", str(grid), "--compare-backends", "--max-cells", "1")
    code, _, err = run_main(monkeypatch, capsys, *args)
    assert code == 2 and "drop --address and --max-cells" in err
