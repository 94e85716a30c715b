"""KnowNo's conformal threshold, calibrated on the calibration worlds (``seed_ranges.CALIBRATION``).

The score of a calibration episode is 1 - b(target), b being SeeAsk's belief after the instruction alone
("SeeAsk w/o interaction" grounds exactly as SeeAsk does and grasps at once, so it gives that belief);
an episode whose target perception missed, or whose instruction grounds to nothing, scores 1. The
threshold 1 - q̂ (``seeask.pomdp.conformal``) makes the prediction set hold the target in COVERAGE of
such episodes. ``seeask bench knowno`` writes it to ``data/knowno.json`` with the command and the
coverage it reached; the KnowNo method (``methods``) reads it from there.
"""

from __future__ import annotations

import json
import math
from functools import lru_cache
from pathlib import Path
from typing import Protocol

import numpy as np

from seeask.errors import SeeAskError
from seeask.pomdp.conformal import conformal_quantile

KNOWNO = "KnowNo"  # the method's name in the tables
COVERAGE = 0.95
DATA = Path(__file__).parent / "data" / "knowno.json"
GROUNDING_METHOD = "SeeAsk w/o interaction"  # SeeAsk's grounding, no questions: the belief scored


class Scored(Protocol):
    """What KnowNo reads of an episode (``episode.EpisodeResult`` has it; the episode module, which runs
    the methods, is not imported here)."""

    seed: int
    first_target_belief: float


def calibration(results: list[Scored], coverage: float = COVERAGE) -> dict:
    """q̂ and the threshold from the calibration episodes, with the coverage and set sizes they give."""
    scores = np.array([1.0 - r.first_target_belief for r in results])
    q_hat = conformal_quantile(scores, coverage)
    return {
        "coverage_target": coverage,
        "episodes": len(results),
        "seeds": sorted({r.seed for r in results}),
        "q_hat": q_hat,
        # rounded down (past float noise): no calibration target drops out of its set
        "threshold": math.floor((1.0 - q_hat) * 1e6 + 1e-6) / 1e6,
        "coverage_reached": float(np.mean(scores <= q_hat)),
    }


@lru_cache(maxsize=1)
def threshold() -> float:
    """The committed threshold 1 - q̂."""
    if not DATA.is_file():
        raise SeeAskError(f"KnowNo's threshold is missing ({DATA}): run `seeask bench knowno --out {DATA}`")
    return float(json.loads(DATA.read_text(encoding="utf-8"))["threshold"])


def coverage(results: list[Scored], at: float | None = None) -> dict:
    """How often the first prediction set held the target in these episodes (the guarantee's check on
    worlds it was not calibrated on), at the committed threshold unless ``at`` is given."""
    level = threshold() if at is None else at
    held = [r.first_target_belief >= level for r in results]
    return {"threshold": level, "episodes": len(held), "coverage": float(np.mean(held)) if held else None}
