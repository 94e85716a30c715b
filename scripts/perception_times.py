"""Seconds to perceive a photo with the packaged tier, for one or more checkouts, as medians.

    python3 scripts/perception_times.py /path/to/before /path/to/after --runs 10 [--tiles-off]

Each checkout gets one worker process (its tree first on PYTHONPATH, HF_HUB_OFFLINE=1 so the packaged
tier is chosen without probing a hub) that builds ``Perceiver()`` and perceives each photo once to warm
up; then the checkouts take turns, run by run, so a change in the machine's load falls on all of them
alike. A run is one ``Perceiver.perceive(photo)`` (detection, colours, the scene), timed in the worker.
The photos: two of 640 x 480 (the desk photo stuff.jpg, and the rendered world of seed 0) and two wide
ones (the desk photo on a 3:1 grey canvas, and the tuning photos stuff, smarties, rubber-whale and
coffee side by side at 400 pixels high). ``--tiles-off`` adds, for each checkout whose packaged detector
tiles, a worker with tiling off (``PackagedDetector.tiles``), named "CHECKOUT (tiles off)". Prints JSON:
the medians per worker and photo, the load average over the runs, then every run.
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
tiles = sys.argv.pop(1) == "tiles"
if not tiles and not hasattr(perceiver.detector, "tiles"):
    print("cannot turn tiling off", flush=True)
    sys.exit()
if not tiles:
    perceiver.detector.tiles = False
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
    """The desk photo, a rendered 640x480 world and two wide photos, as files the workers open."""
    from PIL import Image

    from seeask.perception.tabletop import tabletop
    from seeask.sim.bench.photo_bench import panorama
    from seeask.sim.world.render import render
    from seeask.sim.world.tabletop import generate_world

    desk = HERE / "seeask" / "perception" / "data" / "photos" / "stuff.jpg"
    files = {"desk photo": desk, "rendered": folder / "rendered-seed-0.png"}
    Image.fromarray(render(generate_world(0)).rgb).save(files["rendered"])
    files["desk on a 3:1 canvas"] = folder / "desk-3to1.png"
    canvas = Image.new("RGB", (1440, 480), (200, 200, 200))
    canvas.paste(Image.open(desk), (400, 0))
    canvas.save(files["desk on a 3:1 canvas"])
    by_name = {p.name: p for p in tabletop("tune")}
    strip, _ = panorama([by_name[n] for n in ("stuff", "smarties", "rubber-whale", "coffee")])
    files[f"panorama {strip.width}x{strip.height}"] = folder / "panorama.png"
    strip.save(files[f"panorama {strip.width}x{strip.height}"])
    return files


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trees", nargs="+", help="checkouts of seeask (the folder holding seeask/)")
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--tiles-off", action="store_true", help="also time each checkout without tiling")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        images = photos(Path(folder))
        argv = [str(v) for pair in images.items() for v in pair]
        workers = {}
        for tree, tiles in [(t, on) for t in args.trees for on in (True, False) if on or args.tiles_off]:
            env = {**os.environ, "PYTHONPATH": tree, "HF_HUB_OFFLINE": "1"}
            worker = subprocess.Popen(
                [sys.executable, "-c", WORKER, "tiles" if tiles else "whole", *argv], cwd=tree, env=env,
                text=True, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            )  # fmt: skip
            answer = worker.stdout.readline().strip()
            if answer == "ready":
                workers[tree if tiles else f"{tree} (tiles off)"] = worker
            elif tiles or answer != "cannot turn tiling off":
                raise SystemExit(f"the worker for {tree} did not start")
        runs = {name: {photo: [] for photo in images} for name in workers}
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
