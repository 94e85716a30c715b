"""Photos as untrusted input: the checks a file passes before SeeAsk decodes it, and the RGB it becomes.

A photo comes from a person or a phone, so it may be anything: a PNG whose header declares 30000 x 30000
pixels (a decompression bomb: 100 KB on the wire, 2.7 GB decoded), a truncated JPEG, a CMYK print file,
a 16-bit scan, a palette image with transparency, an animated WebP, or a JPEG whose EXIF says the camera
was held sideways. Everything here runs before or instead of PIL's own guesses:

- the format is sniffed from the first bytes and must be JPEG, PNG or WebP (PIL is then told to try only
  that plugin, so no other decoder ever sees hostile bytes);
- the pixel count from the header is checked against a cap (40 MP by default, ``$SEEASK_MAX_PIXELS``)
  before any pixel is decoded;
- EXIF orientation is applied first, so boxes, the grid and left/right are in the frame a person sees;
- every colour mode becomes correct sRGB-ish RGB: ICC profiles are honoured, 16-bit samples are scaled
  (not clipped to white), transparency is laid over white, an animation gives its first frame.

Each refusal is an ``ImageError`` whose message says what was wrong; the subclasses tell an HTTP API
which status to answer (413 for too many pixels, 415 for a format that is not accepted).
"""

from __future__ import annotations

import io
import os
import warnings
from pathlib import Path

import numpy as np
from PIL import Image, ImageCms, ImageOps, UnidentifiedImageError

from seeask.errors import ImageError

DEFAULT_MAX_PIXELS = 40_000_000
MIN_SIDE = 8  # smaller than this no detector can find anything; also rules out 1 x 40M "images"
ALLOWED = "JPEG, PNG or WebP"
UNREADABLE = "not a readable image"  # how every refusal of a broken file begins

# (magic bytes at offset 0, format name); WebP is RIFF....WEBP and checked on its own
_ACCEPTED_MAGIC = ((b"\xff\xd8\xff", "JPEG"), (b"\x89PNG\r\n\x1a\n", "PNG"))
# formats people do upload, named in the refusal so they know what to convert
_REFUSED_MAGIC = (
    (b"GIF87a", "GIF"),
    (b"GIF89a", "GIF"),
    (b"BM", "BMP"),
    (b"II*\x00", "TIFF"),
    (b"MM\x00*", "TIFF"),
    (b"%PDF", "PDF"),
    (b"\x00\x00\x01\x00", "ICO"),
    (b"%!PS", "PostScript"),
)
Image.init()  # registers every plugin, so the lists below name only the ones this PIL has
# phones write multi-picture JPEGs (MPO), which older PILs open with a plugin of their own
_PIL_PLUGINS = {
    fmt: [p for p in plugins if p in Image.OPEN]
    for fmt, plugins in {"JPEG": ["JPEG", "MPO"], "PNG": ["PNG"], "WEBP": ["WEBP"]}.items()
}


class ImageTooLarge(ImageError):
    """The image declares more pixels than the cap (or sides too long to be a photo)."""


class UnsupportedImageFormat(ImageError):
    """The file is an image, but of a format (or colour mode) that is not accepted."""


def max_pixels_from_env() -> int:
    """The pixel cap: ``$SEEASK_MAX_PIXELS`` when set (a positive integer), else 40 megapixels."""
    raw = os.environ.get("SEEASK_MAX_PIXELS")
    if raw is None:
        return DEFAULT_MAX_PIXELS
    try:
        value = int(raw.replace("_", ""))
    except ValueError:
        raise ImageError(f"$SEEASK_MAX_PIXELS must be a positive integer, got {raw!r}") from None
    if value <= 0:
        raise ImageError(f"$SEEASK_MAX_PIXELS must be a positive integer, got {raw!r}")
    return value


def sniff_format(head: bytes) -> str:
    """JPEG, PNG or WEBP from a file's first bytes; a clear error for anything else."""
    for magic, name in _ACCEPTED_MAGIC:
        if head.startswith(magic):
            return name
    if head[:4] == b"RIFF" and head[8:12] == b"WEBP":
        return "WEBP"
    for magic, name in _REFUSED_MAGIC:
        if head.startswith(magic):
            raise UnsupportedImageFormat(f"{name} images are not accepted; send {ALLOWED}")
    if head[4:8] == b"ftyp" and head[8:12] in (b"heic", b"heix", b"mif1", b"msf1", b"avif", b"hevc"):
        raise UnsupportedImageFormat(f"HEIC/AVIF images are not accepted; send {ALLOWED}")
    raise ImageError(f"{UNREADABLE} (the file is not {ALLOWED})")


