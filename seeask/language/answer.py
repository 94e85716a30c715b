"""Free-form answers split into a response and a description (paper, Section IV-C).

"No, the other one to the right." -> response "no", description "the other one to the right".
"yes" / "that's right" / "yep, that one" -> "yes" with no description (pointing words add nothing).
"the red one" -> no response, description "the red one"; to "What colour is it?" the same words give the
option "red". "I'm not sure" -> neither, flagged ``unsure`` so the agent moves on without updating.

People answer with fillers and repairs ("uh, yes", "well... no, the small one", "no no, the left one",
"not quite, further right"): fillers are dropped, a repeated yes or no counts once, and a later "yes" or
"no" replaces an earlier one. "what?", "sorry?", "can you repeat that?" ask for the question again and
are flagged ``clarify``. Negation is kept, never dropped: "it's not blue" is a "no" whose description is
"not blue", and to "What colour is it?" a negated colour ("not the blue one", "anything but blue") is not
the option; it stays in the description, whose grounding rules blue out.
Parsing never raises: an answer that yields nothing is returned empty, and the agent decides what to say.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from seeask.errors import InstructionError
from seeask.language.correction import corrected
from seeask.language.expression import Entity, parse_expression, respelled
from seeask.language.lexicon import EXCEPTIVE_QUANTIFIERS, NEGATIONS, ROW_WORDS
from seeask.vocabulary import REGIONS, canonical_color, ish_hue, shade, split_color_compound

UNSURE = re.compile(
    r"\b(not sure|unsure|don'?t know|do not know|dunno|no idea|can'?t tell|cannot tell|can'?t say|"
    r"not certain|hard to say|i forget|no clue|either|whichever|any of them)\b|^(?:maybe|perhaps|possibly)$"
)
# "but not sure", "though I'm not certain": a hedge after the yes or no, removed from the description
HEDGE_TAIL = re.compile(
    r"(?:\b(?:but|though|although|tho)\b[\s,]*)?(?:\b(?:i'?m|i am)\s+)?"
    + UNSURE.pattern.split("|^")[0]
    + r"(?:\s+(?:though|tho|really))?"
)
# the whole answer asks for the question again
CLARIFY = re.compile(
    r"^(?:what|what\?|what was that|what did you say|what do you mean|what was the question|say what|"
    r"which|which one|which one do you mean|which one is that|sorry|sorry what|pardon|pardon me|"
    r"(?:i )?beg your pardon|excuse me|huh|eh|come again|once more|again|"
    r"(?:can|could|would) you (?:please )?(?:repeat|say) (?:that|it|the question)(?: again)?(?: please)?|"
    r"(?:please )?repeat(?: that| it| the question)?(?: please)?|"
    r"(?:please )?say (?:that|it) again(?: please)?|"
    r"i didn'?t (?:catch|get|hear|understand)(?: that| it| you| the question)?|"
    r"i (?:don'?t|do not) understand(?: the question)?)$"
)
# sounds and hedges that carry no answer ("uh", "well...", "I think"); never "mm-hmm" or "uh-huh"
_FILLER = r"(?:uh+|um+|erm*|er+|ah+|oh+|hmm+|hm+|mm+|well|so|like|actually|sorry|oh wait|wait|okay so|ok so)"
_HEDGE = r"(?:i think|i guess|i believe|i suppose|i'd say|probably|maybe|perhaps|kind of|sort of|kinda|sorta)"
# words that commit to an answer only weakly: "probably", "kind of", "yeah I guess"; alone, a weak yes
WEAK = re.compile(r"\b(?:probably|kind of|sort of|kinda|sorta|i guess|i suppose|more or less)\b")
_BACKCHANNEL = r"(?:uh[ -]?huh|mm[ -]?hmm)\b"  # a yes that starts like a filler
LEAD_FILLER = re.compile(
    rf"^(?:(?!{_BACKCHANNEL})(?:{_FILLER}|{_HEDGE}(?! so\b| not\b))(?![\w'-])[\s,.!;:-]*)+"
)
_END = r"(?=\s*(?:[,.!;:-]|$))"  # the phrase is the whole clause: "right" but not "right side"
_YES_CORE = r"yes|yeah|yea|yep|yup|ya"
_NO_CORE = r"no|nope|nah"
_YES = (
    rf"{_YES_CORE}|y{_END}|sure|correct|exactly|indeed|affirmative|right{_END}|true|absolutely|definitely|"
    r"of course|uh-?huh|uh huh|mm-?hmm|mm hmm|mhm|that'?s (it|right|correct|the one|true)|"
    rf"(?:it is|it does|that is|it'?s|this is)(?: (?:that|this|the) one)?{_END}|this is it|bingo|ok|okay|"
    r"i (?:think|guess|believe|suppose) so"
)
_NO = (
    r"(?:definitely|absolutely|certainly|of course|surely) not|"
    rf"{_NO_CORE}|n{_END}|negative|wrong|incorrect|false|not really|not quite|not at all|"
    rf"not (?:that|this|the same)(?: one)?{_END}|not (?:it|the one){_END}|that'?s wrong|wrong one|neither|"
    r"i (?:don'?t|do not) think so|i (?:guess|think|suppose) not|probably not|nothing like it"
)
YES_AT_START = re.compile(rf"^(?:{_YES})\b[\s,.!;:-]*")
NO_AT_START = re.compile(rf"^(?:{_NO})\b[\s,.!;:-]*")
CORE_AT_START = {"yes": re.compile(rf"^(?:{_YES_CORE})\b"), "no": re.compile(rf"^(?:{_NO_CORE})\b")}
# "it's not blue", "that isn't the one": a "no" whose remaining words are negated, not affirmed
NEGATED_HEAD = re.compile(
    r"^(?:(?:it|that|this)(?:'s| is|s) not|(?:it|that|this) (?:isn'?t|is not)|isn'?t it|isn'?t|it'?s no)\b"
    r"[\s,.!;:-]*"
)
POINTER_AT_START = re.compile(r"^(?:it|that one|this one|that|this|the one)\b[\s,.!;:-]*")
FILLER_AT_START = re.compile(
    r"^(?:(?:i mean|i meant|i want|i wanted|i'?d like|give me|it'?s|it is|its|that'?s|that is|"
    r"this is|the one i want is|i said|well|um+|uh+|hmm+|oh|actually|sorry|please|rather|instead|but|and|"
    r"it|one)\b[\s,.!;:-]*)+"
)
POINTING_ONLY = re.compile(
    r"^(?:(?:that|this|the same|it|the one|that'?s the|this'?s the) ?(?:one)?|it is|"
    r"the one you (said|mean|pointed at|pointed to))[\s.!]*$"
)
# "further right", "a bit more to the left": a correction relative to the object just named
REPAIR = re.compile(
    r"\b(?:a (?:bit|little|tad) |slightly |much )?(?:further|farther|more)"
    r"(?: to(?: the)?| towards(?: the)?)? "
    r"(?P<way>left|right|back|away|behind|forward|forwards|front|closer)\b"
)
REPAIR_PHRASES = {
    "left": "to the left of it",
    "right": "to the right of it",
    "back": "behind it",
    "away": "behind it",
    "behind": "behind it",
    "forward": "in front of it",
    "forwards": "in front of it",
    "front": "in front of it",
    "closer": "in front of it",
}

RELATIVE_PHRASE = re.compile(
    r"(?:(?:to|on|at|in) (?:the |its )?)?\b(?P<word>left|right|front|back|behind|itself|same)\b"
    r"(?: side| hand side)?(?: of)?(?: (?:it|that|this)\b)?(?: one\b)?"
)
HEDGES = re.compile(
    r"[\s,]*\b(?:(?:i think|i guess|i believe|i suppose) so|i'?d say|i think|i guess|i believe|probably|"
    r"maybe|perhaps|i suppose|kind of|sort of|kinda|sorta)\b[\s,]*"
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
# negation scope in an answer: a cue negates the words after it up to the end of its clause
NEGATION_CUES = NEGATIONS | {"neither", "nothing"}
CLAUSE_BREAKS = frozenset([",", ";", "but", "rather", "instead", "just", "only", "and"])


@dataclass(frozen=True)
class Answer:
    """A parsed answer. ``response`` is "yes", "no", one of the question's options, or None.

    ``description`` keeps the answer's own negation ("not blue"); ``clarify`` is True when the user asked
    for the question again ("what?"), ``unsure`` when they cannot say, ``hedged`` when they answer but
    say they are not sure ("I think so but not sure"): a weaker observation than a plain yes.
    """

    text: str
    response: str | None
    description: str | None
    unsure: bool = False
    clarify: bool = False
    hedged: bool = False

    @property
    def is_empty(self) -> bool:
        return self.response is None and self.description is None and not (self.unsure or self.clarify)


def parse_answer(text: str, options: Sequence[str] | None = None) -> Answer:
    """Split ``text`` into response and description; ``options`` are the question's answer options."""
    raw = text if isinstance(text, str) else ""
    cleaned = corrected(_normalise(raw), describes=lambda before: bool(_yes_no(before)[1].strip(" ,.;:!?-")))
    if not cleaned:
        return Answer(raw, None, None)
    if CLARIFY.match(cleaned) or CLARIFY.match(LEAD_FILLER.sub("", cleaned)):
        return Answer(raw, None, None, clarify=True)
    opens_unsure = UNSURE.match(re.sub(r"^(?:i'?m|i am|i|well|sorry|um+|hmm+)\b\s*", "", cleaned))
    if opens_unsure or (
        UNSURE.search(cleaned) and not NO_AT_START.match(cleaned) and not YES_AT_START.match(cleaned)
    ):
        return Answer(raw, None, None, unsure=True)

    response, rest = _yes_no(cleaned)
    weak = WEAK.search(cleaned) is not None and not WEAK.search(_description(rest) or "")
    if response is None and weak and _description(rest) is None:
        response = "yes"  # "probably", "kind of", "I guess": a yes, said weakly
    hedged = response is not None and (bool(UNSURE.search(rest)) or weak)
    if UNSURE.search(rest):  # "i think so but not sure": the yes stands, said with less confidence
        rest = HEDGE_TAIL.sub("", rest)
    if options and response == "yes" and _description(rest) is None:
        # a word that is both a yes and an option ("right" to "where relative to X?") is the option
        option, option_rest = _option(cleaned, options)
        if option is not None and _description(option_rest) is None:
            return Answer(raw, option, None)
    if options:
        # to a question with options, "no, behind it" answers "behind", and "right side" is a place
        option, option_rest = _option(rest, options)
        if option is not None:
            response, rest = option, option_rest
        elif response == "yes" and "itself" in options:
            response = "itself"  # "yes, that one" to "where is it relative to the bowl?": the bowl itself
        else:
            response = None  # a bare yes or no does not answer "what colour?" or "where?"
    return Answer(raw, response, _description(rest), hedged=hedged and response is not None)


