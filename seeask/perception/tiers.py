"""Which perception tier a photo gets: OWLv2 + CLIP when their weights load, else the packaged one.

* Models the user named (``--detector``/``--clip`` or ``SEEASK_DETECTOR``/``SEEASK_CLIP``) must load:
  if any cannot, one error names every missing model and how to get it.
* The default models, when they cannot load (not cached and offline, no network, transformers not
  installed), give way to the packaged tier, and ``Tier.summary`` says so in one line.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from seeask.perception.models import (
    DEFAULT_CLIP,
    DEFAULT_DETECTOR,
    WeightsNotFound,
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


def choose_tier(
    detector: str | None = None, clip: str | None = None, device: str = "auto", threshold: float | None = None
) -> Tier:
    """The open-vocabulary tier if its models load, else the packaged one (only when both are defaults)."""
    det = model_choice(detector, "SEEASK_DETECTOR", DEFAULT_DETECTOR)
    vlm = model_choice(clip, "SEEASK_CLIP", DEFAULT_CLIP)
    roles = [("detector", det, "--detector", "SEEASK_DETECTOR"), ("CLIP", vlm, "--clip", "SEEASK_CLIP")]
    missing = []
    for role, choice, flag, variable in roles:
        reason = why_unloadable(choice.name)
        if reason is not None:
            missing.append((role, choice.name, reason, flag, variable))
    try:
        import transformers  # noqa: F401
    except ImportError:
        missing = [
            (role, choice.name, "transformers is not installed (pip install transformers)", flag, variable)
            for role, choice, flag, variable in roles
        ]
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
