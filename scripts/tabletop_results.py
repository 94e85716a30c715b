"""What one checkout's perception reports on the hand-labelled tabletop photos, as a results file that
`seeask bench photos --results FILE` scores (seeask/sim/bench/photo_bench.py says how).

    PYTHONPATH=/path/to/checkout python3 scripts/tabletop_results.py --out before.json [--depth]

It uses only what every checkout of SeeAsk since the packaged detector has: ``Perceiver().perceive`` and
``pixel_colors.color_distributions``, and reads the labels file directly (older checkouts have no
``seeask.perception.tabletop``), so the code before a change is scored on the same photos by the same
scoring. ``--depth`` passes each photo's relative depth (no intrinsics) to ``perceive``, which only a
checkout that reads relative depth accepts.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from PIL import Image

LABELS = Path(__file__).resolve().parents[1] / "seeask" / "perception" / "data" / "photos" / "tabletop.json"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--labels", type=Path, default=LABELS)
    parser.add_argument("--depth", action="store_true", help="pass each photo's relative depth")
    args = parser.parse_args()

    import seeask
    from seeask.errors import ImageError
    from seeask.perception.pipeline import Perceiver
    from seeask.perception.pixel_colors import color_distributions
    from seeask.vocabulary import COLORS

    perceiver = Perceiver()
    doc = json.loads(args.labels.read_text())
    photos = {}
    for entry in doc["photos"]:
        image = Image.open(args.labels.parent / entry["file"]).convert("RGB")
        depth = None
        if args.depth and entry["depth"] is not None:
            from seeask.perception.tabletop import tabletop

            depth = next(p for p in tabletop() if p.name == entry["name"]).relative_depth()
        try:
            scene = perceiver.perceive(image, depth=depth).scene
            objects = scene.to_dict()["objects"]
        except ImageError:  # nothing found
            objects = []
        hand = np.array([o["box"] for o in entry["objects"]], float)
        named = color_distributions(image, hand).argmax(axis=1)
        photos[entry["name"]] = {
            "boxes": [o["box"] for o in objects],
            "scores": [o.get("score", 1.0) for o in objects],
            "colours": [max(o["attributes"]["color"], key=o["attributes"]["color"].get) for o in objects],
            "hand_colours": [COLORS[c] for c in named],
            "used_depth": depth is not None,
        }
    about = f"seeask at {Path(seeask.__file__).parent.parent}, {perceiver.tier.summary}"
    args.out.write_text(json.dumps({"about": about, "photos": photos}, indent=1) + "\n")


if __name__ == "__main__":
    main()