def _normalise(raw: str) -> str:
    text = raw.lower().replace("’", "'").replace("…", "...")
    text = re.sub(r"\.{2,}", ", ", text)  # "well... no": a pause, not the end of the answer
    return " ".join(text.split()).strip(" .!?,;:-")


def _yes_no(text: str) -> tuple[str | None, str]:
    """The answer's yes or no and the words after it.

    Fillers between are skipped; "no no" is one no; a later core "yes" or "no" repairs an earlier one
    ("yes... no, the small one"), while a weaker word of the other polarity is content ("no, right").
    """
    response = None
    while True:
        text = LEAD_FILLER.sub("", text)
        head = NEGATED_HEAD.match(text)
        if head:  # "it's not blue": a no, and "not blue" stays in the words
            remainder = text[head.end() :]
            pointer = POINTER_AT_START.match(remainder)
            rest = remainder[pointer.end() :] if pointer else (f"not {remainder}" if remainder else "")
            return "no", rest
        found = [(w, m) for w, p in (("no", NO_AT_START), ("yes", YES_AT_START)) if (m := p.match(text))]
        if not found:
            return response, text
        word, m = found[0]
        if response is not None and word != response and not CORE_AT_START[word].match(text):
            return response, text
        response, text = word, text[m.end() :]
        if (
            text
            and word == "no"
            and "not" in m.group(0).split()
            and not m.group(0).rstrip().endswith(tuple(",.!;:-"))
        ):
            return "no", f"not {text}"  # "definitely not red": the no goes on to negate red
        if text and m.group(0).startswith("neither"):
            return "no", f"neither {text}"  # "neither red nor green": both stay negated, neither is answered


