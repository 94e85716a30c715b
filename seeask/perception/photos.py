"""Real photographs that ship in packages, with boxes drawn and colours named by hand.

They measure the colours read from pixels (``pixel_colors``) on real photos, where lighting, shadows,
highlights and the table's own colour are what a rendered world does not have. Boxes were drawn by a
person on a grid laid over each photo and each true colour was written down by eye, not produced by any
code of SeeAsk. An object whose colour a person would hesitate to name (the lighter on the desk, between
pink and red; chelsea, a ginger cat) is left out.

Sources: scikit-image's ``data`` (coffee, astronaut, rocket; the dev extra installs it), scikit-learn's
sample images (flower; installed with sentence-transformers), and three pictures of OpenCV's sample data
as Debian's ``opencv-doc`` 4.6.0 ships them, kept in ``data/photos`` (see ``data/NOTICE``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
from PIL import Image

FOLDER = Path(__file__).parent / "data" / "photos"


@dataclass(frozen=True)
class Labelled:
    photo: str  # a name of PHOTOS
    what: str  # what the object is, in words
    box: tuple[float, float, float, float]  # pixels, x0 y0 x1 y1, drawn by hand
    color: str  # one of COLORS, written by hand


def _skimage(name: str) -> Image.Image:
    from skimage import data

    return Image.fromarray(getattr(data, name)())


def _sklearn(name: str) -> Image.Image:
    from sklearn.datasets import load_sample_image

    return Image.fromarray(load_sample_image(f"{name}.jpg"))


def _packaged(name: str) -> Image.Image:
    return Image.open(FOLDER / name).convert("RGB")


PHOTOS = {
    "coffee": lambda: _skimage("coffee"),  # a red espresso cup on a red saucer, a spoon, a wooden table
    "astronaut": lambda: _skimage("astronaut"),
    "rocket": lambda: _skimage("rocket"),
    "flower": lambda: _sklearn("flower"),
    "fruits": lambda: _packaged("fruits.jpg"),  # an orange, a lime, a lemon, a kiwi, a banana, cabbage
    "stuff": lambda: _packaged("stuff.jpg"),  # a lid, a ball, a coin, a pencil on a grey desk
    "smarties": lambda: _packaged("smarties.png"),  # sugar-coated sweets on white
}


@cache
def photo(name: str) -> np.ndarray:
    """(H, W, 3) uint8 RGB of one of PHOTOS (ImportError when its package is not installed)."""
    return np.asarray(PHOTOS[name]())


LABELLED: tuple[Labelled, ...] = (
    Labelled("coffee", "cup", (172, 18, 410, 300), "red"),
    Labelled("coffee", "spoon", (325, 65, 425, 325), "silver"),
    Labelled("coffee", "saucer", (75, 75, 480, 390), "red"),
    Labelled("astronaut", "spacesuit", (20, 240, 370, 512), "orange"),
    Labelled("astronaut", "helmet", (275, 343, 500, 512), "black"),
    Labelled("astronaut", "shuttle model", (352, 0, 470, 280), "white"),
    Labelled("rocket", "rocket", (300, 125, 340, 410), "white"),
    Labelled("flower", "dahlia", (168, 85, 448, 360), "orange"),
    Labelled("fruits", "orange", (75, 45, 345, 475), "orange"),
    Labelled("fruits", "orange", (0, 0, 120, 100), "orange"),
    Labelled("fruits", "lime", (322, 120, 512, 300), "green"),
    Labelled("fruits", "lemon", (318, 248, 512, 480), "yellow"),
    Labelled("fruits", "kiwi", (0, 278, 108, 480), "green"),
    Labelled("fruits", "banana", (0, 95, 140, 290), "yellow"),
    Labelled("fruits", "red cabbage", (105, 0, 512, 130), "purple"),
    Labelled("stuff", "lid", (190, 18, 268, 100), "black"),
    Labelled("stuff", "ball", (336, 125, 455, 245), "white"),
    Labelled("stuff", "coin", (188, 288, 232, 330), "silver"),
    Labelled("stuff", "pencil", (55, 88, 340, 255), "black"),
    Labelled("smarties", "sweet", (350, 55, 405, 108), "blue"),
    Labelled("smarties", "sweet", (242, 90, 296, 143), "green"),
    Labelled("smarties", "sweet", (360, 143, 413, 197), "green"),
    Labelled("smarties", "sweet", (178, 184, 232, 238), "orange"),
    Labelled("smarties", "sweet", (261, 187, 315, 240), "red"),
    Labelled("smarties", "sweet", (320, 212, 375, 265), "blue"),
    Labelled("smarties", "sweet", (6, 203, 60, 254), "red"),
    Labelled("smarties", "sweet", (72, 232, 126, 285), "red"),
    Labelled("smarties", "sweet", (125, 245, 180, 298), "brown"),
    Labelled("smarties", "sweet", (191, 278, 248, 333), "red"),
    Labelled("smarties", "sweet", (267, 292, 322, 347), "blue"),
)
