"""Seconds to perceive one 640x480 photo with the packaged tier, for one or more checkouts, as medians.

    python3 scripts/perception_times.py /path/to/before /path/to/after --runs 10

Each checkout gets one worker process (its tree first on PYTHONPATH, HF_HUB_OFFLINE=1 so the packaged
tier is chosen without probing a hub) that builds ``Perceiver()`` and perceives each photo once to warm
up; then the checkouts take turns, run by run, so a change in the machine's load falls on all of them
alike. A run is one ``Perceiver.perceive(photo)`` (detection, colours, the scene), timed in the worker.
The photos: the desk photo (stuff.jpg, 640 x 480) and the rendered world of seed 0. Prints JSON: the
medians per checkout and photo, the load average over the runs, then every run.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
WORKER = r"""
import sys, time
from PIL import Image
from seeask.perception.pipeline import Perceiver
perceiver = Perceiver()
images = {name: Image.open(path).convert("RGB") for name, path in zip(sys.argv[1::2], sys.argv[2::2])}
for image in images.values():
    perceiver.perceive(image)
print("ready", flush=True)
for line in sys.stdin:
    image = images[line.strip()]
    start = time.perf_counter()
    perceiver.perceive(image)
    print(time.perf_counter() - start, flush=True)
"""


def photos(folder: Path) -> dict[str, Path]:
    """The desk photo and a rendered 640x480 world, as files the workers open."""
    from PIL import Image

    from seeask.sim.world.render import render
    from seeask.sim.world.tabletop import generate_world

    rendered = folder / "rendered-seed-0.png"
    Image.fromarray(render(generate_world(0)).rgb).save(rendered)
    return {
        "desk photo": HERE / "seeask" / "perception" / "data" / "photos" / "stuff.jpg",
        "rendered": rendered,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trees", nargs="+", help="checkouts of seeask (the folder holding seeask/)")
    parser.add_argument("--runs", type=int, default=10)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        images = photos(Path(folder))
        argv = [str(v) for pair in images.items() for v in pair]
        workers = {}
        for tree in args.trees:
            env = {**os.environ, "PYTHONPATH": tree, "HF_HUB_OFFLINE": "1"}
            workers[tree] = subprocess.Popen(
                [sys.executable, "-c", WORKER, *argv], cwd=tree, env=env, text=True,
                stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            )  # fmt: skip
            if workers[tree].stdout.readline().strip() != "ready":
                raise SystemExit(f"the worker for {tree} did not start")
        runs = {tree: {name: [] for name in images} for tree in args.trees}
        loads = []
        for _ in range(args.runs):
            for name in images:
                for tree, worker in workers.items():
                    worker.stdin.write(name + "\n")
                    worker.stdin.flush()
                    runs[tree][name].append(float(worker.stdout.readline()))
            loads.append(os.getloadavg()[0])
        for worker in workers.values():
            worker.stdin.close()
            worker.wait(timeout=60)
    medians = {
        tree: {name: round(statistics.median(v), 3) for name, v in r.items()} for tree, r in runs.items()
    }
    report = {"medians_s": medians, "runs": args.runs, "load_average": [min(loads), max(loads)]}
    print(json.dumps({**report, "every_run": runs}, indent=1))


if __name__ == "__main__":
    main()