def _negated_tokens(tokens: list[str]) -> list[bool]:
    """For each token, whether a negation cue of its clause precedes it ("not the blue one")."""
    out = []
    negated = False
    quantified = False  # "anything but blue": "but" after "any" excludes
    for i, w in enumerate(tokens):
        if w in CLAUSE_BREAKS and not (w == "but" and quantified):
            negated = quantified = False
            out.append(False)
            continue
        is_cue = (
            w in NEGATION_CUES
            or w.endswith("n't")
            or w in ("isnt", "arent", "doesnt", "dont")
            or w == "but"
            or (w in ("other", "apart") and i + 1 < len(tokens) and tokens[i + 1] in ("than", "from"))
        )
        quantified = quantified or w in EXCEPTIVE_QUANTIFIERS
        negated = negated or is_cue
        out.append(negated)
    return out


def _option(text: str, options: Sequence[str]) -> tuple[str | None, str]:
    """The option the words name outside any negation, and the words left once it is taken out.

    Negated words are hidden from the option finders behind placeholders, then put back into the rest.
    """
    tokens = text.replace(",", " , ").replace(";", " ; ").split()
    negated = _negated_tokens(tokens)
    view = [f"\x00{i}" if neg else w for i, (w, neg) in enumerate(zip(tokens, negated, strict=True))]
    option, rest = _positive_option(" ".join(view), view, options, _landmark_view(text))
    if option is None:
        return None, text
    restored = re.sub(r"\x00(\d+)", lambda m: tokens[int(m.group(1))], rest)
    return option, " ".join(restored.split()).replace(" ,", ",").replace(" ;", ";")


