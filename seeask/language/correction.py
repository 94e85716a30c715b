"""Self-corrections: a speaker who corrects themselves means what follows the correction.

"the blue one - no, the red one", "blue, sorry I mean red", "the black, I mean the red marker",
"blue... actually no, red": the words before the last correction are withdrawn, not added as evidence.
A correction marker counts only after a pause (a comma, a dash, a full stop or a question mark), so
"the cup with no lid" keeps its "no", and only after words that describe something, so "no, sorry, the
red one" stays a "no".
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


def corrected(text: str, describes: Callable[[str], bool] | None = None) -> str:
    """``text`` without what its speaker took back; unchanged when there is no self-correction.

    ``describes(before)`` says whether the words before a marker describe something (the default: any
    word); the answer parser passes its own test, so that "uh, no, the red one" keeps its "no".
    """
    describes = describes or (lambda before: bool(re.search(r"[a-z]", before, re.IGNORECASE)))
    for match in reversed(list(CORRECTION.finditer(text))):
        before, after = text[: match.start()], text[match.end() :]
        if after.strip(" ,.;:!?-") and describes(before):
            return after
    return text
