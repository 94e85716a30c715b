"""The benchmark's two seed ranges, written once: the worlds it is tuned on and the worlds it reports.

* ``calibration`` (seeds 0-4): everything chosen by looking at results is chosen here: the severe
  worlds' difficulty (ReCLIP near the paper's 22%), KnowNo's conformal threshold, and every test.
* ``held-out`` (seeds 100-104): frozen; `seeask bench --protocol paper --seeds 5` reports it by
  default. No test and no tuning run touches it: the tests run with NO_HELD_OUT set (tests/conftest.py),
  under which any episode of a held-out seed is refused, and tests/test_seed_ranges.py checks that no
  test or calibration module names it.

Each seed holds worlds of its own (``protocol.WORLDS_PER_SEED_LIMIT``), so the ranges share no world.
"""

from __future__ import annotations

import os

from seeask.errors import SeeAskError

CALIBRATION = range(0, 5)
HELD_OUT = range(100, 105)
RANGES: dict[str, range] = {"held-out": HELD_OUT, "calibration": CALIBRATION}
NO_HELD_OUT = "SEEASK_NO_HELD_OUT"  # set (to anything but empty) where the held-out worlds are off limits


def seeds_of(name: str, count: int) -> list[int]:
    """The first ``count`` seeds of a named range."""
    if name not in RANGES:
        raise SeeAskError(f"--range must be one of {', '.join(RANGES)}, got {name!r}")
    seeds = RANGES[name]
    if not 1 <= count <= len(seeds):
        raise SeeAskError(f"the {name} range has {len(seeds)} seeds ({describe(name)}); asked for {count}")
    return list(seeds[:count])


def describe(name: str) -> str:
    seeds = RANGES[name]
    return f"seeds {seeds[0]}-{seeds[-1]}"


def range_of(seeds: list[int]) -> str:
    """Which range a list of seeds lies in: its name, or 'outside both ranges' / 'mixed'."""
    names = {next((n for n, r in RANGES.items() if s in r), None) for s in seeds}
    if len(names) > 1:
        return "mixed"
    name = names.pop()
    return name if name is not None else "outside both ranges"


def check_allowed(seed: int) -> None:
    """Refuse a held-out seed where NO_HELD_OUT is set (tests, calibration runs)."""
    if seed in HELD_OUT and os.environ.get(NO_HELD_OUT):
        raise SeeAskError(
            f"seed {seed} is in the held-out range ({describe('held-out')}), which no test or tuning run "
            f"may touch ({NO_HELD_OUT} is set); use --range calibration"
        )
