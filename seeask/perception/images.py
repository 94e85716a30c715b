"""Reading images, and ReCLIP's isolated proposals of one object: the crop, and the image blurred
everywhere but the box (so CLIP sees the object in context without attending to its neighbours)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, ImageFilter

from seeask.errors import ImageError
from seeask.perception.image_input import UNREADABLE, decode_image

BLUR_RADIUS = 12


def load_image(image: str | Path | Image.Image | np.ndarray) -> Image.Image:
    """An RGB PIL image from a path (checked and made upright by ``image_input``), a PIL image or an
    (H, W, 3) uint8 array."""
    if isinstance(image, Image.Image):
        return image.convert("RGB")
    if isinstance(image, np.ndarray):
        if image.ndim != 3 or image.shape[2] not in (3, 4):
            raise ImageError(f"an image array must be (H, W, 3), got shape {image.shape}")
        return Image.fromarray(image.astype(np.uint8)).convert("RGB")
    path = Path(image)
    try:
        return decode_image(path)  # a file is as untrusted as an upload: format, pixel cap, EXIF, modes
    except ImageError as exc:
        message = str(exc).replace(UNREADABLE, "cannot read image", 1)
        raise type(exc)(message if message.startswith(str(path)) else f"{path}: {message}") from None


def crop(image: Image.Image, box) -> Image.Image:
    x0, y0, x1, y1 = (round(v) for v in box)
    x0, y0 = max(0, x0), max(0, y0)
    x1, y1 = min(image.width, max(x1, x0 + 1)), min(image.height, max(y1, y0 + 1))
    return image.crop((x0, y0, x1, y1))


def blur_outside(image: Image.Image, box, blurred: Image.Image | None = None) -> Image.Image:
    """The whole image, blurred except inside ``box``; pass ``blurred`` to reuse one blur for many boxes."""
    out = (blurred or image.filter(ImageFilter.GaussianBlur(BLUR_RADIUS))).copy()
    x0, y0 = (round(v) for v in box[:2])
    region = crop(image, box)
    out.paste(region, (max(0, x0), max(0, y0)))
    return out


def isolated_proposals(image: Image.Image, boxes) -> list[Image.Image]:
    """[crop_0, blurred_0, crop_1, blurred_1, ...] for every box, the blur computed once."""
    blurred = image.filter(ImageFilter.GaussianBlur(BLUR_RADIUS))
    out = []
    for box in boxes:
        out += [crop(image, box), blur_outside(image, box, blurred)]
    return out
