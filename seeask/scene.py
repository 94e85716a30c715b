"""Scene and SceneObject: the interchange format between perception and everything after it.

A scene is what the robot sees: an image size and a list of objects, each with an id, a pixel box and a
label (or a distribution over labels). Everything else (3D position, colour attributes, a description)
is optional, so an annotated photo with ids, labels and boxes alone works end to end. Validation is
pydantic's; every error is re-raised as a ``SceneError`` whose message names the bad field, e.g.
``objects[1].box: x1 (300) must be greater than x0 (412)``. Unknown fields are kept and written back,
with a ``SceneWarning`` naming them, so a misspelt key is never silently ignored. Files are read as people
write them: a UTF-8 byte-order mark is fine, and the British "colour" is "color".
"""

from __future__ import annotations

import json
import warnings
from difflib import get_close_matches
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationError,
    field_validator,
    model_validator,
)

from seeask.errors import SceneError, SceneWarning
from seeask.vocabulary import COLORS, canonical_color, color_weights, shade

UNKNOWN = "unknown"  # reserved label: the share of a detection that no kind explains (docs/scene-format.md)


class ImageInfo(BaseModel):
    """Size of the camera image the boxes live in; ``path`` is relative to the scene file."""

    model_config = ConfigDict(extra="allow")

    width: int = Field(gt=0)
    height: int = Field(gt=0)
    path: str | None = None


