"""Open-vocabulary detection with OWLv2 or OWL-ViT through transformers.

The paper used Detic (a closed-set detector trained with image-level labels over 21k classes); OWLv2 is
its modern open-vocabulary equivalent in transformers: it scores every image patch against free-text
queries, so the vocabulary is whatever SeeAsk asks for, the built-in household list plus the nouns of the
current instruction. Detections keep a distribution over the queries (not only the top label), are
thresholded on their best score, and duplicates are removed class-agnostically (greedy NMS on boxes).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from PIL import Image

from seeask.perception.models import DEFAULT_DETECTOR, load_pretrained, model_name, resolve_device

LABELS_KEPT = 5  # a detection reports at most this many labels, each with at least MIN_LABEL probability
MIN_LABEL = 0.05


@dataclass(frozen=True)
class Detections:
    """Detections of one image as arrays (supervision-style): row k is one object."""

    boxes: np.ndarray  # (K, 4) x0 y0 x1 y1 pixels
    scores: np.ndarray  # (K,) best query score
    label_probs: np.ndarray  # (K, Q) distribution over ``queries``
    queries: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.scores)

    def labels(self, k: int) -> dict[str, float]:
        """The top labels of detection k with their probabilities (renormalised)."""
        order = np.argsort(-self.label_probs[k])[:LABELS_KEPT]
        kept = {
            self.queries[q]: float(self.label_probs[k, q])
            for q in order
            if self.label_probs[k, q] >= MIN_LABEL
        }
        if not kept:
            kept = {self.queries[int(order[0])]: 1.0}
        total = sum(kept.values())
        return {name: round(p / total, 4) for name, p in kept.items()}


def non_max_suppression(boxes: np.ndarray, scores: np.ndarray, iou: float) -> np.ndarray:
    """Indices kept by greedy class-agnostic NMS, best score first."""
    order = np.argsort(-scores)
    keep: list[int] = []
    area = (boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1])
    while len(order):
        i, rest = order[0], order[1:]
        keep.append(int(i))
        ix = np.clip(
            np.minimum(boxes[i, 2], boxes[rest, 2]) - np.maximum(boxes[i, 0], boxes[rest, 0]), 0, None
        )
        iy = np.clip(
            np.minimum(boxes[i, 3], boxes[rest, 3]) - np.maximum(boxes[i, 1], boxes[rest, 1]), 0, None
        )
        inter = ix * iy
        overlap = inter / (area[i] + area[rest] - inter + 1e-9)
        order = rest[overlap <= iou]
    return np.array(keep, dtype=int)


class OpenVocabularyDetector:
    """OWLv2 / OWL-ViT by id or folder (default $SEEASK_DETECTOR or google/owlv2-base-patch16-ensemble)."""

    def __init__(
        self,
        model: str | None = None,
        device: str = "auto",
        threshold: float = 0.1,
        nms_iou: float = 0.5,
        max_detections: int = 40,
    ):
        self.name = model_name(model, "SEEASK_DETECTOR", DEFAULT_DETECTOR)
        self.device = device
        self.threshold = threshold
        self.nms_iou = nms_iou
        self.max_detections = max_detections
        self._model = None

    def _load(self):
        if self._model is None:
            from transformers import AutoModelForZeroShotObjectDetection, AutoProcessor

            self._processor, model = load_pretrained(
                self.name,
                "detector",
                "SEEASK_DETECTOR",
                "--detector",
                AutoProcessor,
                AutoModelForZeroShotObjectDetection,
            )
            if model.config.model_type not in ("owlv2", "owlvit"):
                from seeask.errors import ModelNotFoundError

                raise ModelNotFoundError(
                    f"detector {self.name!r} is a {model.config.model_type!r} model; SeeAsk reads OWLv2 and "
                    "OWL-ViT detections (set --detector to one of those)"
                )
            self.device = resolve_device(self.device)
            self._model = model.to(self.device).eval()
        return self._processor, self._model

    def detect(self, image: Image.Image, queries: Sequence[str]) -> Detections:
        import torch

        processor, model = self._load()
        queries = tuple(dict.fromkeys(queries))
        max_length = getattr(model.config.text_config, "max_position_embeddings", 16)
        inputs = processor(
            text=[list(queries)],
            images=image,
            return_tensors="pt",
            padding="max_length",
            truncation=True,
            max_length=max_length,
        ).to(self.device)
        with torch.no_grad():
            out = model(**inputs)
        probs = torch.sigmoid(out.logits[0]).float().cpu().numpy()  # (patches, Q)
        cxcywh = out.pred_boxes[0].float().cpu().numpy()
        # OWLv2 predicts on the image padded to a square at the bottom and right; OWL-ViT on the image
        if model.config.model_type == "owlv2":
            scale = np.array([max(image.size)] * 2, dtype=float)
        else:
            scale = np.array(image.size, dtype=float)
        boxes = np.concatenate(
            [(cxcywh[:, :2] - cxcywh[:, 2:] / 2) * scale, (cxcywh[:, :2] + cxcywh[:, 2:] / 2) * scale], axis=1
        )
        boxes[:, [0, 2]] = boxes[:, [0, 2]].clip(0, image.width)
        boxes[:, [1, 3]] = boxes[:, [1, 3]].clip(0, image.height)
        scores = probs.max(axis=1)
        valid = (
            (scores >= self.threshold) & (boxes[:, 2] - boxes[:, 0] >= 2) & (boxes[:, 3] - boxes[:, 1] >= 2)
        )
        idx = np.flatnonzero(valid)
        keep = idx[non_max_suppression(boxes[idx], scores[idx], self.nms_iou)][: self.max_detections]
        label_probs = probs[keep] / probs[keep].sum(axis=1, keepdims=True).clip(1e-12)
        return Detections(boxes[keep], scores[keep], label_probs, queries)
