"""Overlapping square tiles for photos the network's 512x512 input would shrink too much.

Letterboxed whole, a photo is scaled so that its long side fits the network's input: a 3:1 panorama's
objects come out a third of the size they would have in a square photo, and a photo whose objects are
small leaves them a few heatmap cells across. Such a photo is also cut into overlapping squares, each
scaled to the network's input on its own:

* wide or tall (long side more than ``WIDE`` times the short side): squares of the short side, laid
  along the long side;
* small objects (the whole photo's detections have a median side under ``SMALL_SIDE`` input pixels,
  COCO's "small", as the squares of the short side would see them): squares of half the short side, so
  each object is seen twice as large. A wide photo's letterbox shrinks every object by its width; judged
  at that scale, a desk photo set on a wide plain canvas had "small" things and was cut into 33 squares
  so close that each boxed a piece of the desk (5 objects became 10).

Neighbouring squares overlap by at least ``OVERLAP`` of their side, so an object narrower than that lies
whole inside one of them. A square's detection that touches a side the square shares with the rest of
the photo is a piece of something cut by it, and is dropped; a whole-photo detection that lies inside
one square is left to that square, which saw it larger. What is left is merged by the detector's NMS.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

WIDE = 1.5
SMALL_SIDE = 32.0
OVERLAP = 0.25
EDGE = 1 / 64  # of a square's side: a box this near its inner side touches it (two heatmap cells of
# the network's 512-pixel input, about how far its box sides stray; at 2 photo pixels a piece of the
# desk photo's pencil, 3 pixels short of a square's side, passed for a whole thing and replaced it)


@dataclass(frozen=True)
class Tile:
    """A square of the photo: pixels x0 <= x < x0 + side, y0 <= y < y0 + side."""

    x0: int
    y0: int
    side: int

    @property
    def box(self) -> tuple[int, int, int, int]:
        return (self.x0, self.y0, self.x0 + self.side, self.y0 + self.side)

    def holds(self, boxes: np.ndarray, width: int, height: int) -> np.ndarray:
        """(K,) whether each box lies whole inside the tile, clear of the sides where the tile ``cuts``
        (a box the tile would take for a piece is not left to it: the desk photo's pencil, 5 pixels from
        a square's side, was left to that square, which dropped it as cut)."""
        x0, y0, x1, y1 = self.box
        inside = (boxes[:, 0] >= x0) & (boxes[:, 1] >= y0) & (boxes[:, 2] <= x1) & (boxes[:, 3] <= y1)
        return inside & ~self.cuts(boxes, width, height)

    def cuts(self, boxes: np.ndarray, width: int, height: int) -> np.ndarray:
        """(K,) whether each box (photo pixels) touches a side of the tile that is not the photo's edge."""
        x0, y0, x1, y1 = self.box
        edge = EDGE * self.side
        return (
            ((boxes[:, 0] <= x0 + edge) & (x0 > 0))
            | ((boxes[:, 1] <= y0 + edge) & (y0 > 0))
            | ((boxes[:, 2] >= x1 - edge) & (x1 < width))
            | ((boxes[:, 3] >= y1 - edge) & (y1 < height))
        )


def tiles_for(width: int, height: int, boxes: np.ndarray, input_side: int) -> list[Tile]:
    """The squares to look at again, none when the whole photo was enough: ``boxes`` are its
    whole-photo detections (photo pixels); the network sees a square of ``input_side`` pixels."""
    wide = max(width, height) > WIDE * min(width, height)
    scale = input_side / (min(width, height) if wide else max(width, height))  # as a square would see it
    sides = np.sqrt((boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1])) * scale
    small = bool(len(boxes)) and bool(np.median(sides) < SMALL_SIDE)
    if not (small or wide):
        return []
    side = min(width, height) // (2 if small else 1)
    return [Tile(x, y, side) for y in _starts(height, side) for x in _starts(width, side)] if side else []


def _starts(length: int, side: int) -> list[int]:
    """Evenly spaced starts of squares of ``side`` along ``length``, overlapping by at least OVERLAP."""
    if length <= side:
        return [0]
    count = int(np.ceil((length - side) / (side * (1 - OVERLAP)))) + 1
    return [round(k * (length - side) / (count - 1)) for k in range(count)]
