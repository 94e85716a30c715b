"""The closed word lists SeeAsk reasons with: colours, and the household object names.

The 13 colours are the categorical space of the colour concept (paper, Section IV-A). Synonyms fold onto
them so "grey", "navy" and "crimson" are understood; any other colour a person writes ("dark blue",
"silver-grey", "clear") is kept as written and read onto the 13 by ``color_weights`` when a question
needs one of them. The household names are the open-vocabulary
detector's default query list and the reference SeeAsk compares an instruction against to tell "the
stapler" (a known thing absent from this table) from "the cup" (a thing on it).
"""

import re

import numpy as np

COLORS: tuple[str, ...] = (
    "red",
    "orange",
    "yellow",
    "green",
    "blue",
    "purple",
    "pink",
    "brown",
    "black",
    "white",
    "gray",
    "beige",
    "silver",
)

COLOR_SYNONYMS: dict[str, str] = {
    "grey": "gray",
    "violet": "purple",
    "lilac": "purple",
    "lavender": "purple",
    "indigo": "purple",
    "navy": "blue",
    "cyan": "blue",
    "turquoise": "blue",
    "aqua": "blue",
    "azure": "blue",
    "maroon": "red",
    "crimson": "red",
    "scarlet": "red",
    "burgundy": "red",
    "teal": "green",
    "lime": "green",
    "olive": "green",
    "mint": "green",
    "magenta": "pink",
    "fuchsia": "pink",
    "rose": "pink",
    "tan": "beige",
    "cream": "beige",
    "khaki": "beige",
    "ivory": "white",
    "golden": "yellow",
    "gold": "yellow",
    "amber": "orange",
    "charcoal": "gray",
    "metallic": "silver",
    "chrome": "silver",
}


def canonical_color(word: str) -> str | None:
    """The colour of COLORS that ``word`` names, or None when it names no colour."""
    word = word.lower().strip()
    if word in COLORS:
        return word
    return COLOR_SYNONYMS.get(word)


# Appearance words that name no hue, and the colours of COLORS a person would pick for them when asked
# "What colour is it?"; () for none in particular (a multicoloured object is every colour at once).
APPEARANCE_COLORS: dict[str, tuple[str, ...]] = {
    "clear": ("white", "silver"),
    "transparent": ("white", "silver"),
    "translucent": ("white", "silver"),
    "see through": ("white", "silver"),
    "frosted": ("white",),
    "wooden": ("brown",),
    "wood": ("brown",),
    "bronze": ("orange", "brown"),
    "copper": ("orange", "brown"),
    "brass": ("yellow",),
    "steel": ("silver",),
    "stainless": ("silver",),
    "aluminium": ("silver",),
    "aluminum": ("silver",),
    "multicolored": (),
    "multicoloured": (),
    "colorful": (),
    "colourful": (),
    "rainbow": (),
}
# Appearance words people use for the same look, folded onto the first of each group ("see-through" and
# "transparent" mean the "clear" of an annotation).
_APPEARANCE_GROUPS: tuple[tuple[str, ...], ...] = (
    ("clear", "transparent", "translucent", "see through", "see thru"),
    ("multicolored", "multicoloured", "multi colored", "multi coloured", "colorful", "colourful", "rainbow"),
    ("wooden", "wood"),
    ("steel", "stainless", "stainless steel"),
)
_APPEARANCE_OF = {"".join(w.split()): group[0] for group in _APPEARANCE_GROUPS for w in group}


def appearance(phrase: str) -> str | None:
    """The appearance a word or two name ("see-through" -> "clear"), or None."""
    return _APPEARANCE_OF.get("".join(phrase.lower().replace("-", " ").split()))


# How much lighter (+) or darker (-) than its hue a word makes a colour: "light blue", "sky blue", "navy".
SHADES: dict[str, float] = {
    "light": 1.0,
    "pale": 1.0,
    "pastel": 1.0,
    "sky": 1.0,
    "baby": 1.0,
    "powder": 1.0,
    "bright": 0.5,
    "dark": -1.0,
    "deep": -1.0,
    "midnight": -1.0,
}
_SHADE_WORDS = frozenset(SHADES) | frozenset(["vivid", "dull", "neon", "soft", "dusty", "hot"])
_COLOR_JOINERS = frozenset(["and", "or", "with"])
SHADED_COLORS: dict[str, float] = {"navy": -1.0, "maroon": -1.0, "burgundy": -1.0, "charcoal": -1.0}
SHADE_SHIFT = 0.25  # share of a fully light (dark) colour's weight that goes to white (black)


def shade(text: str) -> float:
    """Lightness of a colour phrase in [-1, 1]: "light blue" +1, "navy" and "dark blue" -1, "blue" 0."""
    words = text.lower().replace("-", " ").split()
    return float(np.clip(sum(SHADES.get(w, SHADED_COLORS.get(w, 0.0)) for w in words), -1.0, 1.0))