class SceneObject(BaseModel):
    """One detected or annotated object on the table."""

    model_config = ConfigDict(extra="allow")

    @model_validator(mode="before")
    @classmethod
    def _as_people_write_it(cls, data: Any) -> Any:
        """A "bbox" is a mistake worth naming; "colour", and a colour given beside the label rather than
        in ``attributes``, mean ``attributes.color``."""
        if not isinstance(data, dict):
            return data
        if "bbox" in data and "box" not in data:
            raise ValueError("use 'box' for the pixel box [x0, y0, x1, y1], not 'bbox'")
        attributes = data.get("attributes", {})
        if not isinstance(attributes, dict):
            return data
        data, attributes = dict(data), dict(attributes)
        places = [(attributes, "attributes.", "color"), (attributes, "attributes.", "colour")]
        places += [(data, "", "color"), (data, "", "colour")]
        given = [(where, key) for where, _, key in places if key in where]
        if len(given) > 1:
            names = ", ".join(f"{prefix}{key}" for where, prefix, key in places if key in where)
            raise ValueError(f"give the colour once, as attributes.color (found {names})")
        if given:
            where, key = given[0]
            attributes["color"] = where.pop(key)
            data["attributes"] = attributes
        return data

    id: str = Field(min_length=1)
    box: tuple[float, float, float, float]
    label: str | None = None
    labels: dict[str, float] | None = None
    position: tuple[float, float, float] | None = None
    attributes: dict[str, Any] = Field(default_factory=dict)
    description: str | None = None
    score: float | None = Field(default=None, gt=0.0, le=1.0)

    @field_validator("box")
    @classmethod
    def _box_is_ordered(cls, box: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        x0, y0, x1, y1 = box
        if not all(np.isfinite(box)):
            raise ValueError(f"coordinates must be finite numbers, got {list(box)}")
        if x1 <= x0:
            raise ValueError(f"x1 ({x1:g}) must be greater than x0 ({x0:g})")
        if y1 <= y0:
            raise ValueError(f"y1 ({y1:g}) must be greater than y0 ({y0:g})")
        return box

    @field_validator("labels")
    @classmethod
    def _labels_are_a_distribution(cls, labels: dict[str, float] | None) -> dict[str, float] | None:
        if labels is None:
            return None
        if not labels:
            raise ValueError("must name at least one label")
        if any(not name.strip() for name in labels):
            raise ValueError("label names must not be empty")
        if any(not np.isfinite(p) or p < 0 for p in labels.values()):
            raise ValueError("probabilities must be finite and non-negative")
        total = sum(labels.values())
        if total <= 0:
            raise ValueError("probabilities must not all be zero")
        return {name: p / total for name, p in labels.items()}

    @field_validator("attributes")
    @classmethod
    def _color_is_a_colour_phrase(cls, attributes: dict[str, Any]) -> dict[str, Any]:
        """Colours are kept as written, except that names of COLORS' synonyms fold onto them (not a shaded
        one such as "navy": its darkness tells it from a light blue).

        Any phrase with a letter, or a #rrggbb code, is a colour a person may write ("dark blue", "clear");
        ``vocabulary.color_weights`` reads it onto the 13 colours when a question needs them.
        """
        if "color" not in attributes:
            return attributes
        raw = attributes["color"]
        if isinstance(raw, str):
            raw = {raw: 1.0}
        if not isinstance(raw, dict) or not raw:
            raise ValueError("color must be a colour name or a non-empty {colour: probability} mapping")
        color: dict[str, float] = {}
        for name, p in raw.items():
            phrase = " ".join(str(name).lower().split())
            if not any(ch.isalpha() for ch in phrase) and not color_weights(phrase):
                examples = ", ".join(COLORS[:4])
                raise ValueError(f"color {name!r} is not a colour name (e.g. {examples}, 'dark blue')")
            if not shade(phrase):  # "navy" stays navy: it says dark blue, which "light blue" is not
                phrase = canonical_color(phrase) or phrase
            if not isinstance(p, int | float) or not np.isfinite(p) or p < 0:
                raise ValueError(f"color probability of {name!r} must be a non-negative number")
            color[phrase] = color.get(phrase, 0.0) + float(p)
        total = sum(color.values())
        if total <= 0:
            raise ValueError("color probabilities must not all be zero")
        return {**attributes, "color": {c: p / total for c, p in color.items()}}

    @model_validator(mode="after")
    def _has_a_label(self) -> SceneObject:
        if self.label is None and self.labels is None:
            raise ValueError("needs 'label' or 'labels'")
        if self.label is not None and not self.label.strip():
            raise ValueError("label must not be empty")
        return self

    @property
    def label_distribution(self) -> dict[str, float]:
        """Labels with probabilities summing to 1 (``label`` alone counts as certain)."""
        if self.labels is not None:
            return self.labels
        return {self.label: 1.0}

    @property
    def name(self) -> str:
        """The most likely label that names a kind: what the robot calls this object."""
        if self.label is not None:
            return self.label
        return spoken_name(self.label_distribution)


def spoken_name(labels: dict[str, float]) -> str:
    """The most likely of ``labels`` that names a kind, or "object" when only ``UNKNOWN`` has mass."""
    named = {label: p for label, p in labels.items() if label != UNKNOWN}
    return max(named, key=named.get) if named else "object"


class Scene(BaseModel):
    """A tabletop scene: the objects the robot can grasp and the image they were seen in.

    Numpy views (``boxes``, ``planar``) are indexed like ``objects`` and computed once.
    """

    model_config = ConfigDict(extra="allow")

    image: ImageInfo | None = None
    objects: list[SceneObject]
    _source_dir: Path | None = PrivateAttr(default=None)

    @model_validator(mode="after")
    def _objects_are_consistent(self) -> Scene:
        if not self.objects:
            raise ValueError("objects: a scene needs at least one object")
        seen: set[str] = set()
        for i, obj in enumerate(self.objects):
            if obj.id in seen:
                raise ValueError(f"objects[{i}].id: {obj.id!r} is used by an earlier object")
            seen.add(obj.id)
            if self.image is not None:
                x0, y0, x1, y1 = obj.box
                if x1 <= 0 or y1 <= 0 or x0 >= self.image.width or y0 >= self.image.height:
                    raise ValueError(
                        f"objects[{i}].box: {list(obj.box)} lies outside the "
                        f"{self.image.width}x{self.image.height} image"
                    )
        return self

    # -- construction and serialisation -------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: Any, source: str = "scene") -> Scene:
        """Validate a parsed scene JSON; raises SceneError naming the first bad field."""
        if not isinstance(data, dict):
            raise SceneError(f"{source}: a scene must be a JSON object, got {type(data).__name__}")
        try:
            scene = cls.model_validate(data)
        except ValidationError as exc:
            raise SceneError(f"{source}: {_describe_validation_error(exc)}") from None
        unused = unused_keys_note(data, source)
        if unused:
            warnings.warn(unused, SceneWarning, stacklevel=2)
        return scene

    @classmethod
    def load(cls, path: str | Path) -> Scene:
        """Read and validate a scene JSON file."""
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8-sig")  # a BOM (Windows editors) is fine
        except FileNotFoundError:
            raise SceneError(f"{path}: no such scene file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise SceneError(f"{path}: cannot read scene file ({exc})") from None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise SceneError(
                f"{path}: not valid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}"
            ) from None
        scene = cls.from_dict(data, source=str(path))
        scene._source_dir = path.parent
        return scene

    def to_dict(self) -> dict[str, Any]:
        """The scene JSON as a dict, unknown fields included, unset optional fields left out."""
        return self.model_dump(mode="json", exclude_none=True, exclude_defaults=False)

    def save(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_dict(), indent=2) + "\n", encoding="utf-8")

    # -- views over objects -------------------------------------------------------------------------

    def __len__(self) -> int:
        return len(self.objects)

    @property
    def image_path(self) -> Path | None:
        """The image file, resolved against the folder of the scene file it was loaded from."""
        if self.image is None or self.image.path is None:
            return None
        path = Path(self.image.path)
        return path if path.is_absolute() or self._source_dir is None else self._source_dir / path

    @cached_property
    def ids(self) -> list[str]:
        return [obj.id for obj in self.objects]

    def index(self, object_id: str) -> int:
        """Position of ``object_id`` in ``objects``; SceneError when the scene has no such object."""
        try:
            return self.ids.index(object_id)
        except ValueError:
            raise SceneError(f"the scene has no object with id {object_id!r}") from None

    @cached_property
    def boxes(self) -> np.ndarray:
        """(N, 4) pixel boxes x0 y0 x1 y1."""
        return np.array([obj.box for obj in self.objects], dtype=float)

    @cached_property
    def image_size(self) -> tuple[float, float]:
        """(width, height) of the image; without one, the extent of the boxes stands in."""
        if self.image is not None:
            return float(self.image.width), float(self.image.height)
        return float(self.boxes[:, 2].max()), float(self.boxes[:, 3].max())

    @cached_property
    def has_positions(self) -> bool:
        """True when every object has a 3D position, so relations can use the table plane."""
        return all(obj.position is not None for obj in self.objects)

    @cached_property
    def prior(self) -> np.ndarray:
        """P(x): detection confidence where given, else uniform (normalised by the belief code)."""
        return np.array([obj.score if obj.score is not None else 1.0 for obj in self.objects])


