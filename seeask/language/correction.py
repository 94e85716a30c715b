"""Self-corrections: a speaker who corrects themselves means what follows the correction.

"the blue one - no, the red one", "blue, sorry I mean red", "the black, I mean the red marker",
"blue... actually no, red": the words before the last correction are withdrawn, not added as evidence.
A correction marker counts only after a pause (a comma, a dash, a full stop or a question mark), so
"the cup with no lid" keeps its "no", and only after words that describe something, so "no, sorry, the
red one" stays a "no". An instruction that opens with a correction of the robot ("no wait, the left cup")
means what follows it (``withdrawn_opening``).
"""

from __future__ import annotations

import re
from collections.abc import Callable

CORRECTION = re.compile(
    r"(?:\s*(?:,|;|[.?!]|\.{2,}|\s-+|[—–]+)\s*)"
    r"(?:no,?\s+sorry|sorry,?\s+i\s+meant?|i\s+meant?|actually,?\s+no|actually|wait,?\s+no|no,?\s+wait|wait|"
    r"or\s+rather|sorry|no(?:\s+no)*)"
    r"(?=[\s,;:!.-]|$)[\s,;:!.-]*",
    re.IGNORECASE,
)


# a correction that opens an instruction: it withdraws what the robot did or said, not words of this text
OPENING = re.compile(
    r"^\s*(?:no,?\s+wait|wait,?\s+no|wait|no,?\s+sorry|sorry,?\s+i\s+meant?|i\s+meant?|actually,?\s+no|actually|sorry)"
    r"(?:[\s,;:!.-]+)",
    re.IGNORECASE,
)


def withdrawn_opening(text: str) -> str:
    """``text`` without an opening correction marker: "no wait, the left cup" -> "the left cup"."""
    match = OPENING.match(text)
    return text[match.end() :] if match and text[match.end() :].strip(" ,.;:!?-") else text


def corrected(text: str, describes: Callable[[str], bool] | None = None) -> str:
    """``text`` without what its speaker took back; unchanged when there is no self-correction.

    ``describes(before)`` says whether the words before a marker describe something (the default: any
    word); the answer parser passes its own test, so that "uh, no, the red one" keeps its "no".
    """
    return split_correction(text, describes)[1]


def split_correction(text: str, describes: Callable[[str], bool] | None = None) -> tuple[str, str]:
    """(what was taken back, what is meant) at the last self-correction; ("", text) when there is none."""
    describes = describes or (lambda before: bool(re.search(r"[a-z]", before, re.IGNORECASE)))
    for match in reversed(list(CORRECTION.finditer(text))):
        before, after = text[: match.start()], text[match.end() :]
        if after.strip(" ,.;:!?-") and describes(before):
            return before, after
    return "", text
