"""The closed word lists SeeAsk reasons with: colours, and the household object names.

The 13 colours are the categorical space of the colour concept (paper, Section IV-A). Synonyms fold onto
them so "grey", "navy" and "crimson" are understood; any other colour a person writes ("dark blue",
"silver-grey", "clear") is kept as written and read onto the 13 by ``color_weights`` when a question
needs one of them. The household names are the open-vocabulary
detector's default query list and the reference SeeAsk compares an instruction against to tell "the
stapler" (a known thing absent from this table) from "the cup" (a thing on it).

The lists themselves are package data, ``seeask/vocabulary.toml``, read once at import; this module
names them and holds the functions that read colour phrases.
"""

import re
import sys
from importlib.resources import files

import numpy as np

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

_DATA = tomllib.loads(files("seeask").joinpath("vocabulary.toml").read_text(encoding="utf-8"))

COLORS: tuple[str, ...] = tuple(_DATA["colors"])
# sRGB prototypes of the colours: what the renderer paints and how similar two colours look
COLOR_RGB: dict[str, tuple[int, int, int]] = {c: tuple(rgb) for c, rgb in _DATA["colors"].items()}
COLOR_SYNONYMS: dict[str, str] = _DATA["color_synonyms"]


def canonical_color(word: str) -> str | None:
    """The colour of COLORS that ``word`` names, or None when it names no colour."""
    word = word.lower().strip()
    if word in COLORS:
        return word
    return COLOR_SYNONYMS.get(word)


# Appearance words that name no hue, and the colours of COLORS a person would pick for them when asked
# "What colour is it?"; () for none in particular (a multicoloured object is every colour at once).
APPEARANCE_COLORS: dict[str, tuple[str, ...]] = {w: tuple(c) for w, c in _DATA["appearance_colors"].items()}
# appearance words people use for the same look -> the first of its group ("see-through" -> "clear")
_APPEARANCE_OF = {"".join(w.split()): group[0] for group in _DATA["appearance"]["groups"] for w in group}


def appearance(phrase: str) -> str | None:
    """The appearance a word or two name ("see-through" -> "clear"), or None."""
    return _APPEARANCE_OF.get("".join(phrase.lower().replace("-", " ").split()))


# How much lighter (+) or darker (-) than its hue a word makes a colour: "light blue", "sky blue", "navy".
SHADES: dict[str, float] = _DATA["shades"]
SHADED_COLORS: dict[str, float] = _DATA["shaded_colors"]
_SHADE_WORDS = frozenset(SHADES) | frozenset(_DATA["color_phrase"]["other_shade_words"])
_COLOR_JOINERS = frozenset(_DATA["color_phrase"]["joiners"])
SHADE_SHIFT = 0.25  # share of a fully light (dark) colour's weight that goes to white (black)
GRAY_SHADE_SHIFT = 0.5  # grey is a point of the lightness scale itself: "dark grey" is half black
# how light each colour's prototype looks, its luma in [0, 1]: black 0.10, grey 0.50, white 0.94; the
# lightness scale people read without a hue (black, dark grey, grey, light grey, white)
COLOR_LIGHTNESS = np.array([(0.2126 * r + 0.7152 * g + 0.0722 * b) / 255 for r, g, b in COLOR_RGB.values()])


def lightness(weights: dict[str, float]) -> float:
    """How light a colour named by its weights on COLORS looks ("dark grey" 0.30, "light grey" 0.72)."""
    total = sum(weights.values())
    return sum(w * COLOR_LIGHTNESS[COLORS.index(c)] for c, w in weights.items()) / total if total else 0.5


def shade(text: str) -> float:
    """Lightness of a colour phrase in [-1, 1]: "light blue" +1, "navy" and "dark blue" -1, "blue" 0."""
    words = text.lower().replace("-", " ").split()
    return float(np.clip(sum(SHADES.get(w, SHADED_COLORS.get(w, 0.0)) for w in words), -1.0, 1.0))


def shaded(weights: dict[str, float], lightness: float) -> dict[str, float]:
    """Colour weights moved towards white (lightness > 0) or black (< 0), so a light blue object is
    told from a navy one on the 13 colours; white and black are not shaded, and grey is moved half way
    ("dark grey" is half grey, half black), so black, dark grey, grey, light grey and white keep their
    order of lightness."""
    if lightness == 0 or not weights or set(weights) <= {"white", "black"}:
        return weights
    gray = set(weights) <= {"white", "black", "gray"}
    tone = "white" if lightness > 0 else "black"
    share = (GRAY_SHADE_SHIFT if gray else SHADE_SHIFT) * abs(lightness)
    out = {c: w * (1.0 - share) for c, w in weights.items()}
    out[tone] = out.get(tone, 0.0) + share
    return out


