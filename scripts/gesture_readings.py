"""How the simulated users read the robot's gestures at detected objects, at each gesture error.

    python3 scripts/gesture_readings.py --worlds 150 --draws 3 --errors 0,3,10

For every detection of simulated perception (noise 'paper') in severe worlds, the robot points at the
detection's 3D position and a user reads the gesture (``seeask.sim.users.user_pointing``). Prints JSON:
per error, the share of gestures at real objects taken for another object, the share where the target
shares the error cone with another object (a doubtful person then says "which one?"), and the share of
gestures at false detections read as pointing at nothing; and, at every error, how often the reading
agrees with the box-overlap reading the users had before (the true object whose box the pointed box
overlaps most, at least 0.3 of the union; none below), computed here from the boxes.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from seeask.sim.bench.episode import world_for_seed
from seeask.sim.bench.simulated_perception import perceive
from seeask.sim.users.user_geometry import Layout
from seeask.sim.users.user_pointing import Gesture, perceived_direction, read_pointing


def box_overlap_reading(box, world) -> int | None:
    """The old users' reading: the true box the pointed box overlaps most (IoU >= 0.3), else None."""

    def iou(a, b) -> float:
        w, h = min(a[2], b[2]) - max(a[0], b[0]), min(a[3], b[3]) - max(a[1], b[1])
        if w <= 0 or h <= 0:
            return 0.0
        return w * h / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - w * h)

    overlaps = [iou(box, world.box(i)) for i in range(len(world.objects))]
    best = int(np.argmax(overlaps))
    return best if overlaps[best] >= 0.3 else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--worlds", type=int, default=150)
    parser.add_argument("--draws", type=int, default=3)
    parser.add_argument("--errors", default="0,3,10")
    args = parser.parse_args()
    errors = [float(e) for e in args.errors.split(",")]
    rng = np.random.default_rng(0)
    keys = ("real", "other", "doubt", "agree_real", "false", "nothing", "agree_false")
    counts = {e: dict.fromkeys(keys, 0) for e in errors}
    for seed in range(args.worlds):
        world = world_for_seed(seed, "severe")
        layout = Layout(world)
        ids = [o.id for o in world.objects]
        for draw in range(args.draws):
            for detection in perceive(world, "paper", seed=draw).objects:
                x, y, z = detection.position
                gesture = Gesture((x, y, max(z, 0.0)))
                before = box_overlap_reading(detection.box, world)
                for error in errors:
                    seen = read_pointing(layout, gesture, perceived_direction(gesture, error, rng), error)
                    c = counts[error]
                    if detection.id in ids:
                        t = ids.index(detection.id)
                        c["real"] += 1
                        c["other"] += seen.nearest != t
                        c["doubt"] += t in seen.in_cone and len(seen.in_cone) > 1
                        c["agree_real"] += seen.nearest == before
                    else:
                        c["false"] += 1
                        c["nothing"] += seen.nearest is None
                        c["agree_false"] += seen.nearest == before
    out = {
        "command": f"python3 scripts/gesture_readings.py --worlds {args.worlds} --draws {args.draws} "
        f"--errors {args.errors}",
        "by_error": {
            str(e): {
                **c,
                "taken_for_another": c["other"] / c["real"],
                "target_in_a_shared_cone": c["doubt"] / c["real"],
                "false_read_as_nothing": c["nothing"] / max(c["false"], 1),
            }
            for e, c in counts.items()
        },
    }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
