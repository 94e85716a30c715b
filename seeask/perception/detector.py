"""Open-vocabulary detection with OWLv2 (default), OWL-ViT or Grounding DINO through transformers.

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
    while len(order):
        i, rest = order[0], order[1:]
        keep.append(int(i))
        overlap = _iou(boxes[i], boxes[rest])
        order = rest[overlap <= iou]
    return np.array(keep, dtype=int)


class OpenVocabularyDetector:
    """OWLv2, OWL-ViT or Grounding DINO by id or folder (default $SEEASK_DETECTOR or OWLv2-B/16)."""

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
            if model.config.model_type not in ("owlv2", "owlvit", "grounding-dino"):
                from seeask.errors import ModelNotFoundError

                raise ModelNotFoundError(
                    f"detector {self.name!r} is a {model.config.model_type!r} model; SeeAsk reads OWLv2, "
                    "OWL-ViT and Grounding DINO detections (set --detector to one of those)"
                )
            self.device = resolve_device(self.device)
            self._model = model.to(self.device).eval()
        return self._processor, self._model

    def detect(self, image: Image.Image, queries: Sequence[str]) -> Detections:
        _, model = self._load()
        queries = tuple(dict.fromkeys(queries))
        if model.config.model_type == "grounding-dino":
            boxes, probs = self._grounding_dino_scores(image, queries)
        else:
            boxes, probs = self._owl_scores(image, queries)
        boxes[:, [0, 2]] = boxes[:, [0, 2]].clip(0, image.width)
        boxes[:, [1, 3]] = boxes[:, [1, 3]].clip(0, image.height)
        scores = probs.max(axis=1)
        valid = (
            (scores >= self.threshold) & (boxes[:, 2] - boxes[:, 0] >= 2) & (boxes[:, 3] - boxes[:, 1] >= 2)
        )
        idx = np.flatnonzero(valid)
        keep = idx[non_max_suppression(boxes[idx], scores[idx], self.nms_iou)][: self.max_detections]
        # a kept box inherits the label evidence of the duplicates it suppressed
        merged = (
            np.stack([probs[idx][_iou(boxes[k], boxes[idx]) > self.nms_iou].max(axis=0) for k in keep])
            if len(keep)
            else np.zeros((0, len(queries)))
        )
        label_probs = merged / merged.sum(axis=1, keepdims=True).clip(1e-12)
        return Detections(boxes[keep], scores[keep], label_probs, queries)

    def _owl_scores(self, image: Image.Image, queries: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
        """Every patch's box and its sigmoid score for every query (OWLv2 / OWL-ViT)."""
        import torch

        processor, model = self._load()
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
        return _corners(cxcywh, scale), probs

    def _grounding_dino_scores(
        self, image: Image.Image, queries: tuple[str, ...]
    ) -> tuple[np.ndarray, np.ndarray]:
        """Boxes and per-query scores from Grounding DINO, whose prompt is "cup. bowl. mug." (chunked to fit
        its text length); a query's score is the best of its tokens' scores."""
        import torch

        processor, model = self._load()
        limit = model.config.max_text_len - 2
        chunks, current, used = [], [], 0
        for q, query in enumerate(queries):
            length = len(processor.tokenizer.tokenize(query + " ."))
            if current and used + length > limit:
                chunks.append(current)
                current, used = [], 0
            current.append(q)
            used += length
        chunks.append(current)
        all_boxes, all_probs = [], []
        for chunk in chunks:
            prompt = " ".join(f"{queries[q]}." for q in chunk)
            inputs = processor(images=image, text=prompt, return_tensors="pt").to(self.device)
            with torch.no_grad():
                out = model(**inputs)
            token_probs = torch.sigmoid(out.logits[0]).float().cpu().numpy()  # (boxes, text tokens)
            ids = inputs["input_ids"][0].tolist()
            dot = processor.tokenizer.convert_tokens_to_ids(".")
            spans, start = [], 1
            for i, token in enumerate(ids):
                if token == dot:
                    spans.append((start, i))
                    start = i + 1
            probs = np.zeros((len(token_probs), len(queries)))
            for q, (a, b) in zip(chunk, spans, strict=False):
                probs[:, q] = token_probs[:, a:b].max(axis=1) if b > a else 0.0
            all_boxes.append(
                _corners(out.pred_boxes[0].float().cpu().numpy(), np.array(image.size, dtype=float))
            )
            all_probs.append(probs)
        return np.concatenate(all_boxes), np.concatenate(all_probs)


def _corners(cxcywh: np.ndarray, scale: np.ndarray) -> np.ndarray:
    return np.concatenate(
        [(cxcywh[:, :2] - cxcywh[:, 2:] / 2) * scale, (cxcywh[:, :2] + cxcywh[:, 2:] / 2) * scale], axis=1
    )


def _iou(box: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    ix = np.clip(np.minimum(box[2], boxes[:, 2]) - np.maximum(box[0], boxes[:, 0]), 0, None)
    iy = np.clip(np.minimum(box[3], boxes[:, 3]) - np.maximum(box[1], boxes[:, 1]), 0, None)
    inter = ix * iy
    area = (box[2] - box[0]) * (box[3] - box[1])
    return inter / (area + (boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1]) - inter + 1e-9)
