"""Untrusted image files become correct upright RGB, or a one-line ImageError that names the problem."""

from __future__ import annotations

import io

import numpy as np
import pytest
from hostile_images import (
    HEIGHT,
    WIDTH,
    cmyk_jpeg,
    encoded,
    exif_rotated,
    grey16_png,
    png_bomb,
    table_picture,
    truncated_jpeg,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from seeask.errors import ImageError
from seeask.perception.image_input import (
    ImageTooLarge,
    UnsupportedImageFormat,
    decode_image,
    max_pixels_from_env,
)
from seeask.perception.images import load_image

RED_BLOCK, BLUE_BLOCK = (50, 40), (85, 125)  # (row, column) inside each block of table_picture()


def assert_is_the_table(image: Image.Image, tolerance: int = 30) -> None:
    """Upright (160 wide, 120 high), red block on the left, blue on the right, colours as painted."""
    assert image.mode == "RGB" and image.size == (WIDTH, HEIGHT)
    pixels = np.asarray(image).astype(int)
    truth = table_picture().astype(int)
    for row, col in (RED_BLOCK, BLUE_BLOCK):
        assert np.abs(pixels[row, col] - truth[row, col]).max() <= tolerance, (row, col, pixels[row, col])


def test_a_decompression_bomb_is_refused_before_decoding():
    bomb = png_bomb()  # 30000 x 30000 declared: over PIL's own limit
    assert len(bomb) < 200_000
    with pytest.raises(ImageTooLarge, match="pixels, over the cap of 40,000,000"):
        decode_image(bomb)
    under_pil_limit = png_bomb(8000, 8000)  # 64 MP: PIL would decode it, our cap does not
    with pytest.raises(ImageTooLarge, match="8000 x 8000 = 64,000,000 pixels, over the cap of 40,000,000"):
        decode_image(under_pil_limit)


def test_the_pixel_cap_is_configurable(monkeypatch):
    picture = encoded(Image.fromarray(table_picture()), "PNG")
    monkeypatch.setenv("SEEASK_MAX_PIXELS", "10000")
    assert max_pixels_from_env() == 10000
    with pytest.raises(ImageTooLarge, match="160 x 120 = 19,200 pixels, over the cap of 10,000"):
        decode_image(picture)
    monkeypatch.setenv("SEEASK_MAX_PIXELS", "lots")
    with pytest.raises(ImageError, match=r"\$SEEASK_MAX_PIXELS must be a positive integer, got 'lots'"):
        decode_image(picture)
    assert decode_image(picture, max_pixels=19_200).size == (WIDTH, HEIGHT)


def test_a_truncated_jpeg_is_a_clear_error():
    with pytest.raises(ImageError, match=r"not a readable image \(truncated or corrupt JPEG data"):
        decode_image(truncated_jpeg())


def test_a_cmyk_jpeg_keeps_its_colours():
    assert_is_the_table(decode_image(cmyk_jpeg()))


def test_a_16_bit_png_is_scaled_not_clipped():
    grey = np.asarray(decode_image(grey16_png()))[:, :, 0].astype(int)
    assert grey[0, 0] == 0 and grey[0, -1] == 255
    assert abs(grey[0, WIDTH // 2] - 128) <= 2  # mid-grey stays mid-grey (clipping would make it 255)


@pytest.mark.parametrize("fmt", ["JPEG", "PNG", "WEBP"])
def test_an_exif_rotated_photo_comes_upright(fmt):
    assert_is_the_table(decode_image(exif_rotated(fmt)))


def test_palette_alpha_and_animated_images_become_rgb():
    table = Image.fromarray(table_picture())
    assert_is_the_table(decode_image(encoded(table.quantize(64), "PNG")))
    rgba = table.convert("RGBA")
    rgba.putalpha(Image.new("L", table.size, 255))
    rgba.paste((0, 0, 0, 0), (0, 0, 10, 10))  # a transparent corner shows as white, not black
    decoded = decode_image(encoded(rgba, "PNG"))
    assert_is_the_table(decoded)
    assert tuple(np.asarray(decoded)[2, 2]) == (255, 255, 255)
    blank = Image.new("RGB", table.size, (0, 255, 0))
    for fmt in ("PNG", "WEBP"):
        animation = encoded(table, fmt, save_all=True, append_images=[blank], duration=100, lossless=True)
        assert Image.open(io.BytesIO(animation)).n_frames == 2
        assert_is_the_table(decode_image(animation))  # the first frame, not the green one


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"GIF89a" + b"\x00" * 20, "GIF images are not accepted; send JPEG, PNG or WebP"),
        (b"BM" + b"\x00" * 40, "BMP images are not accepted"),
        (b"\x00\x00\x00\x18ftypheic" + b"\x00" * 20, "HEIC/AVIF images are not accepted"),
        (b"%!PS-Adobe-3.0 EPSF", "PostScript images are not accepted"),
    ],
)
def test_other_formats_are_refused_by_name(data, message):
    with pytest.raises(UnsupportedImageFormat, match=message):
        decode_image(data)


