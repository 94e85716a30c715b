"""Vision models by Hugging Face id or local folder, loaded the way transformers users expect.

Which model: an explicit argument (CLI flag), else an environment variable, else the default:

| role | variable | default |
|---|---|---|
| open-vocabulary detector | ``SEEASK_DETECTOR`` | ``google/owlv2-base-patch16-ensemble`` |
| vision-language scorer | ``SEEASK_CLIP`` | ``openai/clip-vit-base-patch32`` |

A name that is an existing folder loads from that folder. Any other name is a hub id: taken from the
local Hugging Face cache when it is there, else downloaded on first use by transformers, with its
progress bar. ``HF_HUB_OFFLINE=1`` (or ``TRANSFORMERS_OFFLINE=1``) forbids the download, as everywhere
in the Hugging Face world. A hub that cannot be reached counts as offline: one short HTTP probe (at
most ``HUB_PROBE_TIMEOUT`` seconds) decides, so a machine without network fails in seconds instead of
sitting through the hub client's retries.
"""

from __future__ import annotations

import os
import threading
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from seeask.errors import ModelNotFoundError

DEFAULT_DETECTOR = "google/owlv2-base-patch16-ensemble"
DEFAULT_CLIP = "openai/clip-vit-base-patch32"
HUB_PROBE_TIMEOUT = 3.0  # seconds the hub has to answer before it counts as unreachable
_TRUE = {"1", "true", "yes", "on"}


@dataclass(frozen=True)
class ModelChoice:
    """Which weights fill one role, and whether the user named them (flag or variable) or took the default."""

    name: str
    explicit: bool


def model_choice(explicit: str | os.PathLike | None, variable: str, default: str) -> ModelChoice:
    if explicit:
        return ModelChoice(str(explicit), True)
    if os.environ.get(variable):
        return ModelChoice(os.environ[variable], True)
    return ModelChoice(default, False)


def model_name(explicit: str | os.PathLike | None, variable: str, default: str) -> str:
    return model_choice(explicit, variable, default).name


def resolve_device(device: str = "auto") -> str:
    import torch

    if device == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if device.startswith("cuda") and not torch.cuda.is_available():
        raise ModelNotFoundError(
            f"device {device!r} was asked for but no CUDA GPU is available; use --device cpu"
        )
    return device


def hub_offline() -> bool:
    """True when the user forbade downloads the Hugging Face way (HF_HUB_OFFLINE / TRANSFORMERS_OFFLINE)."""
    return any(
        os.environ.get(v, "").strip().lower() in _TRUE for v in ("HF_HUB_OFFLINE", "TRANSFORMERS_OFFLINE")
    )


def hub_reachable(timeout: float = HUB_PROBE_TIMEOUT) -> bool:
    """Whether the hub ($HF_ENDPOINT or huggingface.co) answers an HTTP request within ``timeout``.

    Any answer below 500 counts (even 404): something that speaks the hub's HTTP is there. A proxy that
    accepts the connection but cannot reach the hub answers 5xx or nothing. Name resolution cannot be
    given a timeout, so the probe runs in a daemon thread and an answer that does not come in time
    counts as unreachable.
    """
    return _probe(os.environ.get("HF_ENDPOINT", "https://huggingface.co").rstrip("/"), timeout)


@lru_cache(maxsize=8)
def _probe(endpoint: str, timeout: float) -> bool:
    import urllib.error
    import urllib.request

    result: list[bool] = []

    def ask():
        request = urllib.request.Request(f"{endpoint}/api/models/{DEFAULT_CLIP}", method="HEAD")
        try:
            with urllib.request.urlopen(request, timeout=timeout) as response:
                result.append(response.status < 500)
        except urllib.error.HTTPError as exc:
            result.append(exc.code < 500)
        except (OSError, ValueError):
            result.append(False)

    worker = threading.Thread(target=ask, daemon=True)
    worker.start()
    worker.join(timeout)
    return bool(result and result[0])


def looks_like_path(name: str) -> bool:
    """A name written as a file-system path (./x, /x, ~/x, x\\y or an existing entry), not a hub id."""
    return name.startswith((".", "/", "~")) or "\\" in name or Path(name).exists()


def why_unloadable(name: str) -> str | None:
    """Why ``name`` cannot be loaded without trying (no such folder, not cached while offline), or None."""
    if looks_like_path(name):
        where = Path(name).expanduser()
        if not where.is_dir():
            return "a file, not a folder saved with save_pretrained()" if where.exists() else "no such folder"
        return _folder_problem(where / "config.json")
    if is_cached(name):
        return None
    if hub_offline():
        return "not in the local Hugging Face cache and HF_HUB_OFFLINE forbids downloading"
    if not hub_reachable():
        return "not in the local Hugging Face cache and the Hugging Face hub cannot be reached"
    return None


def _folder_problem(config: Path) -> str | None:
    """What is plainly wrong with a model folder, seen from its config.json, before loading it."""
    import json

    if not config.is_file():
        return "the folder has no config.json (not saved with save_pretrained())"
    try:
        json.loads(config.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        return f"its config.json is not valid JSON ({exc})"
    return None


def _short(text: str, limit: int = 120) -> str:
    """An exception's message on one line, cut at a word near ``limit``."""
    text = " ".join(text.split())
    return text if len(text) <= limit else text[:limit].rsplit(" ", 1)[0] + " ..."


def is_cached(name: str) -> bool:
    """Whether the hub id's weights are in the local Hugging Face cache (its config.json is)."""
    try:
        from huggingface_hub import try_to_load_from_cache
    except ImportError:
        return False
    return isinstance(try_to_load_from_cache(name, "config.json"), str)


Missing = tuple[str, str, str, str, str]  # role, name, reason, flag, variable


class WeightsNotFound(ModelNotFoundError):
    """Vision weights that cannot be loaded; ``missing`` says which and why, so that the detector's and
    CLIP's problems are reported in one line."""

    def __init__(self, missing: list[Missing]):
        super().__init__(missing_message(missing))
        self.missing = missing


def missing_message(missing: list[Missing]) -> str:
    """One line naming every (role, name, reason, flag, variable) that cannot be loaded and how to fix it."""
    parts = [f"{role} weights {name!r}: {reason}" for role, name, reason, _, _ in missing]
    ids = [name for _, name, _, _, _ in missing if not looks_like_path(name)]
    fixes = []
    if ids:
        fixes.append(f"download them on a machine with internet (`hf download {' '.join(ids)}`)")
    flags = "/".join(flag for *_, flag, _ in missing)
    variables = "/".join(var for *_, var in missing)
    fixes.append(f"point {flags} or {variables} at a folder saved with save_pretrained()")
    return "; ".join(parts) + "; " + " or ".join(fixes)


def load_pretrained(name: str, role: str, variable: str, flag: str, *loaders):
    """``from_pretrained`` of each loader class on ``name``: a folder, a cached id, or an id to download."""
    reason = why_unloadable(name)
    if reason is not None:
        raise WeightsNotFound([(role, name, reason, flag, variable)])
    local_only = looks_like_path(name) or (is_cached(name) and (hub_offline() or not hub_reachable()))
    path = str(Path(name).expanduser()) if looks_like_path(name) else name
    try:
        return tuple(loader.from_pretrained(path, local_files_only=local_only) for loader in loaders)
    except (OSError, ValueError, KeyError) as exc:
        where = (
            "the folder holds no loadable model" if looks_like_path(name) else "the hub did not provide it"
        )
        said = _short(str(exc))
        why = f"{where} ({type(exc).__name__}{': ' + said if said else ''})"
        raise WeightsNotFound([(role, name, why, flag, variable)]) from None
