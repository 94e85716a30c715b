"""Seeing what the detector cannot name (issue 25): objects by objectness with an "unknown" share, things
that stand out from the table in depth, tiles for wide photos, and colours from the outer surface.

Reference boxes come from the hand-labelled tabletop photos (seeask/perception/data/photos, drawn by a
person) or from the tests' own ray caster (tests/synthetic_rgbd.py); none is made by the code under test.
"""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest
from PIL import Image
from synthetic_rgbd import pixel_box, ray_cast

from seeask.errors import ImageError, LabelsError
from seeask.perception import tiling
from seeask.perception.centernet import MAX_AREA, PackagedDetector
from seeask.perception.depth_objects import stand_out
from seeask.perception.detector import _iou
from seeask.perception.pipeline import Perceiver
from seeask.perception.pixel_colors import color_distributions
from seeask.perception.tabletop import tabletop
from seeask.perception.unknown import NAMED, toward_unknown
from seeask.scene import UNKNOWN, spoken_name
from seeask.sim.bench.photo_bench import panorama
from seeask.vocabulary import COLOR_RGB, COLORS

BLOCK = ((0.05, 0.6, 0.0), (0.06, 0.06, 0.05))  # world boxes: (x, y, base z), (size x, y, z), metres
CAN = ((-0.12, 0.5, 0.0), (0.07, 0.07, 0.10))


def photo(name: str):
    return next(p for p in tabletop() if p.name == name)


def labelled_box(name: str, what: str) -> np.ndarray:
    return np.array(next(o.box for o in photo(name).objects if o.name == what), float)


@pytest.fixture(scope="module")
def packaged():
    return Perceiver(detector=None, clip=None, threshold=None)


def test_a_confident_class_is_named_whole_and_a_guess_is_mostly_unknown():
    scores = np.zeros((3, 4))
    scores[0] = [0.7, 0.1, 0.0, 0.0]  # as sure as the detector gets: no unknown share
    scores[1] = [0.2, 0.15, 0.05, 0.0]  # a guess: the classes keep their proportions, the rest unknown
    scores[2] = [0.0, 0.0, 0.0, 0.0]  # nothing: all unknown
    p = toward_unknown(scores)
    assert np.allclose(p.sum(axis=1), 1.0)
    assert p[0, -1] == 0.0 and p[0, 0] == pytest.approx(1.0)  # 0.1 is under half of 0.7: no alternative
    assert p[1, -1] == pytest.approx(1 - 0.2 / NAMED)
    assert p[1, 0] / p[1, 1] == pytest.approx(0.2 / 0.15) and p[1, 2] == 0.0
    assert p[2, -1] == 1.0
    assert (
        spoken_name({"scissors": 0.2, UNKNOWN: 0.8}) == "scissors" and spoken_name({UNKNOWN: 1.0}) == "object"
    )


def test_the_desk_photos_pencil_gets_a_box_and_an_unknown_share_and_no_box_covers_the_desk():
    """The desk photo: the pencil was 'scissors', and a box over the whole desk was 'scissors 0.09'."""
    desk = photo("stuff")
    image = Image.open(desk.file)
    found = PackagedDetector().detect(image)
    pencil = int(np.argmax(_iou(labelled_box("stuff", "pencil"), found.boxes)))
    assert _iou(labelled_box("stuff", "pencil"), found.boxes[pencil : pencil + 1])[0] >= 0.5
    labels = found.labels(pencil)
    assert labels[UNKNOWN] >= 0.3 and spoken_name(labels) == "scissors"
    assert {"knife", "toothbrush"} <= set(labels)  # its other guesses are kept: all long and thin
    area = (found.boxes[:, 2] - found.boxes[:, 0]) * (found.boxes[:, 3] - found.boxes[:, 1])
    assert area.max() <= MAX_AREA * image.width * image.height
    for box in desk.boxes():  # every object on the desk is boxed
        assert _iou(box, found.boxes).max() >= 0.5


