"""Shared fixtures: the bundled example scenes, loaded once per test session."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
from hypothesis import settings

import seeask
from seeask.sim.bench.seed_ranges import NO_HELD_OUT

# no test touches the benchmark's held-out worlds (seeask.sim.bench.seed_ranges); child processes inherit it
os.environ[NO_HELD_OUT] = "1"

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.json"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

# CI explores the same examples on every run, so a landing never hangs on a lucky draw; locally each
# run draws new ones (`--hypothesis-seed` reproduces a failure).
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture(scope="session")
def three_cups() -> seeask.Scene:
    return seeask.Scene.load(ROOT / "examples" / "three_cups.json")


@pytest.fixture(scope="session")
def example_scenes() -> dict[str, seeask.Scene]:
    return {path.stem: seeask.Scene.load(path) for path in EXAMPLES}
