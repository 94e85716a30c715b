"""Issue 24's fresh testers (tests/human_phrasing/round4): household requests, the dot game, and the
other phrasings of other tasks, written before any fix. The bars are what the fixes reach, not 1.0; a
line still missed is marked open_miss with why, and a marked line that passes must lose its mark.
The floor on these blocks (never below random among the named, no refusal of a named kind) is in
tests/test_grounding_floor.py."""

from __future__ import annotations

import pytest
from human_phrasing.evaluate import HERE, Outcome, by_class, describe_failure, evaluate, score

ROUND4 = HERE / "round4"
# (lines, top-1 bar over the present objects): what the fixes reach on each block
BLOCK_BARS = [((1, 162), 0.97), ((163, 332), 0.97)]
CLASS_BAR = 0.8  # every class of the block, lightness_size and household included


@pytest.fixture(scope="module")
def outcomes() -> list[Outcome]:
    return evaluate(ROUND4)


@pytest.mark.parametrize(("lines", "bar"), BLOCK_BARS)
def test_each_block_reaches_its_bar(outcomes, lines, bar):
    first, last = lines
    present = [o for o in outcomes if first <= o.expression.line <= last and not o.expression.refuse]
    s = score(present)
    failures = "\n".join(describe_failure(o) for o in present if not o.correct)
    assert s.rate >= bar, f"lines {first}-{last}: top-1 {s.correct}/{s.n} = {s.rate:.3f} < {bar}\n{failures}"


def test_every_class_reaches_its_bar(outcomes):
    low = {}
    for cls, group in by_class(outcomes).items():
        if cls != "refuse" and score(group).rate < CLASS_BAR:
            low[cls] = score(group).rate
    assert not low, low


def test_absent_things_are_refused_and_marks_are_current(outcomes):
    fixed = [o for o in outcomes if o.expression.open_miss and o.correct]
    assert not fixed, "now passing, remove open_miss: " + ", ".join(
        f"line {o.expression.line}" for o in fixed
    )
    missed = [o for o in outcomes if not o.correct and not o.expression.open_miss]
    listed = "\n".join(describe_failure(o) for o in missed)
    assert not missed, f"{len(missed)} line(s) missed and not marked open_miss\n{listed}"
