"""A scripted user who answers every question truthfully from ground truth (box centres, annotated colours).

It reads only the scene's annotations and the Action's structured fields, never the agent's belief or
concepts, and computes directions independently (dominant axis of the centre-to-centre vector).
"""

from __future__ import annotations

import numpy as np

import seeask

ROWS = ("back", "middle", "front")
COLS = ("left", "centre", "right")
REGION_CELLS = {
    "left": {(r, 0) for r in range(3)},
    "right": {(r, 2) for r in range(3)},
    "back": {(0, c) for c in range(3)},
    "front": {(2, c) for c in range(3)},
}
CELL_NAMES = {
    (r, c): ("centre" if (r, c) == (1, 1) else f"{ROWS[r]} {COLS[c]}") for r in range(3) for c in range(3)
}
PHRASE = {
    "left": "to the left of it",
    "right": "to the right of it",
    "front": "in front of it",
    "behind": "behind it",
}


class TruthfulUser:
    def __init__(self, scene: seeask.Scene, target: str):
        self.scene = scene
        self.target = scene.index(target)

    def instruction(self) -> str:
        return f"give me the {self.scene.objects[self.target].name}"

    def color(self) -> str | None:
        c = self.scene.objects[self.target].attributes.get("color")
        return max(c, key=c.get) if c else None

    def cell(self) -> tuple[int, int]:
        x0, y0, x1, y1 = self.scene.objects[self.target].box
        w, h = self.scene.image_size
        return min(int(((y0 + y1) / 2) / (h / 3)), 2), min(int(((x0 + x1) / 2) / (w / 3)), 2)

    def direction_from(self, ref: int) -> str:
        if ref == self.target:
            return "itself"
        if self.scene.has_positions:
            a = np.array(self.scene.objects[self.target].position[:2])
            b = np.array(self.scene.objects[ref].position[:2])
            dx, dy = a - b  # dy > 0: further away
        else:
            boxes = self.scene.boxes
            ca = (boxes[self.target, :2] + boxes[self.target, 2:]) / 2
            cb = (boxes[ref, :2] + boxes[ref, 2:]) / 2
            dx, dy = ca[0] - cb[0], cb[1] - ca[1]
        if abs(dx) >= abs(dy):
            return "right" if dx > 0 else "left"
        return "behind" if dy > 0 else "front"

    def reply(self, action: seeask.Action) -> str:
        q, args = action.question, action.args
        if action.kind == "point" or q == "do_you_mean":
            return "yes, that one" if self.scene.index(action.target) == self.target else "no"
        if q == "what_color":
            return f"it's {self.color()}" if self.color() else "I'm not sure"
        if q == "is_color":
            return "yes" if self.color() == args["color"] else "no"
        if q == "where":
            return CELL_NAMES[self.cell()]
        if q == "is_location":
            cells = REGION_CELLS.get(args["location"]) or {
                k for k, v in CELL_NAMES.items() if v == args["location"]
            }
            return "yes" if self.cell() in cells else "no"
        ref = self.scene.index(args["reference"])
        direction = self.direction_from(ref)
        if q == "where_relative":
            return "it is that one" if direction == "itself" else PHRASE[direction]
        if q == "is_relative":
            return "yes" if direction == args["relation"] else "no"
        raise AssertionError(f"unexpected action {action}")


def run_dialogue(scene: seeask.Scene, target: str, config: seeask.AgentConfig | None = None):
    """Instruct and answer until a grasp; returns (grasped id, questions asked, transcript)."""
    user = TruthfulUser(scene, target)
    agent = seeask.Agent(scene, config)
    transcript = [("user", user.instruction())]
    action = agent.instruct(user.instruction())
    while action.kind != "grasp":
        transcript.append(("robot", action.text))
        reply = user.reply(action)
        transcript.append(("user", reply))
        action = agent.answer(reply)
    return action.target, agent.questions_asked, transcript
