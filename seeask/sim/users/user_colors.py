"""How a simulated person sees and names colours: with the words of the XKCD colour survey.

Randall Munroe's colour survey (xkcd, 2010: over five million colours named in 222,500 sessions) gave
949 colour names with the sRGB colour each names (``matplotlib._color_data.XKCD_COLORS``). A person here
sees an object in the colour the renderer paints it (``TrueObject.rgb``) and

* names it with one of the survey's names nearest to that colour (how many they choose among is their
  profile's ``color_names``: 1 is always the nearest, 3 or 5 "one of the few nearest"; 0 a basic word),
  so a red mug may be "scarlet", "cherry" or "lipstick red", and a grey one "battleship grey";
* sorts it under one basic colour of their own (``BASIC_TERMS``), the basic term whose survey colour is
  nearest, to answer "Is it red?" and to check that their words single an object out.

Nearness is the CIEDE2000 colour difference (Sharma, Wu & Dalal 2005, "The CIEDE2000 color-difference
formula", Color Research & Application 30(1)) between CIELAB colours (D65 white), which follows seen
differences better than the plain CIELAB distance: by that distance the renderer's white is nearest to
the survey's "very light pink", by CIEDE2000 to its "white".

The basic terms are Berlin & Kay's eleven basic colour terms of English (Basic Color Terms, 1969) and
the two more the world's catalogue paints objects with (beige, silver), each with the colour the survey
gives its name; they are spelled as in the survey ("grey"; "gray" is heard as the same word). Nothing
here reads the agent's colour table.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

BASIC_TERMS = (
    "black",
    "white",
    "red",
    "green",
    "yellow",
    "blue",
    "brown",
    "purple",
    "pink",
    "orange",
    "grey",
    "beige",
    "silver",
)
WHITE_D65 = np.array([0.95047, 1.0, 1.08883])
SRGB_TO_XYZ = np.array(
    [
        [0.4124564, 0.3575761, 0.1804375],
        [0.2126729, 0.7151522, 0.0721750],
        [0.0193339, 0.1191920, 0.9503041],
    ]
)


def srgb_to_lab(rgb: np.ndarray) -> np.ndarray:
    """(..., 3) sRGB in 0-255 -> (..., 3) CIELAB (D65; L in 0-100)."""
    c = np.asarray(rgb, dtype=float) / 255.0
    linear = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    xyz = linear @ SRGB_TO_XYZ.T / WHITE_D65
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(xyz), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], -1)


def delta_e_2000(lab1: np.ndarray, lab2: np.ndarray) -> np.ndarray:
    """CIEDE2000 colour difference of CIELAB colours (broadcast over leading axes), after Sharma et al."""
    lab1, lab2 = np.broadcast_arrays(np.asarray(lab1, dtype=float), np.asarray(lab2, dtype=float))
    (l1, a1, b1), (l2, a2, b2) = np.moveaxis(lab1, -1, 0), np.moveaxis(lab2, -1, 0)
    c_mean = (np.hypot(a1, b1) + np.hypot(a2, b2)) / 2
    g = 0.5 * (1 - np.sqrt(c_mean**7 / (c_mean**7 + 25.0**7)))
    a1, a2 = (1 + g) * a1, (1 + g) * a2
    c1, c2 = np.hypot(a1, b1), np.hypot(a2, b2)
    h1, h2 = np.degrees(np.arctan2(b1, a1)) % 360, np.degrees(np.arctan2(b2, a2)) % 360
    chromatic = (c1 * c2) != 0
    dh = h2 - h1
    dh = np.where(dh > 180, dh - 360, np.where(dh < -180, dh + 360, dh)) * chromatic
    d_hue = 2 * np.sqrt(c1 * c2) * np.sin(np.radians(dh / 2))
    l_mean, c_mean = (l1 + l2) / 2, (c1 + c2) / 2
    h_sum = h1 + h2
    h_mean = np.where(
        ~chromatic,
        h_sum,
        np.where(np.abs(h1 - h2) <= 180, h_sum / 2, np.where(h_sum < 360, h_sum + 360, h_sum - 360) / 2),
    )
    t = (
        1
        - 0.17 * np.cos(np.radians(h_mean - 30))
        + 0.24 * np.cos(np.radians(2 * h_mean))
        + 0.32 * np.cos(np.radians(3 * h_mean + 6))
        - 0.20 * np.cos(np.radians(4 * h_mean - 63))
    )
    rotation = (
        -np.sin(np.radians(60 * np.exp(-(((h_mean - 275) / 25) ** 2))))
        * 2
        * np.sqrt(c_mean**7 / (c_mean**7 + 25.0**7))
    )
    s_l = 1 + 0.015 * (l_mean - 50) ** 2 / np.sqrt(20 + (l_mean - 50) ** 2)
    s_c, s_h = 1 + 0.045 * c_mean, 1 + 0.015 * c_mean * t
    dl, dc, dhue = (l2 - l1) / s_l, (c2 - c1) / s_c, d_hue / s_h
    return np.sqrt(dl**2 + dc**2 + dhue**2 + rotation * dc * dhue)


@lru_cache(maxsize=1)
def survey() -> tuple[tuple[str, ...], np.ndarray]:
    """The survey's 949 names and their (949, 3) CIELAB colours (matplotlib ships the table)."""
    from matplotlib._color_data import XKCD_COLORS

    names = tuple(key.removeprefix("xkcd:") for key in XKCD_COLORS)
    rgb = np.array([[int(h[i : i + 2], 16) for i in (1, 3, 5)] for h in XKCD_COLORS.values()])
    return names, srgb_to_lab(rgb)


@lru_cache(maxsize=1)
def _basic_lab() -> np.ndarray:
    names, lab = survey()
    return lab[[names.index(term) for term in BASIC_TERMS]]


def basic_rgb(term: str) -> tuple[int, int, int]:
    """The sRGB colour the survey gives a basic term: what a person pictures when they hear it."""
    from matplotlib._color_data import XKCD_COLORS

    h = XKCD_COLORS[f"xkcd:{term}"]
    return int(h[1:3], 16), int(h[3:5], 16), int(h[5:7], 16)


@lru_cache(maxsize=256)
def seen_basic(rgb: tuple[int, int, int]) -> str:
    """The basic term a person sorts a seen colour under: the one whose survey colour is nearest."""
    return BASIC_TERMS[int(np.argmin(delta_e_2000(srgb_to_lab(np.array(rgb)), _basic_lab())))]


@lru_cache(maxsize=256)
def nearest_names(rgb: tuple[int, int, int], k: int) -> tuple[str, ...]:
    """The ``k`` survey names nearest to a seen colour, nearest first."""
    names, lab = survey()
    difference = delta_e_2000(srgb_to_lab(np.array(rgb)), lab)
    return tuple(names[i] for i in np.argsort(difference, kind="stable")[:k])


def heard_basic(word: str) -> str | None:
    """The basic term a colour word the person hears names: the term itself ("gray" too), or the head
    of a survey name built on one ("navy blue", "off white"); None for any other word."""
    said = " ".join(word.lower().replace("-", " ").replace("gray", "grey").split())
    head = said.rsplit(" ", 1)[-1]
    if said in BASIC_TERMS or (head in BASIC_TERMS and said in _survey_names()):
        return head
    return None


@lru_cache(maxsize=1)
def _survey_names() -> frozenset[str]:
    return frozenset(survey()[0])
