"""Free-form answers split into a response and a description (paper, Section IV-C).

"No, the other one to the right." -> response "no", description "the other one to the right".
"yes" / "that's right" / "yep, that one" -> "yes" with no description (pointing words add nothing).
"the red one" -> no response, description "the red one"; to "What colour is it?" the same words give the
option "red". "I'm not sure" -> neither, flagged ``unsure`` so the agent moves on without updating.
Parsing never raises: an answer that yields nothing is returned empty, and the agent decides what to say.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from seeask.errors import InstructionError
from seeask.language.expression import ROW_WORDS, parse_expression
from seeask.vocabulary import REGIONS, canonical_color

UNSURE = re.compile(
    r"\b(not sure|unsure|don'?t know|do not know|dunno|no idea|can'?t tell|cannot tell|can'?t say|"
    r"not certain|hard to say|i forget|no clue|either|whichever|any of them)\b"
)
_YES = (
    r"yes|yeah|yea|yep|yup|ya|y(?=[\s.!]*$)|sure|correct|exactly|indeed|affirmative|right(?=\s*(?:[,.!]|$))|"
    r"true|absolutely|definitely|"
    r"of course|uh-huh|that'?s (it|right|correct|the one|true)|it is|it does|that is|this is it|bingo|ok|okay"
)
_NO = (
    r"no|nope|nah|n(?=[\s.!]*$)|negative|wrong|incorrect|false|not really|not quite|not at all|"
    r"not (that|this) one|not it|not that|not this|that'?s (not|wrong)|that is not|it'?s not|it is not|"
    r"it isn'?t|isn'?t|wrong one|neither"
)
YES_AT_START = re.compile(rf"^(?:{_YES})\b[\s,.!;:-]*")
NO_AT_START = re.compile(rf"^(?:{_NO})\b[\s,.!;:-]*")
FILLER_AT_START = re.compile(
    r"^(?:(?:i mean|i meant|i want|i wanted|i'?d like|give me|it'?s|it is|its|that'?s|that is|"
    r"this is|the one i want is|i said|well|um+|uh+|hmm+|oh|actually|sorry|please|rather|instead|but|and|"
    r"it|one)\b[\s,.!;:-]*)+"
)
POINTING_ONLY = re.compile(
    r"^(?:(?:that|this|the same|it|the one|that'?s the|this'?s the) ?(?:one)?|it is|"
    r"the one you (said|mean|pointed at|pointed to))[\s.!]*$"
)

RELATIVE_PHRASE = re.compile(
    r"(?:(?:to|on|at|in) (?:the |its )?)?\b(?P<word>left|right|front|back|behind|itself|same)\b"
    r"(?: side| hand side)?(?: of)?(?: (?:it|that|this)\b)?(?: one\b)?"
)
HEDGES = re.compile(
    r"[\s,]*\b(?:i'?d say|i think|i guess|i believe|probably|maybe|perhaps|i suppose)\b[\s,]*"
)
RELATIVE_WORDS = {
    "left": "left",
    "right": "right",
    "front": "front",
    "behind": "behind",
    "back": "behind",
    "itself": "itself",
    "same": "itself",
}


@dataclass(frozen=True)
class Answer:
    """A parsed answer. ``response`` is "yes", "no", one of the question's options, or None."""

    text: str
    response: str | None
    description: str | None
    unsure: bool = False

    @property
    def is_empty(self) -> bool:
        return self.response is None and self.description is None and not self.unsure


def parse_answer(text: str, options: Sequence[str] | None = None) -> Answer:
    """Split ``text`` into response and description; ``options`` are the question's answer options."""
    raw = text if isinstance(text, str) else ""
    cleaned = " ".join(raw.lower().replace("’", "'").split()).strip(" .!?")
    if not cleaned:
        return Answer(raw, None, None)
    opens_unsure = UNSURE.match(re.sub(r"^(?:i'?m|i am|i|well|sorry|um+|hmm+)\b\s*", "", cleaned))
    if opens_unsure or (
        UNSURE.search(cleaned) and not NO_AT_START.match(cleaned) and not YES_AT_START.match(cleaned)
    ):
        return Answer(raw, None, None, unsure=True)

    option, option_rest = _option(cleaned, options) if options else (None, cleaned)
    if option is not None:
        # to a question with options, "no, behind it" answers "behind", and "right side" is a place
        response, (_, rest) = option, _yes_no(option_rest.strip(" ,.;:!?-"))
    else:
        response, rest = _yes_no(cleaned)
        if options and response == "yes" and "itself" in options:
            response = "itself"  # "yes, that one" to "where is it relative to the bowl?": the bowl itself
        elif options and response is not None:
            response = None  # a bare yes or no does not answer "what colour?" or "where?"
    description = _description(rest)
    return Answer(raw, response, description)


