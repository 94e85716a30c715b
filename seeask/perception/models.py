"""Vision models by id or local folder, loaded lazily, with one clear error when weights are absent.

Which model: an explicit argument (CLI flag), else an environment variable, else the default:

| role | variable | default |
|---|---|---|
| open-vocabulary detector | ``SEEASK_DETECTOR`` | ``google/owlv2-base-patch16-ensemble`` |
| vision-language scorer | ``SEEASK_CLIP`` | ``openai/clip-vit-base-patch32`` |

A name that is an existing folder loads from that folder; any other name is looked up in the local
Hugging Face cache only (``local_files_only``), so an offline machine fails at once with a message
saying what is missing and how to provide it, instead of hanging on the network. Set
``SEEASK_ALLOW_DOWNLOAD=1`` to let transformers download.
"""

from __future__ import annotations

import os
from pathlib import Path

from seeask.errors import ModelNotFoundError

DEFAULT_DETECTOR = "google/owlv2-base-patch16-ensemble"
DEFAULT_CLIP = "openai/clip-vit-base-patch32"


def model_name(explicit: str | os.PathLike | None, variable: str, default: str) -> str:
    return str(explicit) if explicit else os.environ.get(variable) or default


def resolve_device(device: str = "auto") -> str:
    import torch

    if device == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if device.startswith("cuda") and not torch.cuda.is_available():
        raise ModelNotFoundError(
            f"device {device!r} was asked for but no CUDA GPU is available; use --device cpu"
        )
    return device


def load_pretrained(name: str, role: str, variable: str, flag: str, *loaders):
    """``from_pretrained`` of each loader class on ``name`` (a folder or a cached model id)."""
    local_folder = Path(name).is_dir()
    allow_download = os.environ.get("SEEASK_ALLOW_DOWNLOAD") == "1"
    try:
        return tuple(
            loader.from_pretrained(name, local_files_only=not (allow_download or local_folder))
            for loader in loaders
        )
    except (OSError, ValueError, KeyError) as exc:
        where = "the folder" if local_folder else "the local Hugging Face cache"
        raise ModelNotFoundError(
            f"{role} weights {name!r} are not in {where} ({type(exc).__name__}); "
            f"download them once on a machine with internet (`huggingface-cli download {name}`) and copy "
            f"the cache, or point {flag} or {variable} at a folder saved with save_pretrained()"
        ) from None