def test_garbage_empty_and_tiny_files_are_clear_errors(tmp_path):
    with pytest.raises(ImageError, match=r"not a readable image \(the file is not JPEG, PNG or WebP\)"):
        decode_image(b"hello, world")
    with pytest.raises(ImageError, match="the file is empty"):
        decode_image(b"")
    with pytest.raises(ImageError, match="the image is 4 x 200; each side must be at least 8 pixels"):
        decode_image(encoded(Image.new("RGB", (4, 200)), "PNG"))
    with pytest.raises(ImageError, match=r"not a readable image \(a corrupt PNG header"):
        decode_image(b"\x89PNG\r\n\x1a\n" + b"\x00" * 40)
    path = tmp_path / "bomb.png"
    path.write_bytes(png_bomb())
    with pytest.raises(ImageTooLarge, match=r"bomb\.png: the image declares over"):
        load_image(path)  # a file on disk goes through the same checks, its name in the message


def test_a_large_jpeg_is_decoded_at_reduced_scale():
    big = Image.fromarray(table_picture()).resize((WIDTH * 20, HEIGHT * 20), Image.Resampling.NEAREST)
    small = decode_image(encoded(big, "JPEG", quality=90), max_side=WIDTH)
    assert_is_the_table(small)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    prefix=st.sampled_from([b"", b"\xff\xd8\xff", b"\x89PNG\r\n\x1a\n", b"RIFF\x00\x00\x00\x00WEBPVP8 "]),
    body=st.binary(max_size=2048),
)
def test_random_bytes_give_an_image_or_an_image_error(prefix, body):
    try:
        image = decode_image(prefix + body)
    except ImageError as exc:
        assert str(exc) and "\n" not in str(exc)
    else:
        assert image.mode == "RGB" and min(image.size) >= 8


@settings(max_examples=60, deadline=None)
@given(
    data=st.data(),
    fmt=st.sampled_from(["JPEG", "PNG", "WEBP"]),
    keep=st.floats(0.05, 0.95),
)
def test_any_cut_or_bit_flip_of_a_real_photo_gives_an_image_or_an_image_error(data, fmt, keep):
    whole = bytearray(encoded(Image.fromarray(table_picture()), fmt))
    cut = bytes(whole[: max(16, int(len(whole) * keep))])
    flips = data.draw(st.lists(st.integers(0, len(cut) - 1), max_size=8))
    mutated = bytearray(cut)
    for i in flips:
        mutated[i] ^= 0xFF
    for candidate in (cut, bytes(mutated)):
        try:
            image = decode_image(candidate)
        except ImageError as exc:
            assert str(exc) and "\n" not in str(exc)
        else:
            assert image.mode == "RGB"