def _yes_no(text: str) -> tuple[str | None, str]:
    for word, pattern in (("no", NO_AT_START), ("yes", YES_AT_START)):
        m = pattern.match(text)
        if m:
            rest = text[m.end() :]
            # "no, it's red" / "yes it is, the red one": drop the rest of the yes/no itself
            rest = re.sub(
                r"^(?:it'?s not|it is not|it isn'?t|it is|it'?s|that'?s right|that one|this one)\b"
                r"[\s,.!;:-]*",
                "",
                rest,
            )
            return word, rest
    return None, text


def _option(text: str, options: Sequence[str]) -> tuple[str | None, str]:
    """The option the words name, and the words left once it is taken out."""
    words = text.replace(",", " , ").split()
    if all(canonical_color(o) == o for o in options):
        for i, w in enumerate(words):
            color = canonical_color(w.strip(".,!?"))
            if color in options:
                return color, " ".join(words[:i] + words[i + 1 :])
    if set(options) <= set(RELATIVE_WORDS.values()):
        m = RELATIVE_PHRASE.search(text)
        if m and RELATIVE_WORDS[m.group("word")] in options:
            return RELATIVE_WORDS[m.group("word")], text[: m.start()] + text[m.end() :]
    if set(options) <= set(REGIONS):
        region, rest = _region(words)
        if region is not None:
            return region, rest
    return None, text


def _region(words: list[str]) -> tuple[str | None, str]:
    """A grid region named by the words ("front left", "on the left", "in the middle")."""
    spatial = {
        "left": ("col", 0),
        "right": ("col", 2),
        "middle": ("mid", 1),
        "centre": ("mid", 1),
        "center": ("mid", 1),
    } | {w: ("row", r) for w, r in ROW_WORDS.items()}
    found = [(i, spatial[w.strip(".,!?")]) for i, w in enumerate(words) if w.strip(".,!?") in spatial]
    if not found:
        return None, " ".join(words)
    rows = {v for _, (k, v) in found if k == "row"}
    cols = {v for _, (k, v) in found if k == "col"}
    middle = any(k == "mid" for _, (k, _v) in found)
    if len(rows) > 1 or len(cols) > 1:
        return None, " ".join(words)
    row = next(iter(rows), 1 if middle and (cols or not rows) else None)
    col = next(iter(cols), 1 if middle and (rows or not cols) else None)
    for name, (_, covered) in REGIONS.items():
        want = {
            (r, c)
            for r in range(3)
            for c in range(3)
            if (row is None or r == row) and (col is None or c == col)
        }
        if set(covered) == want:
            used = {i for i, _ in found}
            place_words = ("on", "the", "at", "in", "side", "corner", "far", "of", "table", "hand", "part")
            rest = [w for i, w in enumerate(words) if i not in used and w.strip(",") not in place_words]
            return name, " ".join(rest)
    return None, " ".join(words)


def _description(rest: str) -> str | None:
    rest = HEDGES.sub(" ", rest)
    rest = FILLER_AT_START.sub("", rest.strip(" ,.;:!?-")).strip(" ,.;:!?-")
    if not rest or POINTING_ONLY.match(rest):
        return None
    try:
        entity = parse_expression(rest, allow_anaphora=True)
    except InstructionError:
        return None
    if (
        entity.anaphor
        and entity.phrase is None
        and not (entity.colors or entity.locations or entity.relations or entity.superlatives)
    ):
        return None  # "that one": nothing beyond the yes/no
    return rest
