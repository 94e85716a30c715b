"""Parameter lists computed from the bundled examples (so every object of every scene is a target)."""

from __future__ import annotations

import json
from pathlib import Path

EXAMPLES = sorted((Path(__file__).resolve().parent.parent / "examples").glob("*.json"))
EXAMPLE_TARGETS = [
    (path.stem, obj["id"]) for path in EXAMPLES for obj in json.loads(path.read_text())["objects"]
]
