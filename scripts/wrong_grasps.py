"""Why SeeAsk's confident grasps are wrong: each wrong grasp at a high belief, from its log and the truth.

    seeask bench --range calibration --seeds 5 --episodes 60 --methods SeeAsk --workers 1 \
        --out /tmp/risk26b/bench --log /tmp/risk26b/dialogues.jsonl
    python3 scripts/wrong_grasps.py /tmp/risk26b/dialogues.jsonl --belief 0.9

For every logged dialogue (``seeask.dialogue/1``) that grasped another object than the target at a
belief of at least ``--belief``, the episode's world and perception draw are rebuilt from its seed and
index (the simulator's truth: which detection is which object, its category and colour), and the first
cause that applies is named, in this order:

1. ``not perceived``: no detection of the target (``outcome.target`` is null);
2. ``answer misread``: an answer that plainly starts with yes or no (read here by its first word, not by
   SeeAsk's parser) that the agent recorded as the other;
3. ``place answer read against the truth``: the region the agent read from the answer to "Where is it on
   the table?" names a part of the table (back, front, left, right) the target is clearly not in (the
   real table's thirds, as the simulated people see them);
4. ``wrong yes/no about one object``: "(points) Is it this one?" or "Do you mean X?" answered against
   the truth (yes exactly when X is the target), split by the question and, for a pointing, whether
   another true object lies within 0.1 m of the target (a tight group, where a 3 degree error in reading
   the gesture lands on a neighbour);
5. ``colour answer against the truth``: "What colour is it?" answered with another colour than the
   target's true one, or "Is it C?" answered against it;
6. ``target perceived wrongly``: the target's detection has another top label than its category or
   another top colour than its true one;
7. ``other``: none of these (``grasped on the instruction alone`` when no question was asked).

Prints JSON: the counts per cause and every wrong grasp with its transcript, for reading by hand.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

import numpy as np

from seeask.dialogue_log import DialogueRecord
from seeask.sim.bench.episode import world_of
from seeask.sim.bench.protocol import protocol_episodes
from seeask.sim.users.user_geometry import Layout

YES = {"yes", "yeah", "yep", "yup", "correct", "right", "exactly", "sure"}
NO = {"no", "nope", "nah", "not"}
TIGHT_M = 0.1


def first_word(text: str) -> str | None:
    """'yes' or 'no' when the answer's first word plainly says it, else None."""
    words = text.lower().replace(",", " ").replace(".", " ").replace("!", " ").split()
    if not words:
        return None
    return "yes" if words[0] in YES else "no" if words[0] in NO else None


def top(distribution: dict | None) -> str | None:
    if not isinstance(distribution, dict) or not distribution:
        return None
    return max(distribution, key=distribution.get)


def cause(record: DialogueRecord, spec, protocol: str) -> tuple[str, list[dict]]:
    """The first cause that applies to this wrong grasp, and each answer scored against the truth."""
    if record.outcome.target is None:
        return "not perceived", []
    world = world_of(spec)
    truth = world.objects[world.index(spec.target)]
    layout, place = Layout(world), world.index(spec.target)
    target = record.outcome.target
    scored, found = [], []
    for asked, answer in zip(record.turns, record.turns[1:], strict=False):
        action = asked.action
        kind = action.get("question") or action.get("kind")
        if answer.kind != "answer" or kind == "grasp":
            continue
        said = answer.parsed.response if answer.parsed is not None else None
        plain = first_word(answer.user)
        row = {"asked": asked.robot, "user": answer.user, "read": said, "truth": None}
        if plain is not None and said in ("yes", "no") and plain != said:
            found.append("answer misread")
        if kind in ("point", "do_you_mean"):
            row["truth"] = "yes" if action.get("target") == target else "no"
            if said in ("yes", "no") and said != row["truth"]:
                if kind == "point":
                    near = [
                        o
                        for o in world.objects
                        if o.id != truth.id
                        and np.linalg.norm(np.subtract(o.position[:2], truth.position[:2])) < TIGHT_M
                    ]
                    group = "in a tight group" if near else "not in a tight group"
                    found.append(f"wrong yes/no about one object: pointing, {group}")
                else:
                    found.append("wrong yes/no about one object: Do you mean")
        elif kind == "where":
            parts = [w for w in (said or "").split() if w in ("back", "front", "left", "right")]
            row["truth"] = [w for w in ("back", "front", "left", "right") if layout.on_table(place, w)]
            if any(layout.on_table(place, w) is False for w in parts):
                found.append("place answer read against the truth")
        elif kind == "what_color":
            row["truth"] = truth.color
            if said is not None and said != truth.color:
                found.append("colour answer against the truth")
        elif kind == "is_color":
            row["truth"] = "yes" if action["args"].get("color") == truth.color else "no"
            if said in ("yes", "no") and said != row["truth"]:
                found.append("colour answer against the truth")
        scored.append(row)
    order = ["answer misread", "place answer", "wrong yes/no", "colour answer"]
    for prefix in order:
        hit = next((f for f in found if f.startswith(prefix)), None)
        if hit is not None:
            return hit, scored
    obj = next(o for o in record.scene["objects"] if o["id"] == target)
    label = obj.get("label") or top(obj.get("labels"))
    colour = top(obj.get("attributes", {}).get("color"))
    if label != truth.category.name or (colour is not None and colour != truth.color):
        return "target perceived wrongly", scored
    asked_any = any(t.kind == "answer" for t in record.turns)
    return ("other" if asked_any else "other: grasped on the instruction alone"), scored


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log", type=Path)
    parser.add_argument("--belief", type=float, default=0.9)
    parser.add_argument("--protocol", default="paper")
    args = parser.parse_args()
    records = [DialogueRecord.model_validate_json(line) for line in args.log.read_text().splitlines() if line]
    specs: dict[int, list] = {}
    counts, wrong, confident = Counter(), [], 0
    for record in records:
        last = record.turns[-1].action
        if last["kind"] != "grasp" or last["args"]["confidence"] < args.belief:
            continue
        confident += 1
        if record.outcome.success:
            continue
        _, seed, index = record.id.split("/")
        seed, index = int(seed), int(index)
        if seed not in specs:
            specs[seed] = protocol_episodes(args.protocol, seed, None)
        spec = next(s for s in specs[seed] if s.index == index)
        why, scored = cause(record, spec, args.protocol)
        counts[why] += 1
        wrong.append(
            {
                "id": record.id,
                "source": record.source,
                "cause": why,
                "belief": last["args"]["confidence"],
                "instruction": record.turns[0].user,
                "answers": scored,
                "grasped": record.outcome.grasped,
                "target": record.outcome.target,
            }
        )
    print(
        json.dumps(
            {
                "command": " ".join(["python3", *sys.argv]),
                "dialogues": len(records),
                "grasps_at_belief": confident,
                "wrong": len(wrong),
                "causes": dict(counts.most_common()),
                "wrong_grasps": wrong,
            },
            indent=1,
        )
    )


if __name__ == "__main__":
    main()