def shaded(weights: dict[str, float], lightness: float) -> dict[str, float]:
    """Colour weights moved towards white (lightness > 0) or black (< 0), so a light blue object is
    told from a navy one on the 13 colours; white, black and gray themselves are not shaded."""
    if lightness == 0 or not weights or set(weights) <= {"white", "black", "gray"}:
        return weights
    tone, share = ("white" if lightness > 0 else "black"), SHADE_SHIFT * abs(lightness)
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


# Names people use interchangeably on a table that WordNet keeps apart (a "bin" there is a container with
# a lid, a basket its sibling; a notepad is paper, a notebook a book); read both ways. Only pairs seen
# in people's instructions belong here: WordNet, spelling and MiniLM cover the rest.
_NOUN_SYNONYM_GROUPS: tuple[tuple[str, ...], ...] = (
    ("bin", "basket", "bucket", "wastebasket"),
    ("notepad", "notebook", "jotter"),
    ("soda", "coke", "cola", "pop"),
)
NOUN_SYNONYMS: dict[str, tuple[str, ...]] = {
    word: tuple(w for w in group if w != word) for group in _NOUN_SYNONYM_GROUPS for word in group
}

# Kinds a person takes for one another when the one named is not there, which WordNet puts more than
# siblings apart (a tumbler is a glass, not a cup; a bin a container, a bowl a vessel): "the tumbler" on a
# table of cups means a cup more likely than a fork. Read both ways; weaker than a synonym.
_NOUN_STAND_IN_PAIRS: tuple[tuple[str, str], ...] = (
    ("tumbler", "cup"),
    ("tumbler", "mug"),
    ("bin", "bowl"),
    ("bin", "box"),
    ("bin", "crate"),
    ("basket", "bowl"),
)
NOUN_STAND_INS: dict[str, tuple[str, ...]] = {}
for _a, _b in _NOUN_STAND_IN_PAIRS:
    NOUN_STAND_INS[_a] = (*NOUN_STAND_INS.get(_a, ()), _b)
    NOUN_STAND_INS[_b] = (*NOUN_STAND_INS.get(_b, ()), _a)


HOUSEHOLD_OBJECTS: tuple[str, ...] = (
    # drinkware and tableware
    "cup",
    "mug",
    "glass",
    "wine glass",
    "teacup",
    "tumbler",
    "bottle",
    "water bottle",
    "wine bottle",
    "jug",
    "pitcher",
    "thermos",
    "flask",
    "can",
    "soda can",
    "bowl",
    "plate",
    "saucer",
    "dish",
    "tray",
    "teapot",
    "kettle",
    "coffee pot",
    "jar",
    "lid",
    "straw",
    "coaster",
    "napkin",
    "placemat",
    # cutlery and utensils
    "fork",
    "knife",
    "spoon",
    "chopsticks",
    "ladle",
    "spatula",
    "whisk",
    "tongs",
    "peeler",
    "grater",
    "rolling pin",
    "cutting board",
    "can opener",
    "corkscrew",
    "scissors",
    "colander",
    "measuring cup",
    "pan",
    "frying pan",
    "pot",
    "saucepan",
    "baking tray",
    "oven mitt",
    "sponge",
    "dish brush",
    # food
    "apple",
    "banana",
    "orange",
    "lemon",
    "lime",
    "pear",
    "peach",
    "plum",
    "grape",
    "strawberry",
    "cherry",
    "kiwi",
    "mango",
    "pineapple",
    "watermelon",
    "melon",
    "avocado",
    "tomato",
    "potato",
    "carrot",
    "cucumber",
    "onion",
    "garlic",
    "pepper",
    "broccoli",
    "corn",
    "mushroom",
    "eggplant",
    "egg",
    "bread",
    "bagel",
    "croissant",
    "donut",
    "cookie",
    "cake",
    "muffin",
    "sandwich",
    "pizza",
    "cheese",
    "chocolate bar",
    "candy",
    "cereal box",
    "cracker box",
    "sugar box",
    "pudding box",
    "gelatin box",
    "soup can",
    "tuna can",
    "coffee can",
    "mustard bottle",
    "ketchup bottle",
    "sauce bottle",
    "salt shaker",
    "pepper shaker",
    "spice jar",
    "honey jar",
    "jam jar",
    "milk carton",
    "juice box",
    "yogurt cup",
    "tea box",
    "snack bag",
    "chips bag",
    # cleaning and bathroom
    "soap",
    "soap bottle",
    "bleach bottle",
    "spray bottle",
    "detergent",
    "toothbrush",
    "toothpaste",
    "comb",
    "hairbrush",
    "razor",
    "towel",
    "tissue box",
    "toilet paper",
    "lotion",
    "shampoo bottle",
    "sponge cloth",
    "glove",
    "bucket",
    "brush",
    # office and school
    "pen",
    "pencil",
    "marker",
    "highlighter",
    "crayon",
    "eraser",
    "ruler",
    "stapler",
    "tape",
    "glue stick",
    "notebook",
    "book",
    "paper",
    "envelope",
    "folder",
    "binder",
    "clipboard",
    "calculator",
    "paper clip",
    "pencil case",
    "sticky notes",
    "sharpener",
    "card",
    "calendar",
    # electronics
    "phone",
    "smartphone",
    "remote control",
    "keyboard",
    "computer mouse",
    "laptop",
    "tablet",
    "headphones",
    "earbuds",
    "charger",
    "cable",
    "battery",
    "power bank",
    "speaker",
    "camera",
    "watch",
    "clock",
    "alarm clock",
    "lamp",
    "toaster",
    "microwave",
    "blender",
    "coffee maker",
    "hair dryer",
    "radio",
    "flashlight",
    "light bulb",
    "game controller",
    "usb stick",
    # tools and hardware
    "hammer",
    "screwdriver",
    "wrench",
    "pliers",
    "drill",
    "saw",
    "tape measure",
    "level",
    "clamp",
    "nail",
    "screw",
    "bolt",
    "nut",
    "padlock",
    "key",
    "chain",
    "rope",
    "wood block",
    "utility knife",
    # toys and leisure
    "ball",
    "tennis ball",
    "baseball",
    "softball",
    "golf ball",
    "soccer ball",
    "toy car",
    "toy airplane",
    "teddy bear",
    "doll",
    "rubber duck",
    "lego brick",
    "building block",
    "puzzle",
    "dice",
    "rubik's cube",
    "playing cards",
    "marble",
    "frisbee",
    "yo-yo",
    # personal items and containers
    "wallet",
    "purse",
    "bag",
    "backpack",
    "box",
    "basket",
    "case",
    "glasses case",
    "sunglasses",
    "glasses",
    "hat",
    "cap",
    "scarf",
    "sock",
    "shoe",
    "umbrella",
    "ring",
    "bracelet",
    "necklace",
    "coin",
    "candle",
    "vase",
    "flower",
    "plant",
    "pot plant",
    "picture frame",
    "mirror",
    "figurine",
    "bell",
    "pillow",
    "blanket",
    "bin",
    "container",
    "plastic bag",
    "paper bag",
)