def test_a_cup_the_detector_is_sure_of_keeps_its_name(packaged):
    scene = packaged.perceive(photo("coffee").file).scene
    cup = next(o for o in scene.objects if o.name == "cup")
    assert cup.label_distribution.get(UNKNOWN, 0.0) < 0.05 and cup.id == "cup-1"


def strip(names: list[str]) -> tuple[Image.Image, np.ndarray]:
    return panorama([photo(name) for name in names])


def test_squares_cover_a_wide_photo_and_photos_of_small_things_only():
    normal = np.array([[100, 100, 300, 320]], float)
    assert tiling.tiles_for(640, 480, normal, 512) == []
    squares = tiling.tiles_for(1800, 400, normal, 512)
    assert {t.side for t in squares} == {400} and squares[0].x0 == 0 and squares[-1].box[2] == 1800
    for a, b in itertools.pairwise(squares):
        assert a.box[2] - b.x0 >= tiling.OVERLAP * 400
    # objects of 100 pixels on a 4:1 photo are small in its letterbox, not in its squares: no closer look
    ordinary = np.array([[700, 100, 800, 200]] * 3, float)
    assert {t.side for t in tiling.tiles_for(1920, 480, ordinary, 512)} == {480}
    small = tiling.tiles_for(1200, 900, np.array([[10, 10, 40, 40]] * 3, float), 512)
    assert {t.side for t in small} == {450}  # seen twice as large
    covered = np.zeros((900, 1200), int)
    for t in small:
        covered[t.y0 : t.y0 + t.side, t.x0 : t.x0 + t.side] += 1
    assert covered.min() >= 1 and (covered >= 2).mean() > 0.4


def test_a_panorama_is_seen_in_squares_and_finds_more_than_the_whole():
    image, truth = strip(["stuff", "smarties", "rubber-whale", "coffee"])
    assert image.width > 4 * image.height
    tiled = PackagedDetector().detect(image)
    whole = PackagedDetector(tiles=False).detect(image)

    def found(d) -> int:
        return sum(_iou(box, d.boxes).max() >= 0.5 for box in truth) if len(d) else 0

    assert found(tiled) >= found(whole) + 3, (found(tiled), found(whole), len(truth))


def on_canvas(image: Image.Image, size: tuple[int, int], colour: int, left: bool):
    """``image`` pasted onto a plain canvas of ``size`` (at its left edge or centred), and its offset."""
    canvas = Image.new("RGB", size, (colour,) * 3)
    x = 0 if left else (size[0] - image.width) // 2
    y = (size[1] - image.height) // 2
    canvas.paste(image, (x, y))
    return canvas, x, y


@pytest.mark.parametrize("ratio", [2, 3, 4, 6])
@pytest.mark.parametrize(("colour", "left"), [(200, False), (0, False), (255, True)])
def test_a_desk_photo_on_a_wide_plain_canvas_gives_the_desks_objects_and_no_more(ratio, colour, left):
    """Padding adds nothing to look at: the same five things, no piece of one boxed as another (the
    letterbox once made them 'small', and squares so close that each boxed a piece: 5 objects became 10)."""
    image = Image.open(photo("stuff").file).convert("RGB")
    alone = PackagedDetector().detect(image).boxes
    canvas, x, y = on_canvas(image, (ratio * image.height, image.height), colour, left)
    padded = PackagedDetector().detect(canvas).boxes - [x, y, x, y]
    assert len(padded) == len(alone) == len(photo("stuff").objects)
    overlap = _iou_matrix(alone, padded)
    assert (overlap.max(axis=1) >= 0.5).all() and (overlap.max(axis=0) >= 0.5).all()
    assert len(set(overlap.argmax(axis=1))) == len(alone)  # one to one
    for box in photo("stuff").boxes():
        assert _iou(box, padded).max() >= 0.5


def _iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.array([_iou(box, b) for box in a])


