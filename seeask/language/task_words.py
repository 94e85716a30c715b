"""The words of the request around the object phrase, as data: what to do with the object, not which.

"could you please hand me ... for me" is dropped before the scan (``tokens.strip_request``); in a
request of clauses ("go to the kitchen and bring me the mug"), ``clauses.object_span`` keeps the action's
object and reads the verbs and prepositions around it with these tables.
"""

from __future__ import annotations

# the end of a request, after the object ("grab the cup for me", "bring the mug over here")
REQUEST_TAILS = (
    ("for", "me"),
    ("for", "us"),
    ("over", "here"),
    ("for", "me", "please"),
    ("right", "now"),
    ("if", "you", "can"),
    ("if", "you", "could"),
    ("would", "you"),
    ("will", "you"),
    ("could", "you"),
    ("can", "you"),
    ("would", "you", "please"),
)
# the leading request before the object phrase ("could you please hand me ..."), with the hedges said
# before it ("probably the blue one", "I'd say the blue one", "I think ...")
REQUEST_WORDS = frozenset(
    [
        "give",
        "gimme",
        "hand",
        "pass",
        "get",
        "grab",
        "pick",
        "bring",
        "fetch",
        "take",
        "want",
        "need",
        "like",
        "would",
        "could",
        "can",
        "will",
        "please",
        "me",
        "us",
        "i",
        "i'd",
        "i'm",
        "you",
        "robot",
        "hey",
        "ok",
        "okay",
        "up",
        "over",
        "find",
        "show",
        "point",
        "looking",
        "look",
        "for",
        "where",
        "is",
        "which",
        "select",
        "choose",
        "let",
        "have",
        "'d",
        "'m",
        "do",
        "just",
        "kindly",
        "now",
        "u",
        "pls",
        "plz",
        "so",
        "probably",
        "maybe",
        "perhaps",
        "think",
        "say",
        "guess",
        "reckon",
        "suppose",
        "believe",
    ]
)

# -- a request of clauses: the verbs (by lemma) and the words around the action's object ----------------

# verbs of going somewhere: their places are the route ("go to the kitchen", "head upstairs")
MOTION_VERBS = frozenset(
    [
        "go",
        "head",
        "walk",
        "come",
        "run",
        "hurry",
        "pop",
        "nip",
        "step",
        "wander",
        "stroll",
        "drive",
        "travel",
        "climb",
        "swing",
        "stop",
    ]
)
# verbs said of the object, not to the robot: "the mug standing on the tray", "the cup left of the bowl"
STATIVE_VERBS = frozenset(
    [
        "stand",
        "sit",
        "lie",
        "rest",
        "hold",
        "carry",
        "support",
        "touch",
        "face",
        "contain",
        "surround",
        "lean",
        "leave",
        "left",
        "look",
        "seem",
        "be",
    ]
)
# particles of phrasal verbs that the parser may take for a preposition ("switch on the lamp")
PARTICLES = frozenset(["on", "off", "up", "down", "out", "in", "over"])
# nouns of an act given to the object: "give the table a wipe", "give the mug a quick rinse"
ACT_NOUNS = frozenset(
    [
        "wash",
        "rinse",
        "wipe",
        "clean",
        "scrub",
        "dust",
        "polish",
        "look",
        "spin",
        "shake",
        "try",
        "push",
        "pull",
        "squeeze",
        "rub",
        "tap",
        "wipedown",
        "once-over",
        "go",
        "tidy",
    ]
)
# parts of an object that a task is done to: "clean the outside of the jar" is done to the jar
PART_NOUNS = frozenset(
    [
        "outside",
        "inside",
        "exterior",
        "interior",
        "top",
        "bottom",
        "side",
        "sides",
        "front",
        "back",
        "rim",
        "base",
        "surface",
        "underside",
    ]
)
# where the object goes, said of the verb after the object: "to the sink", "back in the cupboard"
DESTINATION_WORDS = frozenset(
    [
        "to",
        "into",
        "onto",
        "towards",
        "toward",
        "back",
        "away",
        "upstairs",
        "downstairs",
        "inside",
        "outside",
        "here",
        "there",
        "home",
        "over",
        "across",
        "aside",
    ]
)
# verbs of placing the object: the last place said of the verb is where it goes ("put it on the tray")
PLACEMENT_VERBS = frozenset(
    [
        "put",
        "place",
        "set",
        "hang",
        "stick",
        "throw",
        "toss",
        "drop",
        "stack",
        "store",
        "return",
        "lay",
        "move",
        "dump",
        "chuck",
        "slide",
    ]
)
# verbs of taking the object from somewhere: its source is where it is now
REMOVAL_VERBS = frozenset(
    [
        "take",
        "get",
        "grab",
        "pick",
        "pull",
        "lift",
        "fetch",
        "bring",
        "remove",
        "collect",
        "retrieve",
        "clear",
        "unhook",
        "unplug",
    ]
)
# "take the mug off the tray" is the mug on the tray; "out of the cup" in it; "from the bench" on it
REMOVAL_SOURCES: dict[tuple[str, ...], str] = {
    ("off", "of"): "on",
    ("off",): "on",
    ("out", "of"): "in",
    ("from",): "on",
}
