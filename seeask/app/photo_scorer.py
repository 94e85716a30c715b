"""Rebuilding a photo session's CLIP scorer from its stored image, wherever the session is replayed.

A session's scene is stored as data and its photo beside it (``seeask.app.sessions``); the CLIP scorer
is not stored, since its image features are tensors. ``photo_scorer(perceiver_of)`` is the store's
``scorer_for``: a worker replaying a session made by CLIP rebuilds the scorer from the stored PNG with
its own CLIP model (the same one, by name); a scene of the packaged tier or a rendered world needs none
(the annotation scorer reads its labels). The HTTP server and the ROS node both use it.
"""

from __future__ import annotations

import io
from collections.abc import Callable

from seeask.perception.pipeline import PACKAGED_SCORER, Perceiver
from seeask.perception.scorer import Scorer
from seeask.scene import Scene


def photo_scorer(perceiver_of: Callable[[], Perceiver]) -> Callable[[Scene, bytes], Scorer | None]:
    """The ``scorer_for`` of a store whose photo sessions ``perceiver_of()``'s tier perceived."""

    def rebuild(scene: Scene, image_png: bytes) -> Scorer | None:
        from PIL import Image

        from seeask.perception.clip_scorer import ClipScorer

        named = scene.to_dict().get("scorer")
        if named in (None, PACKAGED_SCORER):
            return None  # a rendered world, or the packaged tier: the annotation scorer
        clip = perceiver_of().tier.clip
        if clip is None or clip.name != named:
            return None  # this worker has another CLIP, or none
        return ClipScorer(scene, Image.open(io.BytesIO(image_png)).convert("RGB"), clip)

    return rebuild
