"""The benchmark is tuned on one seed range and reported on another that no test or tuning touches."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest
from test_cli import run_main

from seeask.errors import SeeAskError
from seeask.sim.bench import seed_ranges
from seeask.sim.bench.protocol import WORLDS_PER_SEED_LIMIT, protocol_episodes

ROOT = Path(__file__).resolve().parent.parent
# code that tunes on results
CALIBRATING = (
    "seeask/sim/bench/knowno.py",
    "seeask/app/bench/knowno.py",
    "seeask/app/bench/risk.py",
    "seeask/sim/bench/fit_observations.py",
    "seeask/app/bench/calibrate.py",
)


def test_the_ranges_are_frozen_and_disjoint():
    assert range(0, 5) == seed_ranges.CALIBRATION and range(100, 105) == seed_ranges.HELD_OUT
    worlds = {
        name: {s * WORLDS_PER_SEED_LIMIT + w for s in r for w in range(WORLDS_PER_SEED_LIMIT)}
        for name, r in seed_ranges.RANGES.items()
    }
    assert not worlds["held-out"] & worlds["calibration"]


def test_the_test_session_refuses_every_held_out_episode():
    assert os.environ.get(seed_ranges.NO_HELD_OUT)  # set by conftest.py for every test and its children
    for seed in seed_ranges.HELD_OUT:
        with pytest.raises(SeeAskError, match="held-out range"):
            protocol_episodes("paper", seed, 1)
    assert protocol_episodes("paper", seed_ranges.CALIBRATION[-1], 1)


def test_the_benchmark_reports_the_held_out_range_unless_told_otherwise(monkeypatch, capsys, tmp_path):
    code, _, err = run_main(monkeypatch, capsys, "bench", "--episodes", "1", "--out", str(tmp_path))
    assert code == 2 and "seed 100 is in the held-out range" in err  # the default, refused in a test
    code, _, err = run_main(monkeypatch, capsys, "bench", "--range", "held-out", "--seeds", "6")
    assert code == 2 and "the held-out range has 5 seeds" in err


def test_the_observation_models_are_never_fitted_on_the_held_out_range(monkeypatch, capsys, tmp_path):
    out = tmp_path / "models.json"
    code, _, err = run_main(
        monkeypatch, capsys, "bench", "calibrate", "--seeds", "100-104", "--out", str(out)
    )
    assert code == 2 and "calibration range (seeds 0-4) only; got 100, 101" in err and not out.exists()


def test_no_test_or_calibration_code_names_the_held_out_range():
    """Nothing but this file and the one that defines it names the held-out seeds or their worlds."""
    named = re.compile(
        r"(?<!NO_)HELD_OUT|[\"']held-out[\"']"  # the range by name
        r"|\b10[0-4]_?\d{3}\b"  # one of its worlds (seed * 1000 + w)
        r"|seed=10[0-4]\b|\"--seed\", \"10[0-4]\"|protocol_episodes\([^)]*\b10[0-4]\b|range\(100, 105\)"
    )
    files = [*sorted((ROOT / "tests").rglob("*.py")), *(ROOT / f for f in CALIBRATING)]
    offenders = [
        f"{path.relative_to(ROOT)}: {line.strip()}"
        for path in files
        if path.name != Path(__file__).name
        for line in path.read_text(encoding="utf-8").splitlines()
        if named.search(line) and "calibration" not in line
    ]
    assert not offenders, offenders
