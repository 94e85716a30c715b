"""The CLIP scorer: the Scorer interface answered from pixels with a transformers CLIPModel.

Each object is shown to CLIP twice, ReCLIP's isolated proposals: the crop, and the whole image blurred
outside the box; a text's similarity to the object is the mean of the two cosines. Image embeddings are
computed once per object, in batches, the first time any score is asked for; afterwards every question
or answer costs text encoding only (texts are cached too).

* ``match(text)``: the text competes with the household names closest to the object (leaving out names
  that mean the same as the text, e.g. "mug" when the text is "cup"): P = e^{l_t} / (e^{l_t} + sum of the
  e^{l_v} of the COMPETITORS strongest other names), with l = CLIP's logit scale x cosine. It is an
  absolute probability: "the stapler" on a table of cups loses to "cup" on every object.
* colours, as in the paper: categorical over "a photo of a <label> that is <colour>" for the 13 colours,
  and yes/no between "... that is red" and "... that is not red".
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import numpy as np
from PIL import Image

from seeask.perception.images import isolated_proposals
from seeask.perception.models import DEFAULT_CLIP, load_pretrained, model_name, resolve_device
from seeask.scene import Scene
from seeask.vocabulary import HOUSEHOLD_OBJECTS

COMPETITORS = 3  # how many of the strongest other names a text competes with on each object
SYNONYM = 0.9  # names whose text embedding is this close to the query's do not compete with it
BATCH = 32


class ClipModel:
    """A CLIPModel and its processor, loaded lazily; encodes images and texts to unit vectors."""

    def __init__(self, model: str | None = None, device: str = "auto"):
        self.name = model_name(model, "SEEASK_CLIP", DEFAULT_CLIP)
        self.device = device
        self._model = None
        self.images_encoded = 0  # counts images through the vision tower (tests check the cache with it)
        self._text_cache: dict[str, np.ndarray] = {}

    def _load(self):
        if self._model is None:
            from transformers import CLIPModel, CLIPProcessor

            self._processor, model = load_pretrained(
                self.name, "CLIP", "SEEASK_CLIP", "--clip", CLIPProcessor, CLIPModel
            )
            self.device = resolve_device(self.device)
            self._model = model.to(self.device).eval()
        return self._processor, self._model

    @property
    def logit_scale(self) -> float:
        return float(self._load()[1].logit_scale.exp().item())

    def encode_images(self, images: Sequence[Image.Image]) -> np.ndarray:
        import torch

        processor, model = self._load()
        out = []
        for lo in range(0, len(images), BATCH):
            batch = processor(images=list(images[lo : lo + BATCH]), return_tensors="pt").to(self.device)
            with torch.no_grad():
                feats = model.get_image_features(**batch)
            feats = getattr(feats, "pooler_output", feats)
            out.append(torch.nn.functional.normalize(feats.float(), dim=-1).cpu().numpy())
            self.images_encoded += len(images[lo : lo + BATCH])
        return np.concatenate(out) if out else np.zeros((0, 1))

    def encode_texts(self, texts: Sequence[str]) -> np.ndarray:
        import torch

        missing = list(dict.fromkeys(t for t in texts if t not in self._text_cache))
        if missing:
            processor, model = self._load()
            max_length = getattr(model.config.text_config, "max_position_embeddings", 77)
            for lo in range(0, len(missing), BATCH * 4):
                chunk = missing[lo : lo + BATCH * 4]
                batch = processor(
                    text=chunk,
                    return_tensors="pt",
                    padding="max_length",
                    truncation=True,
                    max_length=max_length,
                ).to(self.device)
                with torch.no_grad():
                    feats = model.get_text_features(**batch)
                feats = getattr(feats, "pooler_output", feats)
                vectors = torch.nn.functional.normalize(feats.float(), dim=-1).cpu().numpy()
                self._text_cache.update(zip(chunk, vectors, strict=True))
        return np.stack([self._text_cache[t] for t in texts])


class ClipScorer:
    """Scores texts and colours against one scene's objects in one image."""

    def __init__(
        self, scene: Scene, image: Image.Image, clip: ClipModel, vocabulary: Sequence[str] = HOUSEHOLD_OBJECTS
    ):
        self.scene = scene
        self.image = image
        self.clip = clip
        self.vocabulary = list(dict.fromkeys(vocabulary))
        self._objects: np.ndarray | None = None

    def for_scene(self, scene: Scene) -> ClipScorer:
        """The same image embeddings for an updated scene with the same boxes (e.g. with colours added)."""
        if not np.array_equal(scene.boxes, self.scene.boxes):
            raise ValueError("for_scene() needs the same boxes in the same order")
        other = ClipScorer(scene, self.image, self.clip, self.vocabulary)
        other._objects = self.object_embeddings
        return other

    @property
    def object_embeddings(self) -> np.ndarray:
        """(N, 2, D): crop and blurred-context embeddings of every object, computed once."""
        if self._objects is None:
            proposals = isolated_proposals(self.image, self.scene.boxes)
            emb = self.clip.encode_images(proposals)
            self._objects = emb.reshape(len(self.scene), 2, -1)
        return self._objects

    def _phrase_embeddings(self, phrases: Sequence[str]) -> np.ndarray:
        """(T, D) text embeddings of "a photo of <phrase>" (cached by the CLIP model)."""
        return self.clip.encode_texts([f"a photo of {p}" for p in phrases])

    def _similarity(self, text: np.ndarray) -> np.ndarray:
        """(T, N) mean cosine of each text embedding with each object's two proposals."""
        return np.einsum("td,nkd->tn", text, self.object_embeddings) / 2

    @cached_property
    def _vocabulary(self) -> tuple[np.ndarray, np.ndarray]:
        """Embeddings of the household names and their logits on every object, computed once."""
        text = self._phrase_embeddings(self.vocabulary)
        return text, self.clip.logit_scale * self._similarity(text)

    def match(self, texts: Sequence[str]) -> np.ndarray:
        if not texts:
            return np.zeros((0, len(self.scene)))
        query_text = self._phrase_embeddings(list(texts))
        query = self.clip.logit_scale * self._similarity(query_text)  # (T, N)
        name_text, names = self._vocabulary  # (V, D), (V, N)
        synonym = (query_text @ name_text.T) >= SYNONYM  # (T, V)
        out = np.empty_like(query)
        for t in range(len(texts)):
            others = np.sort(names[~synonym[t]], axis=0)[-COMPETITORS:]  # (k, N) strongest rivals
            top = np.maximum(query[t], others.max(axis=0))
            out[t] = np.exp(query[t] - top) / (np.exp(query[t] - top) + np.exp(others - top).sum(axis=0))
        return out

    def _color_prompts(self, values: Sequence[str], negate: bool) -> np.ndarray:
        """(N, V) similarity of each object to "a <label> that is (not) <value>" with its own label."""
        out = np.empty((len(self.scene), len(values)))
        embeddings = self.object_embeddings
        for n, obj in enumerate(self.scene.objects):
            prompts = [f"a photo of a {obj.name} that is {'not ' if negate else ''}{v}" for v in values]
            out[n] = (self.clip.encode_texts(prompts) @ embeddings[n].T).mean(axis=1)
        return out

    def attribute_distribution(self, attribute: str, values: Sequence[str]) -> np.ndarray:
        logits = self.clip.logit_scale * self._color_prompts(values, negate=False)
        logits -= logits.max(axis=1, keepdims=True)
        p = np.exp(logits)
        return p / p.sum(axis=1, keepdims=True)

    def attribute_yes(self, attribute: str, values: Sequence[str]) -> np.ndarray:
        scale = self.clip.logit_scale
        yes = scale * self._color_prompts(values, negate=False)
        no = scale * self._color_prompts(values, negate=True)
        return 1.0 / (1.0 + np.exp(no - yes))
