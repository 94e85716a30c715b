"""The words and phrases of referring expressions, as data the construction rules of seeask.language read.

A new phrasing is a new row here, not new code: "perched on" is one more entry of STACKING_PHRASES,
"alongside of" one more entry of PROXIMITY_PHRASES. Phrases are tuples of lower-case tokens as spaCy
splits them; a rule matches the longest phrase that starts at the cursor.
"""

from __future__ import annotations

from itertools import product

from seeask.vocabulary import HOUSEHOLD_OBJECTS, canonical_color

# -- nouns that are not object kinds ---------------------------------------------------------------

# colour words that also name things on a table: a colour only when a noun follows ("the orange cup")
NOUN_COLORS = frozenset(w for w in HOUSEHOLD_OBJECTS if canonical_color(w) is not None)
GENERIC_NOUNS = frozenset(
    [
        "one",
        "ones",
        "thing",
        "things",
        "object",
        "objects",
        "item",
        "items",
        "something",
        "anything",
        "stuff",
        "piece",
        "bit",
        "nothing",
    ]
)
TABLE_WORDS = frozenset(
    [
        "table",
        "desk",
        "surface",
        "workspace",
        "counter",
        "picture",
        "image",
        "scene",
        "photo",
        "view",
        "frame",
    ]
)

# who a viewer word stands for: the person speaking, or the robot spoken to (see Frame in entity)
SPEAKER_WORDS = frozenset(["me", "my", "myself", "us", "our", "i"])
LISTENER_WORDS = frozenset(["you", "your", "yourself", "robot"])
VIEWER_WORDS = SPEAKER_WORDS | LISTENER_WORDS
# possessives name a viewer only before a place noun ("your side"); "my mobile" is just the mobile
POSSESSIVES = frozenset(["my", "your", "our"])
PLACE_NOUNS = frozenset(["side", "end", "edge", "half", "part"])

OTHER_WORDS = frozenset(["other", "another", "different", "else"])
NEGATIONS = frozenset(["not", "n't", "never", "no", "nor", "neither", "non", "without", "except"])
# "but" excludes after one of these ("anything but the blue one", "any marker but the red one")
EXCEPTIVE_QUANTIFIERS = frozenset(["any", "anything", "everything", "all", "anyone", "whatever", "whichever"])
NEGATION_PHRASES = frozenset(
    [("other", "than"), ("anything", "but"), ("everything", "but"), ("except", "for")]
)
# words and phrases that carry nothing about the object, wherever they stand ("the cup pls", "i guess");
# "s" is what is left of "thats", and a hedged place says the place all the same ("somewhere in the
# middle-ish", "roughly on the left")
FILLER_WORDS = frozenset(
    """please pls plz thanks thx u ya kindly kinda sorta s somewhere roughly approximately about ish -ish
    basically vaguely""".split()  # noqa: SIM905 - a table of words, read as words
)
HEDGE_PHRASES = frozenset(
    [
        ("i", "guess"),
        ("i", "think"),
        ("i", "suppose"),
        ("i", "believe"),
        ("i", "mean"),
        ("kind", "of"),
        ("sort", "of"),
        ("more", "or", "less"),
        ("give", "or", "take"),
    ]
)
DISJUNCTIONS = frozenset(["or"])
DETERMINERS = frozenset(["the", "a", "an", "its", "this", "that", "these", "those", "my", "your", "our"])

