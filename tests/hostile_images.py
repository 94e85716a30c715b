"""Image files of the kinds people (and attackers) upload, built byte by byte for the tests.

The decompression bomb is written by hand (a PNG header that declares 30000 x 30000 pixels followed by a
small, highly compressible IDAT), so no test ever holds the 2.7 GB it would decode to.
"""

from __future__ import annotations

import io
import struct
import zlib

import numpy as np
from PIL import Image

WIDTH, HEIGHT = 160, 120  # the upright picture: wider than high


def table_picture() -> np.ndarray:
    """An upright 160 x 120 table: grey, a red block on the left, a blue block on the right."""
    rng = np.random.default_rng(0)
    pixels = np.full((HEIGHT, WIDTH, 3), 200, dtype=np.uint8)
    pixels[30:70, 20:60] = [200, 30, 30]
    pixels[60:110, 100:150] = [30, 60, 200]
    pixels += rng.integers(0, 20, pixels.shape, dtype=np.uint8)
    return pixels


def encoded(image: Image.Image, fmt: str, **params) -> bytes:
    buffer = io.BytesIO()
    image.save(buffer, format=fmt, **params)
    return buffer.getvalue()


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png_bomb(width: int = 30000, height: int = 30000) -> bytes:
    """A valid-looking 8-bit greyscale PNG declaring width x height, its IDAT only the first rows."""
    rows = zlib.compress(b"\x00" * (width + 1))  # one zero row (filter byte + samples); the rest is missing
    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", header) + _chunk(b"IDAT", rows) + _chunk(b"IEND", b"")


def truncated_jpeg() -> bytes:
    whole = encoded(Image.fromarray(table_picture()), "JPEG", quality=90)
    return whole[: len(whole) // 2]


def cmyk_jpeg() -> bytes:
    return encoded(Image.fromarray(table_picture()).convert("CMYK"), "JPEG", quality=95)


def grey16_png() -> bytes:
    """A 16-bit greyscale PNG whose samples use the whole 0..65535 range (a left-to-right ramp)."""
    ramp = np.tile(np.linspace(0, 65535, WIDTH).astype(np.uint16), (HEIGHT, 1))
    return encoded(Image.fromarray(ramp), "PNG")


def exif_rotated(fmt: str = "JPEG") -> bytes:
    """The table as a phone held sideways stores it: pixels turned a quarter, EXIF orientation 6."""
    upright = Image.fromarray(table_picture())
    stored = upright.transpose(Image.Transpose.ROTATE_90)  # 120 wide, 160 high on disk
    exif = Image.Exif()
    exif[0x0112] = 6  # "rotate 90 clockwise to display"
    params = {"quality": 95} if fmt == "JPEG" else {}
    return encoded(stored, fmt, exif=exif.tobytes(), **params)