def _positive_option(
    text: str, words: list[str], options: Sequence[str], landmarked: Entity | None
) -> tuple[str | None, str]:
    """The option the words name; ``landmarked`` is the answer's parse when it places the object by a
    named landmark, whose words then answer nothing themselves: "in front of the red bowl" says no colour
    and no side of the table, and "behind the bowl" is no answer to "Where is it relative to the cup?"."""
    if all(canonical_color(o) == o for o in options):
        own = None if landmarked is None else {t.color for t in landmarked.colors if not t.negated}
        for i, w in enumerate(words):
            word = respelled(w.strip(".,!?"))  # "yelow"
            parts = split_color_compound(word) or (word,)  # "lightblue"
            color = canonical_color(parts[-1]) or ish_hue(word)  # "navy", "bluish"
            if color in options and (own is None or color in own):
                if shade(" ".join([*words[i - 1 : i], *parts])) != 0:
                    return color, text  # "navy", "sky blue": the option, and the shade stays said
                return color, " ".join(words[:i] + words[i + 1 :])
    if landmarked is not None:
        return None, text
    if set(options) <= set(RELATIVE_WORDS.values()):
        m = RELATIVE_PHRASE.search(text)
        if m and RELATIVE_WORDS[m.group("word")] in options:
            return RELATIVE_WORDS[m.group("word")], text[: m.start()] + text[m.end() :]
    if set(options) <= set(REGIONS):
        region, rest = _region(words)
        if region is not None:
            return region, rest
    return None, text


def _landmark_view(text: str) -> Entity | None:
    """The parse of an answer that places the object by a landmark it names ("the one behind the bowl",
    "nearest the fork"), else None ("behind it" names no landmark: "it" is the object asked about)."""
    try:
        entity = parse_expression(text, allow_anaphora=True)
    except InstructionError:
        return None
    landmarks = [r.landmark for r in entity.relations] + [
        s.landmark for s in entity.superlatives if s.landmark
    ]
    named = any(lm.phrase is not None or lm.colors for lm in landmarks)
    return entity if named else None


EDGE_WORDS = ("edge", "side", "end")


def _region(words: list[str]) -> tuple[str | None, str]:
    """A grid region named by the words ("front left", "on the left", "in the middle")."""
    spatial = {
        "left": ("col", 0),
        "right": ("col", 2),
        "middle": ("mid", 1),
        "centre": ("mid", 1),
        "center": ("mid", 1),
    } | {w: ("row", r) for w, r in ROW_WORDS.items()}
    place, to_edge = _place_words(words)
    found = [(i, spatial[w]) for i, w in place if w in spatial]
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
            used = {i for i, _ in found} | to_edge
            place_words = ("on", "the", "at", "in", "side", "corner", "far", "of", "table", "hand", "part")
            place_words += EDGE_WORDS  # "near the far edge": no description left
            rest = [w for i, w in enumerate(words) if i not in used and w.strip(",") not in place_words]
            return name, " ".join(rest)
    return None, " ".join(words)


def _place_words(words: list[str]) -> tuple[list[tuple[int, str]], set[int]]:
    """The words that may name a place, as the region reader takes them, and the prepositions that only
    lead to an edge: "near" before "the" or "to" is a preposition ("near the far edge" is at the back,
    not the front; "near the bowl" names a landmark, no row), and "far" before "edge", "side" or "end"
    says the back ("far" elsewhere says nothing of a row: "the far left" is the leftmost)."""
    plain = [w.strip(".,!?") for w in words]
    out, to_edge = [], set()
    for i, w in enumerate(plain):
        after = plain[i + 1] if i + 1 < len(plain) else ""
        if w in ("near", "nearer") and after in ("the", "to", "a"):
            if set(plain[i + 1 : i + 4]) & set(EDGE_WORDS):
                to_edge.add(i)
            continue
        out.append((i, "back" if w == "far" and after in EDGE_WORDS else w))
    return out, to_edge


def _description(rest: str) -> str | None:
    rest = HEDGES.sub(" ", rest)
    rest = FILLER_AT_START.sub("", rest.strip(" ,.;:!?-")).strip(" ,.;:!?-")
    rest = REPAIR.sub(lambda m: REPAIR_PHRASES[m.group("way")], rest)
    rest = re.sub(r"^(left|right)$", r"on the \1", rest)  # "no, right": a side, which a tagger misreads alone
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