# "the middle one of the three (cups)": a count of the candidates adds nothing but is not the object
COUNTS = {"two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10}
COUNT_WORDS = frozenset(COUNTS) | {"both", "all"}

# -- locations on the table ------------------------------------------------------------------------

# location word -> (rows, cols) of the 3x3 grid it names; rows back->front, columns left->right.
# ``None`` leaves that axis free; "middle" is resolved against what else is said (see _location_term).
ROW_WORDS = {
    "front": 2,
    "bottom": 2,
    "lower": 2,
    "near": 2,
    "nearer": 2,
    "back": 0,
    "rear": 0,
    "top": 0,
    "upper": 0,
    "higher": 0,
    "behind": 0,
}
COL_WORDS = {"left": 0, "right": 2}
MIDDLE_WORDS = frozenset(["middle", "center", "centre", "central"])
CORNER_WORDS = frozenset(["corner", "corners"])
# what objects are piled in: "the notebook at the bottom of the pile" is a place, not a landmark
PILE_WORDS = frozenset(["pile", "stack", "heap"])
DIRECTION_WORDS = frozenset(ROW_WORDS) | frozenset(COL_WORDS) | MIDDLE_WORDS | {"far", "halfway", "midway"}
# "closer to the top", "more to the left", "nearer the bottom": a comparative before a direction says
# that direction, ranked among the objects named (the upper of the pens), as "the upper pen" does
COMPARATIVE_WORDS = frozenset(["closer", "nearer", "more"])
# what a direction word is written together with ("lefthand", "topleft"), split before reading
DIRECTION_COMPOUND_TAILS = DIRECTION_WORDS | {"hand", "side", "ish"}
# words that may sit inside a location phrase without changing it ("on the far left hand side of")
LOCATION_FILLER = frozenset(
    [
        "the",
        "a",
        "an",
        "on",
        "at",
        "in",
        "to",
        "of",
        "side",
        "sides",
        "hand",
        "end",
        "edge",
        "part",
        "very",
        "far",
        "my",
        "your",
        "our",
        "half",
        "area",
        "towards",
        "toward",
        "over",
        "row",
        "rows",
        "column",
        "columns",
    ]
)
# "halfway back", "halfway across": the middle along the axis the other word names
HALFWAY_WORDS = frozenset(["halfway", "midway"])

# -- ranking words ---------------------------------------------------------------------------------

# superlative word -> (measure, sign): the object with the largest sign * measure is meant
SUPERLATIVES: dict[str, tuple[str, int]] = {
    "leftmost": ("x", -1),
    "rightmost": ("x", +1),
    "frontmost": ("y", -1),
    "backmost": ("y", +1),
    "rearmost": ("y", +1),
    "topmost": ("y", +1),
    "uppermost": ("y", +1),
    "bottommost": ("y", -1),
    "lowermost": ("y", -1),
    "highest": ("y", +1),
    "lowest": ("y", -1),
    "biggest": ("area", +1),
    "largest": ("area", +1),
    "big": ("area", +1),
    "large": ("area", +1),
    "bigger": ("area", +1),
    "larger": ("area", +1),
    "huge": ("area", +1),
    "smallest": ("area", -1),
    "small": ("area", -1),
    "little": ("area", -1),
    "tiny": ("area", -1),
    "smaller": ("area", -1),
    "tallest": ("height", +1),
    "tall": ("height", +1),
    "taller": ("height", +1),
    "shortest": ("height", -1),
    "short": ("height", -1),
    "shorter": ("height", -1),
    # lightness among the named kind: "the lighter blue mug", "the darker one", "the palest bowl"
    "lighter": ("light", +1),
    "lightest": ("light", +1),
    "paler": ("light", +1),
    "palest": ("light", +1),
    "darker": ("light", -1),
    "darkest": ("light", -1),
    "deeper": ("light", -1),
    "deepest": ("light", -1),
    # size and lightness are scales: tiny, small, medium, large, huge; black ... white (issue 24)
    **dict.fromkeys(["tiniest", "teeny", "teensy", "wee", "minuscule", "littlest", "smallish"], ("area", -1)),
    **dict.fromkeys(["giant", "enormous", "massive", "biggish", "largish", "hugest"], ("area", +1)),
    **dict.fromkeys(["medium", "midsize", "midsized"], ("area", 0)),  # the one in the middle
    "blackest": ("light", -1),
    "whitest": ("light", +1),
}
# sizes as places on the scale tiny, small, medium, large, huge: the share of the range at their end
SIZE_SCALE = {
    **dict.fromkeys(
        ["tiny", "teeny", "teensy", "wee", "minuscule", "huge", "giant", "enormous", "massive"], 0.2
    ),
    **dict.fromkeys(
        ["small", "little", "smallish", "big", "large", "biggish", "largish", "tall", "short"], 0.5
    ),
}
# what a size word is said with: "medium-sized", "large-ish", "mid-size"; "middle-sized" is medium
SIZE_SUFFIXES = frozenset(["-", "sized", "size", "ish"])
MIDDLE_SIZE_WORDS = frozenset(["mid", "middle", "average", "normal", "regular"])
# lightness said without a hue: "the dark one", "a light dot", "the pale mug"
LIGHTNESS_WORDS = {"dark": -1, "darkish": -1, "light": +1, "lightish": +1, "pale": +1, "palish": +1}
# "almost black", "nearly white", "off-white": a grey one step from the end of the lightness scale
APPROXIMATE_WORDS = frozenset(["almost", "nearly", "off", "not-quite"])
# degrees that add nothing before a comparative, a lightness or a colour: "slightly darker", "a bit
# bigger", "almost black", "mid grey"
DEGREE_PHRASES = frozenset(
    [
        ("slightly",),
        ("somewhat",),
        ("much",),
        ("way",),
        ("almost",),
        ("nearly",),
        ("mostly",),
        ("mid",),
        ("a", "bit"),
        ("a", "little"),
        ("a", "tad"),
        ("a", "touch"),
    ]
)
EXTREME_WORDS = frozenset(["furthest", "farthest", "most", "extreme", "further", "farther"])
CLOSEST_WORDS = frozenset(["closest", "nearest"])
# a direction word -> the measure and sign that "furthest <direction>" ranks by
DIRECTION_MEASURE: dict[str, tuple[str, int]] = {
    "left": ("x", -1),
    "right": ("x", +1),
    "front": ("y", -1),
    "bottom": ("y", -1),
    "lower": ("y", -1),
    "near": ("y", -1),
    "back": ("y", +1),
    "rear": ("y", +1),
    "top": ("y", +1),
    "upper": ("y", +1),
    "higher": ("y", +1),
    "behind": ("y", +1),
    "far": ("y", +1),
}
ORDINALS = {
    "first": 1,
    "1st": 1,
    "second": 2,
    "2nd": 2,
    "third": 3,
    "3rd": 3,
    "fourth": 4,
    "4th": 4,
    "fifth": 5,
    "5th": 5,
    "sixth": 6,
    "6th": 6,
    "last": -1,
}

# the edge of the table: "the cup nearest the edge", "the bowl farthest from the edge of the table" rank by
# the distance to it, nearest (-1) or farthest (+1), and may name a side ("nearest the front edge")
EDGE_WORDS = frozenset(["edge", "edges"])
EDGE_SUPERLATIVES: dict[tuple[str, ...], int] = {
    **{(w,): -1 for w in CLOSEST_WORDS},
    **{(w, "to"): -1 for w in CLOSEST_WORDS},
    **{(w, "from"): +1 for w in ("farthest", "furthest")},
    **{(w, "away", "from"): +1 for w in ("farthest", "furthest")},
}
# "the mug at the edge of the table", "the cup by the edge": said as a place, of the one nearest the edge
# (farthest from it: "the plate away from the edge"); a named side is a location ("at the left edge")
EDGE_PLACES: dict[tuple[str, ...], int] = {
    ("at",): -1,
    ("on",): -1,
    ("by",): -1,
    ("along",): -1,
    ("near",): -1,
    ("near", "to"): -1,
    ("next", "to"): -1,
    ("close", "to"): -1,
    ("closer", "to"): -1,
    ("right", "at"): -1,
    ("right", "by"): -1,
    ("right", "on"): -1,
    ("away", "from"): +1,
    ("far", "from"): +1,
    ("far", "away", "from"): +1,
}

# -- relations between two objects -----------------------------------------------------------------

# relation kinds the grounder knows: the four directions (vocabulary.RELATIONS), proximity, distance,
# stacking (x on y / x under y), "between" two landmarks, and "among" a group
_SIDE_PREFIXES = ((), ("to", "the"), ("on", "the"), ("at", "the"), ("to",), ("on",), ("towards", "the"))
_SIDE_SUFFIXES = (("of",), ("from",), ("side", "of"), ("hand", "side", "of"), ("-", "hand", "side", "of"))
SIDE_PHRASES = {
    (*pre, side, *suf): side for pre, side, suf in product(_SIDE_PREFIXES, ("left", "right"), _SIDE_SUFFIXES)
}
DIRECTION_PHRASES = {
    ("in", "front", "of"): "front",
    ("in", "the", "front", "of"): "front",
    ("before",): "front",
    ("below",): "front",
    ("behind",): "behind",
    ("above",): "behind",
    ("beyond",): "behind",
    ("in", "back", "of"): "behind",
    ("at", "the", "back", "of"): "behind",
    ("back", "of"): "behind",
}
PROXIMITY_PHRASES = {
    ("next", "to"): "near",
    ("right", "next", "to"): "near",
    ("just", "next", "to"): "near",
    ("close", "to"): "near",
    ("closer", "to"): "near",
    ("right", "by"): "near",
    ("adjacent", "to"): "near",
    ("near", "to"): "near",
    ("near",): "near",
    ("nearby",): "near",
    ("beside",): "near",
    ("besides",): "near",
    ("by",): "near",
    ("by", "the", "side", "of"): "near",
    ("alongside",): "near",
    ("around",): "near",
    ("touching",): "near",
    ("far", "from"): "far",
    ("farther", "away", "from"): "far",
    ("further", "away", "from"): "far",
    ("far", "away", "from"): "far",
    ("away", "from"): "far",
    ("distant", "from"): "far",
    ("between",): "between",
    ("in", "between"): "between",
    ("among",): "among",
    ("amongst",): "among",
    ("amid",): "among",
    ("amidst",): "among",
    ("surrounded", "by"): "among",
    ("in", "the", "middle", "of"): "among",  # "the cup in the middle of the bowls"
}
_RESTING = (
    "lying",
    "sitting",
    "resting",
    "standing",
    "placed",
    "put",
    "stacked",
    "kept",
    "set",
    "perched",
    "that's",
)
STACKING_PHRASES = {
    ("on", "top", "of"): "on",
    ("on", "top", "of", "the"): "on",
    ("on",): "on",
    ("onto",): "on",
    ("upon",): "on",
    ("atop",): "on",
    ("in",): "on",
    ("inside",): "on",
    ("inside", "of"): "on",
    ("within",): "on",
    **{(verb, prep): "on" for verb in _RESTING for prep in ("on", "in", "atop", "upon", "inside")},
    **{(verb, "on", "top", "of"): "on" for verb in _RESTING},
    # "beneath": the landmark on x where the landmark rests on something, else below it in the image
    # "the can at the bottom of the bowl", "the cup at the top of the shelf": in or on it
    ("at", "the", "bottom", "of"): "on",
    ("in", "the", "bottom", "of"): "on",
    ("at", "the", "top", "of"): "on",
    ("under",): "beneath",
    ("underneath",): "beneath",
    ("beneath",): "beneath",
    ("holding",): "under",
    ("supporting",): "under",
    ("carrying",): "under",
    **{(verb, prep): "beneath" for verb in _RESTING for prep in ("under", "underneath", "beneath")},
}
# relations that hold with nothing at all: "the cup by itself", "the lonely apple" are near nothing else
# on the table, "the empty plate" is under nothing
RELATED_TO_NOTHING: dict[tuple[str, ...], str] = {
    ("by", "itself"): "near",
    ("all", "by", "itself"): "near",
    ("on", "its", "own"): "near",
    ("all", "on", "its", "own"): "near",
    ("on", "its", "lonesome"): "near",
    ("alone",): "near",
    ("all", "alone"): "near",
    ("lonely",): "near",
    ("lonesome",): "near",
    ("lone",): "near",
    ("isolated",): "near",
    ("solitary",): "near",
    ("apart", "from", "the", "others"): "near",
    ("away", "from", "the", "others"): "near",
    ("away", "from", "everything"): "near",
    ("away", "from", "everything", "else"): "near",
    ("with", "nothing", "near", "it"): "near",
    ("with", "nothing", "around", "it"): "near",
    ("with", "nothing", "next", "to", "it"): "near",
    ("empty",): "under",
}
# relations said by their opposite: "the fork off the tray" is the fork that is not on the tray
OPPOSITE_STACKING_PHRASES = {
    ("off",): "on",
    ("off", "of"): "on",
    ("outside",): "on",
    ("outside", "of"): "on",
    ("not", "on"): "on",
}
# "the book with the cup on top": the relation word comes first and the tail closes the landmark
WITH_PHRASES = {("with",): "under", ("that", "has"): "under", ("which", "has"): "under", ("having",): "under"}
# "the plate the bottle is standing on", "the bowl that the apple is in": the preposition stranded at the end
STRANDED_ENDS = frozenset([("on",), ("in",), ("inside",), ("upon",), ("on", "top"), ("on", "top", "of")])
BE_WORDS = frozenset(["is", "'s", "s", "are", "was", "sits", "stands", "lies", "rests"])
# "the cup with the bowls", "in with the bowls": with a group, no tail: among them where they are in view;
# a part otherwise ("the box with the handles"), which grounding then leaves alone
WITH_GROUP_PHRASES = frozenset([("with",), ("in", "with"), ("together", "with"), ("along", "with")])
# "the tray with no mug on it", "the book with nothing on top": the relation negated
WITH_NEGATIONS = frozenset(["no", "nothing", "not"])
WITH_TAILS = (
    ("on", "top", "of", "it"),
    ("on", "its", "top"),
    ("on", "top"),
    ("on", "it"),
    ("in", "it"),
    ("inside",),
    ("inside", "it"),
    ("on",),
)
RELATION_PHRASES: dict[tuple[str, ...], str] = {
    **SIDE_PHRASES,
    **DIRECTION_PHRASES,
    **PROXIMITY_PHRASES,
    **STACKING_PHRASES,
    **OPPOSITE_STACKING_PHRASES,
}
# relation phrases that refer to the object under discussion without naming it: "to its left"
ANAPHORIC_RELATIONS: dict[tuple[str, ...], str] = {
    (*pre, "its", side, *suf): side
    for pre, side, suf in product((("to",), ("on",), ("at",)), ("left", "right"), ((), ("side",)))
}
# one-word relations that also read as a location or a verb particle, so a landmark must follow them
NEEDS_LANDMARK = frozenset(["on", "in", "by", "around", "near", "before", "below", "above", "within"])

# words of two readings: the workspace or a comparative, or the name of a household object ("the table"
# beside a side table, "the lighter" beside a lighter); the scene at hand decides (grounding's ``nouns``)
TWO_READINGS = TABLE_WORDS | frozenset(w for w in SUPERLATIVES if w in HOUSEHOLD_OBJECTS)