# The keys of the scene format, those SeeAsk's own tools add (simulator, renderer, perception), and the
# comments JSON has no syntax for: known, so only a key nothing knows gets a SceneWarning.
COMMENT_KEYS = frozenset({"note", "notes", "comment", "comments"})
SCENE_KEYS = frozenset({"image", "objects", "world_seed", "noise", "detector", "scorer", "masks"})
SCENE_KEYS |= {"camera", "table_frame", "camera_to_base"}  # seeask.robot.rgbd: the RGB-D frame's geometry
SCENE_KEYS |= {"grasp_plans"}  # seeask.robot.grasp_planner: the plans made on that frame
SCENE_KEYS |= COMMENT_KEYS
IMAGE_KEYS = frozenset({"width", "height", "path"}) | COMMENT_KEYS
OBJECT_KEYS = frozenset(
    {"id", "box", "label", "labels", "position", "attributes", "description", "score", "color", "colour"}
    | {"mask_value", "visible_pixels"}
    | {"extent", "geometry"}  # seeask.robot.rgbd: size and what depth measured
    | COMMENT_KEYS
)


def unused_keys_note(data: dict[str, Any], source: str = "scene") -> str | None:
    """The SceneWarning's text for a scene dict with keys nothing reads (the HTTP API returns it too,
    since a client never sees a Python warning), or None."""
    unknown = _unknown_keys(data)
    return f"{source}: kept but not used: {', '.join(unknown)}" if unknown else None


def _unknown_keys(data: dict[str, Any]) -> list[str]:
    """Where a scene dict has keys no part of SeeAsk reads, e.g. ``objects[0].lable (did you mean
    'label'?)``."""
    found = [(key, "", SCENE_KEYS) for key in data]
    if isinstance(data.get("image"), dict):
        found += [(key, "image.", IMAGE_KEYS) for key in data["image"]]
    for i, obj in enumerate(data.get("objects") or []):
        found += [(key, f"objects[{i}].", OBJECT_KEYS) for key in obj]
    out = []
    for key, where, known in found:
        if key not in known:
            close = get_close_matches(str(key), sorted(known), n=1, cutoff=0.7)
            out.append(f"{where}{key}" + (f" (did you mean {close[0]!r}?)" if close else ""))
    return out


def _describe_validation_error(exc: ValidationError) -> str:
    """First pydantic error as 'objects[1].box: message', the way a person would point at it."""
    err = exc.errors()[0]
    where = ""
    for part in err["loc"]:
        if isinstance(part, int):
            where += f"[{part}]"
        elif part.startswith("function-") or part in {"tuple", "dict", "list"}:
            continue
        else:
            where += f".{part}" if where else part
    message = err["msg"].removeprefix("Value error, ")
    box_field = ".box" in where or where.startswith("box")
    if err["type"] == "missing" and isinstance(err["loc"][-1], str):  # a field, not a tuple's 4th number
        message = "this required field is missing"
    elif box_field and err["type"] != "value_error":
        where = where.split(".box")[0] + ".box"
        message = f"must be four numbers [x0, y0, x1, y1] in pixels, got {err['input']!r}"
    return f"{where}: {message}" if where else message
