"""Which perception tier a photo gets: OWLv2 + CLIP when their weights load, else the packaged one.

* Models the user named (``--detector``/``--clip`` or ``SEEASK_DETECTOR``/``SEEASK_CLIP``) must load:
  if any cannot, one error names every missing model and how to get it.
* The default models, when they cannot load (not cached and offline, no network, transformers not
  installed), give way to the packaged tier, and ``Tier.summary`` says so in one line.
"""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass
from typing import Any

from seeask.perception.models import (
    DEFAULT_CLIP,
    DEFAULT_DETECTOR,
    ModelChoice,
    WeightsNotFound,
    is_cached,
    looks_like_path,
    model_choice,
    why_unloadable,
)

OPEN_VOCABULARY = "open-vocabulary"
PACKAGED = "packaged"
OWL_THRESHOLD = 0.1
PACKAGED_THRESHOLD = 0.08  # objectness; chosen on the tuning photos and rendered worlds (docs/perception.md)


@dataclass(frozen=True)
class Tier:
    name: str  # OPEN_VOCABULARY or PACKAGED
    label: str  # a few words for the page's status line
    summary: str  # one line for the terminal
    detector: Any
    clip: Any  # the ClipModel, or None in the packaged tier


def packaged_tier(threshold: float | None = None, why: str = "") -> Tier:
    from seeask.perception.centernet import PackagedDetector

    detector = PackagedDetector(threshold=PACKAGED_THRESHOLD if threshold is None else threshold)
    detector.load()
    summary = "perception: packaged COCO detector (80 classes, closed vocabulary) + colours from pixels"
    label = "packaged COCO detector + pixel colours"
    return Tier(PACKAGED, label, summary + (f" - {why}" if why else ""), detector, None)


def _roles(detector: str | None, clip: str | None) -> list[tuple[str, ModelChoice, str, str]]:
    det = model_choice(detector, "SEEASK_DETECTOR", DEFAULT_DETECTOR)
    vlm = model_choice(clip, "SEEASK_CLIP", DEFAULT_CLIP)
    return [("detector", det, "--detector", "SEEASK_DETECTOR"), ("CLIP", vlm, "--clip", "SEEASK_CLIP")]


def _unloadable(roles) -> list[tuple[str, str, str, str, str]]:
    """(role, name, why, flag, variable) of each model that cannot load, seen without loading any."""
    if importlib.util.find_spec("transformers") is None:
        why = "transformers is not installed (pip install transformers)"
        return [(role, choice.name, why, flag, variable) for role, choice, flag, variable in roles]
    missing = []
    for role, choice, flag, variable in roles:
        reason = why_unloadable(choice.name)
        if reason is not None:
            missing.append((role, choice.name, reason, flag, variable))
    return missing


def expected_tier(detector: str | None = None, clip: str | None = None) -> str:
    """The tier ``choose_tier`` picks, told without loading a model (OPEN_VOCABULARY or PACKAGED), so a
    caller knows whether the instruction's nouns will be queries before it perceives. Weights that are
    there but fail to load still fall back to the packaged tier when chosen."""
    return PACKAGED if _unloadable(_roles(detector, clip)) else OPEN_VOCABULARY


def downloads_weights(detector: str | None = None, clip: str | None = None) -> bool:
    """Whether choosing the tier now would first download weights (a hub id not cached, the hub there)."""
    roles = _roles(detector, clip)
    return not _unloadable(roles) and any(
        not looks_like_path(choice.name) and not is_cached(choice.name) for _, choice, _, _ in roles
    )


def choose_tier(
    detector: str | None = None, clip: str | None = None, device: str = "auto", threshold: float | None = None
) -> Tier:
    """The open-vocabulary tier if its models load, else the packaged one (only when both are defaults)."""
    roles = _roles(detector, clip)
    (_, det, _, _), (_, vlm, _, _) = roles
    missing = _unloadable(roles)
    explicit = det.explicit or vlm.explicit
    if missing and explicit:
        raise WeightsNotFound(missing)
    if missing:
        return packaged_tier(threshold, _fallback_reason(missing))
    from seeask.perception.clip_scorer import ClipModel
    from seeask.perception.detector import OpenVocabularyDetector

    owl = OpenVocabularyDetector(
        det.name, device=device, threshold=OWL_THRESHOLD if threshold is None else threshold
    )
    scorer = ClipModel(vlm.name, device=device)
    for model in (owl, scorer):  # both tried, so one message names every model that did not load
        try:
            model._load()
        except WeightsNotFound as exc:
            missing += exc.missing
    if missing and explicit:
        raise WeightsNotFound(missing)
    if missing:
        return packaged_tier(threshold, _fallback_reason(missing))
    summary = f"perception: open vocabulary, detector {det.name} + CLIP {vlm.name}"
    return Tier(OPEN_VOCABULARY, "open vocabulary: OWLv2 + CLIP", summary, owl, scorer)


def _fallback_reason(missing) -> str:
    ids = " ".join(name for _, name, _, _, _ in missing if not looks_like_path(name))
    reasons = {reason for _, _, reason, _, _ in missing}
    if len(reasons) == 1:
        why = reasons.pop()
    else:
        why = "; ".join(f"{role}: {reason}" for role, _, reason, _, _ in missing)
    return f"OWLv2/CLIP weights unavailable ({why}); `hf download {ids}` for open vocabulary"
