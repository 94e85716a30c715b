"""Counts behind the prose of docs/results.md: how each method fails, and where two methods part.

Per method: failures, and of them those that reached the question cap, that ended right after a
pointing gesture, and whose instruction grounded to nothing; the users' answers it could not use;
failures per user profile; the mean number of questions over the episodes it grounded; success by how
many objects the bare category name fits, and by instruction kind. Per other method: the episodes only
the reference method got right, and those only the other one did.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np

from seeask.sim.bench.episode import EpisodeResult

NOT_GROUNDED = "instruction not grounded"


def method_breakdown(results: Sequence[EpisodeResult], max_questions: int) -> dict:
    failed = [r for r in results if not r.success]
    grounded = [r for r in results if not (r.failure or "").startswith(NOT_GROUNDED)]
    return {
        "episodes": len(results),
        "failures": len(failed),
        "at_question_cap": sum(r.questions >= max_questions for r in failed),
        "after_pointing": sum(bool(r.question_types) and r.question_types[-1] == "point" for r in failed),
        "not_grounded": sum((r.failure or "").startswith(NOT_GROUNDED) for r in failed),
        "unusable_answers": sum(r.unusable_answers for r in results),
        "failures_by_profile": dict(Counter(r.profile for r in failed).most_common()),
        "grounded": len(grounded),
        "questions_when_grounded": float(np.mean([r.questions for r in grounded])) if grounded else None,
        "success_by_fitting": _rates(results, lambda r: str(r.fitting_objects)),
        "success_by_kind": _rates(results, lambda r: r.kind),
        "episodes_by_fitting": dict(sorted(Counter(str(r.fitting_objects) for r in results).items())),
    }


def _rates(results: Sequence[EpisodeResult], key) -> dict[str, float]:
    groups: dict[str, list[bool]] = {}
    for r in results:
        groups.setdefault(key(r), []).append(r.success)
    return {k: float(np.mean(v)) for k, v in sorted(groups.items())}


def discordant(reference: Sequence[EpisodeResult], other: Sequence[EpisodeResult]) -> dict[str, int]:
    """Episodes only ``reference`` got right, and those only ``other`` did (paired by episode)."""
    theirs = {(r.seed, r.index): r.success for r in other}
    pairs = [(r.success, theirs[(r.seed, r.index)]) for r in reference if (r.seed, r.index) in theirs]
    return {
        "only_reference": sum(a and not b for a, b in pairs),
        "only_other": sum(b and not a for a, b in pairs),
    }


def breakdown(results: dict[str, list[EpisodeResult]], reference: str, max_questions: int) -> dict:
    report = {"methods": {name: method_breakdown(rs, max_questions) for name, rs in results.items()}}
    if reference in results:
        report["discordant"] = {
            name: discordant(results[reference], rs) for name, rs in results.items() if name != reference
        }
    return report