def color_weights(name: str) -> dict[str, float]:
    """The colours of COLORS a colour phrase names, with weights summing to 1; {} when it names none.

    "dark blue" -> mostly blue, some black (``shaded``), "silver-grey" -> silver and gray, "bluish" ->
    blue, "#1e90ff" -> the nearest prototype, "clear" -> white and silver; "multicolored" and words that
    are no colour give {}.
    """
    text = " ".join(name.lower().replace("-", " ").replace("/", " ").split())
    text = " ".join(w for word in text.split() for w in split_color_compound(word) or (word,))
    if _HEX.fullmatch(text):
        rgb = np.array([int(text[i : i + 2], 16) for i in (1, 3, 5)])
        nearest = min(COLOR_RGB, key=lambda c: float(np.sum((np.array(COLOR_RGB[c]) - rgb) ** 2)))
        return {nearest: 1.0}
    if text in APPEARANCE_COLORS:
        hues = APPEARANCE_COLORS[text]
    else:
        hues = tuple(
            h for h in (_hue(w) for w in text.split() if w not in _SHADE_WORDS | _COLOR_JOINERS) if h
        )
        if not hues:
            hues = tuple(c for w in text.split() for c in APPEARANCE_COLORS.get(w, ()))
    return shaded({h: hues.count(h) / len(hues) for h in hues}, shade(text))


def split_color_compound(word: str) -> tuple[str, str] | None:
    """A colour written as one word, split: "lightblue" -> ("light", "blue"), "navyblue" -> ("navy",
    "blue"), "bluegreen" -> ("blue", "green"); None when ``word`` is not a shade or colour joined to a
    colour."""
    for cut in range(3, len(word) - 2):
        first, second = word[:cut], word[cut:]
        if (first in SHADES or canonical_color(first) is not None) and canonical_color(second) is not None:
            return first, second
    return None


def ish_hue(word: str) -> str | None:
    """The hue of a colour said loosely with "-ish": "bluish", "blueish", "reddish" -> blue, blue, red."""
    return _hue(word) if word.endswith("ish") and len(word) > 3 else None


def _hue(word: str) -> str | None:
    stem = word.removesuffix("ish")
    for candidate in (word, stem, stem[:-1], stem + "e", word.removesuffix("y")):
        color = canonical_color(candidate)
        if color is not None:
            return color
    return None


_HEX = re.compile(r"#[0-9a-f]{6}")


# Names people use interchangeably that WordNet keeps apart ("bin" / basket), read both ways.
NOUN_SYNONYMS: dict[str, tuple[str, ...]] = {
    word: tuple(w for w in group if w != word) for group in _DATA["nouns"]["synonym_groups"] for word in group
}
# Kinds a person takes for one another when the one named is not there ("tumbler" / cup), read both ways.
NOUN_STAND_INS: dict[str, tuple[str, ...]] = {}
for _a, _b in _DATA["nouns"]["stand_in_pairs"]:
    NOUN_STAND_INS[_a] = (*NOUN_STAND_INS.get(_a, ()), _b)
    NOUN_STAND_INS[_b] = (*NOUN_STAND_INS.get(_b, ()), _a)

HOUSEHOLD_OBJECTS: tuple[str, ...] = tuple(
    name for group in _DATA["household_objects"].values() for name in group
)

# -- space -----------------------------------------------------------------------------------------
# Directions of the binary relation concept, "x is <direction> of y", from the viewer's side of the table.
# The relation arrays have one more slot, ITSELF, which is 1 exactly when x is y (paper, Section IV-A).
RELATION_PHRASES: dict[str, str] = _DATA["relations"]
RELATIONS: tuple[str, ...] = tuple(RELATION_PHRASES)
ITSELF = len(RELATIONS)

# The 3x3 grid over the image: rows run back -> front, columns left -> right, seen from the viewer.
GRID_ROWS: tuple[str, ...] = tuple(_DATA["grid"]["rows"])
GRID_COLS: tuple[str, ...] = tuple(_DATA["grid"]["cols"])

# Named regions a location question can ask about: the nine cells and the four sides, each with the
# phrase that asks about it and the (row, col) cells it covers. P(object in region) is the object's soft
# cell distribution summed over those cells.
REGIONS: dict[str, tuple[str, tuple[tuple[int, int], ...]]] = {
    name: (region["phrase"], tuple((row, col) for row, col in region["cells"]))
    for name, region in _DATA["regions"].items()
}
CELL_REGIONS: tuple[str, ...] = tuple(name for name, (_, cells) in REGIONS.items() if len(cells) == 1)
