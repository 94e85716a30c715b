"""Shared fixtures: the bundled example scenes, loaded once per test session."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

import seeask

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.json"))
sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture(scope="session")
def three_cups() -> seeask.Scene:
    return seeask.Scene.load(ROOT / "examples" / "three_cups.json")


@pytest.fixture(scope="session")
def example_scenes() -> dict[str, seeask.Scene]:
    return {path.stem: seeask.Scene.load(path) for path in EXAMPLES}