def decode_image(
    data: bytes | str | Path, *, max_pixels: int | None = None, max_side: int | None = None
) -> Image.Image:
    """An upright RGB picture from untrusted bytes (or a file), or an ``ImageError`` naming the problem.

    ``max_pixels`` caps the declared size (default: ``max_pixels_from_env()``); ``max_side``, when given,
    shrinks the result to fit that many pixels on its long side (a JPEG is then decoded at reduced
    scale, which is what keeps a 40 MP upload to a few MB of memory).
    """
    cap = max_pixels_from_env() if max_pixels is None else max_pixels
    if isinstance(data, str | Path):
        path = Path(data)
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            raise ImageError(f"{path}: no such image file") from None
        except (IsADirectoryError, PermissionError) as exc:
            raise ImageError(f"{path}: cannot read image ({exc.strerror})") from None
    if not data:
        raise ImageError(f"{UNREADABLE} (the file is empty)")
    fmt = sniff_format(data[:16])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", Image.DecompressionBombWarning)  # our own cap is lower and checked
        try:
            img = Image.open(io.BytesIO(data), formats=_PIL_PLUGINS[fmt])
        except Image.DecompressionBombError:
            raise _bomb(cap) from None
        except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
            raise ImageError(f"{UNREADABLE} (a corrupt {fmt} header: {_reason(exc)})") from None
        width, height = img.size
        if width * height > cap:
            raise ImageTooLarge(
                f"the image is {width} x {height} = {width * height:,} pixels, over the cap of {cap:,}"
            )
        if min(width, height) < MIN_SIDE:
            raise ImageError(f"the image is {width} x {height}; each side must be at least {MIN_SIDE} pixels")
        try:
            return _to_rgb(img, max_side)
        except Image.DecompressionBombError:
            raise _bomb(cap) from None
        except (OSError, ValueError, SyntaxError, EOFError, KeyError, IndexError, TypeError) as exc:
            # PIL's decoders say "truncated", "broken data stream", "unrecognized data" ... as one of these
            raise ImageError(f"{UNREADABLE} (truncated or corrupt {fmt} data: {_reason(exc)})") from None


def _to_rgb(img: Image.Image, max_side: int | None) -> Image.Image:
    if getattr(img, "n_frames", 1) > 1:
        img.seek(0)  # an animation is perceived by its first frame
    if max_side is not None and img.format in ("JPEG", "MPO"):
        img.draft("RGB", (max_side, max_side))  # DCT scaling: decode at 1/2, 1/4 or 1/8 when that suffices
    img.load()
    icc = img.info.get("icc_profile")
    upright = ImageOps.exif_transpose(img) if _orientation(img) != 1 else img
    rgb = _color_managed(_flatten(upright), icc)
    if max_side is not None and max(rgb.size) > max_side:
        rgb.thumbnail((max_side, max_side), Image.Resampling.LANCZOS)
    return rgb


def upright_size(data: bytes) -> tuple[int, int]:
    """(width, height) of a photo as ``decode_image`` turns it upright, before any shrinking, from its
    header: EXIF orientations 5 to 8 turn it by a quarter."""
    with Image.open(io.BytesIO(data)) as img:
        width, height = img.size
        return (height, width) if _orientation(img) in (5, 6, 7, 8) else (width, height)


def _orientation(img: Image.Image) -> int:
    """The EXIF orientation (1: as stored), 1 for a hostile EXIF: the pixels are left as they are."""
    try:
        return img.getexif().get(0x0112, 1) or 1
    except (OSError, ValueError, SyntaxError, TypeError, KeyError):
        return 1


def _flatten(img: Image.Image) -> Image.Image:
    """Any PIL mode as 8-bit RGB (or CMYK, for its ICC profile to convert); alpha laid over white."""
    mode = img.mode
    if mode in ("I;16", "I;16L", "I;16B", "I;16N", "I"):
        # JPEG and WebP have no such modes: this is PNG's 16-bit grey, scaled (PIL's convert would clip it)
        samples = np.asarray(img).astype(np.float64)
        grey = np.clip(np.rint(samples * (255.0 / 65535.0)), 0, 255).astype(np.uint8)
        return Image.fromarray(grey, "L").convert("RGB")
    if mode == "F":
        raise UnsupportedImageFormat("floating-point images are not accepted; send an 8- or 16-bit photo")
    if mode in ("RGBA", "LA", "PA", "La", "RGBa", "P", "L", "RGB") and (
        mode not in ("P", "L", "RGB") or "transparency" in img.info
    ):
        rgba = img.convert("RGBA")
        white = Image.new("RGBA", rgba.size, (255, 255, 255, 255))
        return Image.alpha_composite(white, rgba).convert("RGB")
    if mode in ("RGB", "CMYK"):
        return img
    try:
        return img.convert("RGB")
    except ValueError:
        raise UnsupportedImageFormat(f"colour mode {mode} is not accepted; send an RGB photo") from None


def _color_managed(img: Image.Image, icc: bytes | None) -> Image.Image:
    """sRGB when the file carries an ICC profile littlecms can read; else PIL's own conversion to RGB."""
    if icc:
        try:
            source = ImageCms.ImageCmsProfile(io.BytesIO(icc))
            return ImageCms.profileToProfile(img, source, ImageCms.createProfile("sRGB"), outputMode="RGB")
        except (ImageCms.PyCMSError, OSError, ValueError, TypeError):
            pass  # a broken or mismatched profile: the pixels are still fine without it
    return img.convert("RGB") if img.mode != "RGB" else img


def _bomb(cap: int) -> ImageTooLarge:
    """PIL refuses a header over twice its own limit before it tells the size: say what is known."""
    declared = 2 * (Image.MAX_IMAGE_PIXELS or cap)
    return ImageTooLarge(f"the image declares over {declared:,} pixels, over the cap of {cap:,}")


def _reason(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return text[:120]