def test_small_things_far_away_are_seen_in_closer_squares():
    """The desk photo small in the middle of a large grey frame, as from farther away: the whole frame
    at the network's input boxes under half of the desk's things; its squares find all five."""
    image = Image.open(photo("stuff").file).convert("RGB")
    canvas, x, y = on_canvas(image, (2560, 1920), 128, False)
    truth = photo("stuff").boxes() + np.array([x, y, x, y])

    def found(d) -> int:
        return sum(bool(len(d)) and _iou(box, d.boxes).max() >= 0.5 for box in truth)

    assert found(PackagedDetector(tiles=False).detect(canvas)) <= 2
    assert found(PackagedDetector().detect(canvas)) == len(truth)


def test_things_standing_out_from_the_table_are_found_in_depth_where_no_detection_is():
    depth = ray_cast([BLOCK, CAN])
    block, can = np.array(pixel_box(BLOCK, 0)), np.array(pixel_box(CAN, 0))
    found = stand_out(depth, np.zeros((0, 4)))
    assert len(found) == 2
    assert _iou(block, found).max() > 0.75 and _iou(can, found).max() > 0.75
    # the can already detected: only the block is new; millimetres or metres, the same things
    assert np.allclose(stand_out(depth, can[None]), found[_iou(block, found).argmax()][None])
    assert np.allclose(stand_out(1000 * depth, np.zeros((0, 4))), found)
    rng = np.random.default_rng(0)
    noisy = depth + rng.normal(0, 0.002, depth.shape)
    noisy[rng.random(depth.shape) < 0.03] = np.nan  # no reading
    assert len(stand_out(noisy, np.zeros((0, 4)))) == 2
    table = ray_cast([])
    assert len(stand_out(table + rng.normal(0, 0.002, table.shape), np.zeros((0, 4)))) == 0


def test_a_thing_found_only_in_depth_is_an_object_of_unknown_kind(packaged):
    """A block as grey as the table: the photo shows nothing (the detector finds nothing); depth does."""
    depth = ray_cast([BLOCK])
    image = Image.fromarray(np.full((*depth.shape, 3), 150, np.uint8))
    with pytest.raises(ImageError, match="found no object"):
        packaged.perceive(image)
    scene = packaged.perceive(image, depth=depth).scene
    assert len(scene) == 1
    block = scene.objects[0]
    assert block.label_distribution == {UNKNOWN: 1.0} and block.id == "object-1" and block.name == "object"
    assert _iou(np.array(pixel_box(BLOCK, 0)), np.array([block.box]))[0] > 0.75
    assert max(block.attributes["color"], key=block.attributes["color"].get) == "gray"
    with pytest.raises(ImageError, match="depth image is 2 x 2 pixels but the photo 320 x 240"):
        packaged.perceive(image, depth=np.ones((2, 2)))


def cup_photo() -> tuple[Image.Image, np.ndarray]:
    """A dark-red cup on its saucer seen from above: white glaze and crema inside its opening."""
    h, w = 200, 200
    rows, cols = np.mgrid[0:h, 0:w]
    pixels = np.tile(np.array([125, 38, 26], np.uint8), (h, w, 1))  # the saucer
    x0, y0, x1, y1 = 50, 30, 150, 170
    cx, a, b = 100, 50, 35  # the opening: as wide as the cup, its top on the box's top
    body = (abs(cols - cx) <= a) & (rows >= y0 + b) & (rows <= y1 - b)
    body |= ((cols - cx) / a) ** 2 + ((rows - (y1 - b)) / b) ** 2 <= 1  # the rounded base
    pixels[body] = [90, 20, 18]  # dark red wall
    opening = ((cols - cx) / a) ** 2 + ((rows - (y0 + b)) / b) ** 2 <= 1
    pixels[opening] = [235, 230, 220]  # white glaze
    pixels[((cols - cx) / (0.8 * a)) ** 2 + ((rows - (y0 + b + 5)) / (0.7 * b)) ** 2 <= 1] = [200, 150, 90]
    return Image.fromarray(pixels), np.array([[x0, y0, x1, y1]], float)