# -- space -----------------------------------------------------------------------------------------
# Directions of the binary relation concept, "x is <direction> of y", from the viewer's side of the table.
# The relation arrays have one more slot, ITSELF, which is 1 exactly when x is y (paper, Section IV-A).
RELATIONS: tuple[str, ...] = ("left", "right", "front", "behind")
ITSELF = len(RELATIONS)
RELATION_PHRASES: dict[str, str] = {
    "left": "to the left of",
    "right": "to the right of",
    "front": "in front of",
    "behind": "behind",
}

# The 3x3 grid over the image: rows run back -> front, columns left -> right, seen from the viewer.
GRID_ROWS: tuple[str, ...] = ("back", "middle", "front")
GRID_COLS: tuple[str, ...] = ("left", "centre", "right")


# Named regions a location question can ask about: the nine cells and the four sides, each with the
# phrase that asks about it and the (row, col) cells it covers. P(object in region) is the object's soft
# cell distribution summed over those cells.
_SIDES = {
    "left": [(r, 0) for r in range(3)],
    "right": [(r, 2) for r in range(3)],
    "back": [(0, c) for c in range(3)],
    "front": [(2, c) for c in range(3)],
}
REGIONS: dict[str, tuple[str, tuple[tuple[int, int], ...]]] = {
    "back left": ("at the back on the left", ((0, 0),)),
    "back centre": ("at the back in the middle", ((0, 1),)),
    "back right": ("at the back on the right", ((0, 2),)),
    "middle left": ("on the left in the middle", ((1, 0),)),
    "centre": ("in the centre", ((1, 1),)),
    "middle right": ("on the right in the middle", ((1, 2),)),
    "front left": ("at the front on the left", ((2, 0),)),
    "front centre": ("at the front in the middle", ((2, 1),)),
    "front right": ("at the front on the right", ((2, 2),)),
    "left": ("on the left", tuple(_SIDES["left"])),
    "right": ("on the right", tuple(_SIDES["right"])),
    "back": ("at the back", tuple(_SIDES["back"])),
    "front": ("at the front", tuple(_SIDES["front"])),
}
CELL_REGIONS: tuple[str, ...] = tuple(REGIONS)[:9]

# sRGB prototypes of the colours: what the renderer paints and how similar two colours look (the simulated
# perception confuses near colours, orange with red, more often than far ones, blue with yellow).
COLOR_RGB: dict[str, tuple[int, int, int]] = {
    "red": (200, 30, 35),
    "orange": (240, 130, 30),
    "yellow": (240, 210, 40),
    "green": (50, 150, 60),
    "blue": (40, 80, 200),
    "purple": (120, 50, 160),
    "pink": (240, 130, 180),
    "brown": (120, 75, 40),
    "black": (25, 25, 25),
    "white": (240, 240, 235),
    "gray": (128, 128, 128),
    "beige": (215, 195, 150),
    "silver": (192, 192, 200),
}