def test_a_cup_is_named_by_its_outer_wall_not_its_inside():
    image, box = cup_photo()
    as_cup = color_distributions(image, box, ["cup"])[0]
    assert COLORS[int(as_cup.argmax())] == "red"
    as_anything = color_distributions(image, box)[0]  # not known to be hollow: its inside counts
    inside = [COLORS.index(c) for c in ("white", "beige", "orange", "silver")]  # glaze and crema
    assert as_cup[inside].sum() < 0.5 * as_anything[inside].sum()
    assert as_cup[COLORS.index("red")] > as_anything[COLORS.index("red")]


def test_the_coffee_photos_cup_is_red():
    """The dark-red espresso cup was named beige or orange: GrabCut kept its bright inside."""
    coffee = photo("coffee")
    image = Image.open(coffee.file)
    found = PackagedDetector().detect(image)
    kinds = [spoken_name(found.labels(k)) for k in range(len(found))]
    cup = kinds.index("cup")
    assert _iou(labelled_box("coffee", "cup"), found.boxes[cup : cup + 1])[0] > 0.6
    colours = color_distributions(image, found.boxes, kinds)
    assert COLORS[int(colours[cup].argmax())] == "red"


def test_a_dark_object_keeps_its_dark_pixels_and_a_lit_one_loses_its_shadow():
    rng = np.random.default_rng(3)
    pixels = np.tile(np.array([175, 175, 170], float), (160, 240, 1))  # a light grey desk
    pixels[40:120, 20:100] = COLOR_RGB["black"]  # a black lid, a little lighter at its top
    pixels[40:60, 20:100] += 35
    pixels[40:120, 140:220] = COLOR_RGB["yellow"]
    pixels[80:120, 140:220] *= 0.45  # the yellow block's shaded lower part
    pixels += rng.normal(0, 4, pixels.shape)
    image = Image.fromarray(pixels.clip(0, 255).astype(np.uint8))
    named = color_distributions(image, np.array([[20, 40, 100, 120], [140, 40, 220, 120]], float))
    assert [COLORS[int(k)] for k in named.argmax(axis=1)] == ["black", "yellow"]


def test_the_photo_benchmark_scores_what_it_is_given(tmp_path):
    from seeask.sim.bench.photo_bench import PhotoResult, load_results, markdown, save_results, score

    photos = [photo("stuff"), photo("coffee")]
    perfect = {
        p.name: PhotoResult(p.name, p.boxes(), np.linspace(0.9, 0.5, len(p.objects)),
                            tuple(o.color for o in p.objects), tuple(o.color for o in p.objects))
        for p in photos
    }  # fmt: skip
    s = score(photos, perfect)["all"]
    assert s["recall"] == s["precision"] == s["colour_top1_scene"] == 1.0 and s["ap50"] == pytest.approx(1.0)
    shifted = {
        n: PhotoResult(n, r.boxes + 200, r.scores, r.colours, r.hand_colours) for n, r in perfect.items()
    }
    assert score(photos, shifted)["all"]["recall"] < 0.3
    # the split without its most crowded photo (the desk's 5 things, not the coffee's 3)
    desk_missed = score(photos, {**perfect, "stuff": shifted["stuff"]})
    assert desk_missed["all but the most crowded photo"]["left_out"] == "stuff"
    assert desk_missed["all but the most crowded photo"]["recall"] == 1.0 > desk_missed["all"]["recall"]
    assert "| all but stuff | 1 | 3 |" in markdown(desk_missed)
    save_results(perfect, tmp_path / "r.json", "test")
    assert score(photos, load_results(tmp_path / "r.json")) == score(photos, perfect)
    (tmp_path / "bad.json").write_text(json.dumps({"photos": {"stuff": {"boxes": []}}}))
    with pytest.raises(LabelsError, match=r"bad\.json: not a results file"):
        load_results(tmp_path / "bad.json")
    with pytest.raises(LabelsError, match="no result for photo"):
        score([photo("fruits")], perfect)
